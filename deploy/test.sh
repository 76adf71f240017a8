#!/bin/sh
# Installs what PBI needs, builds it and runs every test once, on each DDS vendor: Fast DDS
# in build/, Cyclone DDS in build-cyclonedds/; then scenario 1 in containers from the compose
# file (deploy/compose-test.sh --prebuilt build/) and the fuzzers' short form
# (tests/fuzz/ci.sh in build-fuzzers/, PBI_FUZZ_SECONDS per harness). The README's test
# command; .ci/run calls it and nothing else. Run as root on Debian 12.
#
# A green run means what it says: no test is retried; a test that cannot exercise its
# capability (a browser, network namespaces, a sound server, NATOPS, the other vendor,
# Foxglove's npm client) fails instead of skipping (PBI_REQUIRE_ALL=1,
# tests/support/capability.hpp); the only tests left out are those named in
# tests/quarantine.txt, printed on every run. At the end
# it prints the capabilities exercised and the counts of tests run, failed and skipped.
#   PBI_VENDORS="fastdds"   one vendor (a developer's shortcut; the capability check fails)
#   PBI_REQUIRE_ALL=0       skip, not fail, where a capability is missing (not in CI)
#   PBI_FUZZ_SECONDS=0      no fuzzers
#   PBI_COMPOSE=0           no containers
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
export PBI_REQUIRE_ALL="${PBI_REQUIRE_ALL:-1}"
vendors=${PBI_VENDORS:-fastdds cyclonedds}
"$root/deploy/install-deps.sh"

# tests/quarantine.txt: one "[VENDOR:]TestName  reason" per line; those tests are not run
# (on that vendor only, when one is named).
quarantine=$(grep -v '^[[:space:]]*\(#\|$\)' "$root/tests/quarantine.txt" || true)
if [ -n "$quarantine" ]; then
  echo "== quarantined (tests/quarantine.txt), not run:" >&2
  echo "$quarantine" | sed 's/^/==   /' >&2
else
  echo "== quarantine: empty (tests/quarantine.txt)" >&2
fi
# The ctest -E expression of the tests quarantined on vendor $1 (empty: none).
excluded_on() {
  echo "$quarantine" | awk -v v="$1" '
    NF { name = $1; if (index(name, ":")) { split(name, p, ":"); if (p[1] != v) next; name = p[2] }
         out = out (out == "" ? "" : "|") "^" name "$" }
    END { print out }'
}

summary=$(mktemp)
trap 'rm -f "$summary"' EXIT
status=0
for vendor in $vendors; do
  if [ "$vendor" = fastdds ]; then build=$root/build; else build=$root/build-$vendor; fi
  echo "== $vendor: building in $build" >&2
  PBI_DDS=$vendor PBI_BUILD_DIR=$build "$root/deploy/build.sh"
  echo "== $vendor: testing" >&2
  mkdir -p "$build/Testing"
  log=$build/Testing/test-sh.log
  exclude=$(excluded_on "$vendor")
  (cd "$build" && if ctest --output-on-failure -j "$(nproc)" --timeout 600 ${exclude:+-E "$exclude"}; then
     echo 0 > "$log.status"; else echo $? > "$log.status"; fi) 2>&1 | tee "$log"
  [ "$(cat "$log.status")" = 0 ] || status=1
  # One line per test: "<vendor> <result> <name>".
  sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \(.*[^ .]\) \.\.*[* ]*\([A-Za-z]*\).*/\2|\1/p' "$log" |
    awk -F'|' '{gsub(/ /, "_", $2); print $1, $2}' |
    sed "s/^/$vendor /" >> "$summary"
done

compose="not run (PBI_COMPOSE=0, or no Fast DDS build)"
case " $vendors " in *" fastdds "*)
  if [ "${PBI_COMPOSE:-1}" != 0 ]; then
    echo "== containers: scenario 1 from deploy/compose.yaml, the runtime image from build/" >&2
    t0=$(date +%s)
    if "$root/deploy/compose-test.sh" --prebuilt "$root/build"; then compose="passed"; else compose="FAILED"; status=1; fi
    compose="$compose ($(( $(date +%s) - t0 )) s)"
  fi ;;
esac

fuzz="not run (PBI_FUZZ_SECONDS=0)"
if [ "${PBI_FUZZ_SECONDS:-5}" != 0 ]; then
  echo "== fuzzers: ${PBI_FUZZ_SECONDS:-5} s per harness (the long form: tests/fuzz/run.sh --runs 1000000)" >&2
  if "$root/tests/fuzz/ci.sh" "${PBI_FUZZ_SECONDS:-5}"; then fuzz="passed"; else fuzz="FAILED"; status=1; fi
fi

# What the run exercised: a capability counts when at least one of its tests passed on a
# vendor and none of them failed or skipped.
echo "== capabilities exercised:" >&2
missing=0
capability() {  # name, extended regex of test names
  passed=$(awk -v re="$2" '$3 ~ re && $2 == "Passed" {print $1}' "$summary" | sort -u | tr '\n' ' ')
  other=$(awk -v re="$2" '$3 ~ re && $2 != "Passed" {n++} END {print n + 0}' "$summary")
  if [ -n "$passed" ] && [ "$other" = 0 ]; then
    echo "==   $1: yes (${passed% })" >&2
  else
    echo "==   $1: NO ($other failed or skipped; passed on: ${passed:-none})" >&2
    missing=1
  fi
}
capability "browsers (headless Chromium)" '^Browser\.'
capability "network namespaces (several hosts)" '^Multihost\.'
capability "DDS-Security on the wire" '^Security\.TrafficOnTheWire'
capability "DDS-Security, every service (secure.launch)" '^SecureLaunch\.'
capability "PulseAudio microphone" '^SpeechProcess\.PulseAudio'
capability "ALSA microphone" '^SpeechProcess\.Alsa'
capability "both vendors on one wire (interop)" '^Interop\.'
capability "Foxglove's own client and decoders (npm)" '^Foxglove\.'
capability "NATOPS" '^(NatopsBench\.|NatopsCheck\.|UeaTs\.Natops)'
echo "==   containers (compose file): $compose" >&2
case "$compose" in passed*) ;; *) missing=1 ;; esac
echo "==   vendors: $vendors" >&2
for v in fastdds cyclonedds; do
  case " $vendors " in *" $v "*) ;; *) missing=1 ;; esac
done
echo "==   fuzzers: $fuzz" >&2
[ "$fuzz" = passed ] || missing=1
for vendor in $vendors; do
  awk -v v="$vendor" '$1 == v {n++; if ($2 == "Passed") p++; else if ($2 == "Skipped") s++; else f++}
    END {printf "== %s: %d tests ran, %d passed, %d failed, %d skipped\n", v, n, p, f, s}' "$summary" >&2
done
if [ "$PBI_REQUIRE_ALL" = 1 ]; then
  skipped=$(awk '$2 == "Skipped"' "$summary" | wc -l)
  [ "$skipped" = 0 ] || { echo "== $skipped skipped test(s): PBI_REQUIRE_ALL=1 allows none" >&2; status=1; }
  [ "$missing" = 0 ] || { echo "== a capability was not exercised: PBI_REQUIRE_ALL=1 requires every one" >&2; status=1; }
fi
exit "$status"
