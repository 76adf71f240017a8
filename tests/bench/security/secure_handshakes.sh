#!/bin/sh
# The secure handshake bench (`pbi bench secure-handshakes`): starts the services of
# deploy/secure.launch (pbi up, a lab PKI made by make-lab-pki.sh in a temporary directory)
# LAUNCHES times, and counts the launches in which some pair of participants had not
# authenticated each other within 20 s (PBI_BUS_TRACE=1 makes each participant print every
# peer it authenticated: 7 services, 42 lines). The same number of launches, interleaved,
# use the Fast DDS profiles with multicast discovery, as make-lab-pki.sh made them before
# it discovered by unicast (deploy/dds/secure/README.md: Fast DDS 2.9.1 left a pair stuck
# in about half of those launches under load). A Cyclone DDS build reads its own profiles,
# which the two modes share.
#
#   secure_handshakes.sh --bin DIR --vendor V [--launches N] [--quick]
# Ends with BENCH secure_stuck_launches_unicast and _multicast (count of launches with a
# stuck pair) and BENCH secure_launches (per mode). Exit 1 when a unicast launch stuck.
set -eu
root=$(cd "$(dirname "$0")/../../.." && pwd)
bin=$root/build/bin
vendor=fastdds
launches=20
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --vendor) vendor=$2; shift 2 ;;
    --launches) launches=$2; shift 2 ;;
    --quick) launches=3; shift ;;
    *) echo "secure_handshakes.sh: unknown argument '$1' (--bin DIR, --vendor V, --launches N, --quick)" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d /tmp/pbi-secure-handshakes-XXXXXX)
trap 'rm -rf "$work"' EXIT INT TERM
"$root/deploy/dds/secure/make-lab-pki.sh" "$work/unicast" > /dev/null
# The multicast mode: the same PKI without the discovery lines make-lab-pki.sh adds.
cp -r "$work/unicast" "$work/multicast"
for f in "$work"/multicast/fastdds/*.xml; do
  sed -i -e "s#$work/unicast/#$work/multicast/#g" -e '/<maxInitialPeersRange>/d' \
    -e '/^ *<builtin>$/,/^ *<\/builtin>$/d' "$f"
done
grep -q initialPeersList "$work"/unicast/fastdds/user.xml || { echo "secure_handshakes.sh: make-lab-pki.sh made no unicast discovery" >&2; exit 1; }
! grep -q initialPeersList "$work"/multicast/fastdds/user.xml || { echo "secure_handshakes.sh: the multicast profiles kept their peers" >&2; exit 1; }
# secure.launch with pbi-display on a free port (8080 may be taken).
sed -e 's/ pbi-display --config deploy\/display.yaml/& --port 0/' "$root/deploy/secure.launch" > "$work/secure.launch"
expected=42

# One launch with the PKI in $1, log $2; prints how many authentications it saw.
launch() {
  (cd "$root" && PBI_DOMAIN=${PBI_DOMAIN:-91} PBI_BUS_TRACE=1 PBI_SECURE_DIR=$1 XDG_DATA_HOME=$work/data \
    exec setsid "$bin/pbi" up "$work/secure.launch" > "$2" 2>&1) &
  pid=$!
  n=0
  for _ in $(seq 100); do
    n=$(grep -c ' authenticated$' "$2" 2>/dev/null || true)
    [ "${n:-0}" -ge $expected ] && break
    sleep 0.2
  done
  kill -INT -"$pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  kill -KILL -"$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  echo "${n:-0}"
}

stuck_unicast=0
stuck_multicast=0
for i in $(seq "$launches"); do
  for mode in unicast multicast; do
    n=$(launch "$work/$mode" "$work/$mode-$i.log")
    if [ "$n" -lt $expected ]; then
      echo "secure_handshakes: launch $i ($mode): $n of $expected authentications; unpaired:" \
        $(grep ' authenticated$' "$work/$mode-$i.log" | awk '{print $2}' | sed 's/@.*//' | sort | uniq -c |
          awk -v e=6 '$1 < e {print $2}')
      if [ $mode = unicast ]; then stuck_unicast=$((stuck_unicast + 1)); else stuck_multicast=$((stuck_multicast + 1)); fi
    fi
  done
done
echo "BENCH secure_launches $launches count"
echo "BENCH secure_stuck_launches_unicast_$vendor $stuck_unicast count"
echo "BENCH secure_stuck_launches_multicast_$vendor $stuck_multicast count"
[ "$stuck_unicast" = 0 ]
