#!/bin/sh
# Installs what PBI needs, builds it and runs every test, on each DDS vendor: Fast DDS in
# build/, Cyclone DDS in build-cyclonedds/ (PBI_VENDORS="fastdds" for one), then the
# fuzzers' short form (tests/fuzz/ci.sh in build-fuzzers/, PBI_FUZZ_SECONDS per harness,
# 0 to skip). The README's test command; .ci/run calls it and nothing else. Run as root
# on Debian 12.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
for vendor in ${PBI_VENDORS:-fastdds cyclonedds}; do
  if [ "$vendor" = fastdds ]; then build=$root/build; else build=$root/build-$vendor; fi
  echo "== $vendor: building in $build" >&2
  PBI_DDS=$vendor PBI_BUILD_DIR=$build "$root/deploy/build.sh"
  echo "== $vendor: testing" >&2
  # A test that fails is run once more (--repeat until-pass:2): the suite starts real
  # processes over DDS on a loaded machine, and a failure on both runs is a failure. Every
  # failed run, also one that passed on its second, is listed at the end, so a flaky test
  # stays visible.
  mkdir -p "$build/Testing"
  log=$build/Testing/test-sh.log
  (cd "$build" && if ctest --output-on-failure -j "$(nproc)" --timeout 600 --repeat until-pass:2; then
     echo 0 > "$log.status"; else echo $? > "$log.status"; fi) 2>&1 | tee "$log"
  status=$(cat "$log.status")
  grep -E '\*\*\*(Failed|Timeout|Exception)' "$log" | sed "s/^/== $vendor: a failed run: /" >&2 || true
  [ "$status" = 0 ] || exit "$status"
done
if [ "${PBI_FUZZ_SECONDS:-5}" != 0 ]; then
  echo "== fuzzers: ${PBI_FUZZ_SECONDS:-5} s per harness (the long form: tests/fuzz/run.sh --runs 1000000)" >&2
  "$root/tests/fuzz/ci.sh" "${PBI_FUZZ_SECONDS:-5}"
fi
