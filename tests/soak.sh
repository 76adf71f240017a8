#!/bin/sh
# The soak bench (`pbi bench soak`): every integration and end-to-end test (ctest labels
# integration and e2e) run RUNS times on each vendor's built tree, with a CPU hog on both
# cores beside every other run, counting failures by test. Long (about an hour per vendor
# and run on 2 cores); not part of deploy/test.sh. Build both trees first (deploy/test.sh
# does, or deploy/build.sh with PBI_DDS and PBI_BUILD_DIR).
#
#   tests/soak.sh [--runs N] [--vendors "fastdds cyclonedds"] [--quick]
#     --runs N     runs per vendor (default 5); odd runs have the CPU hog
#     --quick      one run, the bus and arbiter process tests only (a few minutes)
# Ends with BENCH soak_runs (tests x runs), soak_failures, soak_failing_tests and the time,
# and one line per failing test: "soak: FAILED <vendor> <test> <n> of <runs>". Every run's
# ctest log (with the failures' output) stays in build/Testing/soak/ (PBI_SOAK_LOGS).
# The tests read deploy/ and tests/ of this source tree while they run: edit neither (nor
# rebuild the trees) during a soak, or work in another clone.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
runs=5
vendors="fastdds cyclonedds"
select="-L integration|e2e"
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --vendors) vendors=$2; shift 2 ;;
    --quick) runs=1; select="-R ^(BusProcesses|ArbiterProcess)\\."; shift ;;
    *) echo "soak.sh: unknown argument '$1' (--runs N, --vendors LIST, --quick)" >&2; exit 2 ;;
  esac
done
export PBI_REQUIRE_ALL="${PBI_REQUIRE_ALL:-1}"
work=${PBI_SOAK_LOGS:-$root/build/Testing/soak}
rm -rf "$work" && mkdir -p "$work"
hog_pids=""
stop_hog() { for p in $hog_pids; do kill "$p" 2>/dev/null || true; done; hog_pids=""; }
# Interrupted, it takes the running ctest and every test process with it (their own
# process group), instead of going on with the next run.
ctest_group=""
trap 'stop_hog' EXIT
trap 'stop_hog; [ -z "$ctest_group" ] || kill -TERM -"$ctest_group" 2>/dev/null; exit 130' INT TERM
start=$(date +%s)
total=0
for vendor in $vendors; do
  if [ "$vendor" = fastdds ]; then build=$root/build; else build=$root/build-$vendor; fi
  [ -f "$build/CTestTestfile.cmake" ] || { echo "soak.sh: no built tree for $vendor in $build" >&2; exit 1; }
  for run in $(seq 1 "$runs"); do
    hog=no
    if [ $((run % 2)) = 1 ]; then
      hog=yes
      for _ in 1 2; do sh -c 'while :; do :; done' & hog_pids="$hog_pids $!"; done
    fi
    echo "== soak: $vendor run $run of $runs (CPU hog: $hog)" >&2
    log=$work/$vendor-$run.log
    # shellcheck disable=SC2086
    (cd "$build" && exec setsid ctest $select -j "$(nproc)" --timeout 900 --output-on-failure) > "$log" 2>&1 &
    ctest_group=$!
    wait "$ctest_group" || true
    ctest_group=""
    echo "== soak: log $log" >&2
    stop_hog
    sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \(.*[^ .]\) \.\.*[* ]*\([A-Za-z]*\).*/\2|\1/p' "$log" |
    awk -F'|' '{gsub(/ /, "_", $2); print $1, $2}' |
      sed "s/^/$vendor /" >> "$work/results"
    echo "== soak: $vendor run $run: $(grep -c 'Test *#' "$log" || true) tests, $(grep -cE '\*\*\*(Failed|Timeout|Exception)|Not Run' "$log" || true) failed" >&2
  done
done
total=$(wc -l < "$work/results")
failures=$(awk '$2 != "Passed"' "$work/results" | wc -l)
failing=$(awk '$2 != "Passed" {print $1, $3}' "$work/results" | sort | uniq -c |
  awk -v r="$runs" '{print "soak: FAILED " $2 " " $3 " " $1 " of " r}')
[ -z "$failing" ] || echo "$failing"
echo "BENCH soak_runs $total count"
echo "BENCH soak_failures $failures count"
echo "BENCH soak_failing_tests $(echo "$failing" | grep -c . || true) count"
echo "BENCH soak_time $(( $(date +%s) - start )) s"
[ "$failures" = 0 ]
