#!/usr/bin/env bash
# Runs the libFuzzer harnesses built in the fuzz build dir (tests/fuzz/ci.sh builds it).
#
#   tests/fuzz/run.sh                    # short form: 10 s per harness
#   tests/fuzz/run.sh 60                 # 60 s per harness
#   tests/fuzz/run.sh --runs 1000000     # long form: a million inputs per harness
#   tests/fuzz/run.sh --runs 20000 mcap world    # only these harnesses
#
# Environment: PBI_FUZZ_BUILD (default build-fuzzers next to this tree), PBI_FUZZ_ARGS
# (more libFuzzer flags). Each harness starts from its seeds (made by our own writers and
# the repository's files), its regression inputs and the corpus it grew before
# (<build>/fuzz/corpus/<harness>, kept between runs). A crash, leak, timeout (10 s per
# input) or memory blow-up (2 GB) is saved to <build>/fuzz/artifacts/<harness>/ and makes
# the script exit 1 after the other harnesses ran. One line per harness:
#   FUZZ <harness> runs=<inputs executed> seconds=<s> corpus=<files> result=ok|CRASH
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${PBI_FUZZ_BUILD:-$root/build-fuzzers}
limit=(-max_total_time=10)
if [[ $# -gt 0 && $1 == --runs ]]; then
  limit=(-runs="$2"); shift 2
elif [[ $# -gt 0 && $1 =~ ^[0-9]+$ ]]; then
  limit=(-max_total_time="$1"); shift
fi
harnesses=("$@")
if [[ ${#harnesses[@]} -eq 0 ]]; then
  for exe in "$build"/bin/pbi-fuzz-*; do
    [[ -x $exe ]] && harnesses+=("${exe##*/pbi-fuzz-}")
  done
fi
if [[ ${#harnesses[@]} -eq 0 ]]; then
  echo "run.sh: no pbi-fuzz-* in $build/bin; build them with tests/fuzz/ci.sh --build-only" >&2
  exit 2
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
for h in "${harnesses[@]}"; do
  exe=$build/bin/pbi-fuzz-$h
  if [[ ! -x $exe ]]; then
    echo "FUZZ $h result=MISSING ($exe)"; failed=1; continue
  fi
  corpus=$build/fuzz/corpus/$h seeds=$build/fuzz/seeds/$h art=$build/fuzz/artifacts/$h
  log=$build/fuzz/logs/$h.log
  mkdir -p "$corpus" "$art" "$(dirname "$log")" "$here/regressions/$h"
  rm -rf "$seeds"
  PBI_FUZZ_WRITE_SEEDS=$seeds "$exe" >/dev/null 2>&1
  extra=()
  leak_pass=0
  case $h in
    mcap) extra=(-max_len=16384) ;;  # small recordings mutate fast; the real one is truncated
    # sphinxbase leaks on most malformed grammars (suppressed by fuzz_grammar.cpp), and
    # libFuzzer's leak check on every such input runs at about 110 inputs/s instead of 3000: the
    # loop runs without it, then every corpus input is replayed once with it (below).
    grammar) extra=(-detect_leaks=0); leak_pass=1 ;;
  esac
  start=$(date +%s)
  # shellcheck disable=SC2086
  "$exe" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$art/" "${extra[@]}" ${PBI_FUZZ_ARGS:-} "$corpus" "$seeds" "$here/regressions/$h" >"$log" 2>&1
  rc=$?
  if [[ $rc -eq 0 && $leak_pass -eq 1 ]]; then
    "$exe" -runs=0 -detect_leaks=1 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -artifact_prefix="$art/" \
      "$corpus" "$seeds" "$here/regressions/$h" >>"$log" 2>&1
    rc=$?
  fi
  secs=$(( $(date +%s) - start ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | head -1)  # the first: the fuzzing loop
  files=$(find "$corpus" -type f | wc -l)
  if [[ $rc -eq 0 ]]; then
    echo "FUZZ $h runs=${runs:-?} seconds=$secs corpus=$files result=ok"
  else
    failed=1
    echo "FUZZ $h runs=${runs:-?} seconds=$secs corpus=$files result=CRASH (exit $rc; $log; $(ls -t "$art" | head -1))"
    grep -m3 -E 'ERROR: |runtime error|SUMMARY|Out of memory|malloc.*exceeds|deadly signal|Timeout' "$log" | sed 's/^/    /'
  fi
done
exit $failed
