#!/bin/sh
# Several PBI hosts on one machine: network namespaces joined by veth links to a bridge.
#
#   hosts.sh up TAG [OWNER_PID]   create pbi-TAG-lan (the bridge) and pbi-TAG-h1..h3
#   hosts.sh down TAG             end the processes still on them and remove them (also
#                                 safe when half of them exist)
#   hosts.sh check                exit 0 when namespaces can be created here (root, CAP_NET_ADMIN)
#
# Each host namespace has lo and eth0 (10.77.0.N/24, N = 1..3, multicast routed on eth0);
# pbi-TAG-lan has the bridge br0 and the host ends hN of the veth links. Nothing is created
# in the calling namespace, so runs with different TAGs (include the pid) do not collide.
# `up` removes what it made if a step fails; with OWNER_PID it also leaves a watcher that
# removes everything when that process is gone (a test killed by its timeout).
# Run a command on a host with `ip netns exec pbi-TAG-h1 CMD`.
set -eu

HOSTS="1 2 3"

down() {
    tag=$1
    # Processes still running on the hosts (a test killed before it stopped them) end too.
    pids=""
    for n in $HOSTS; do
        pids="$pids $(ip netns pids "pbi-$tag-h$n" 2>/dev/null || true)"
    done
    if [ -n "$(echo $pids)" ]; then
        kill -TERM $pids 2>/dev/null || true
        sleep 2
        kill -KILL $pids 2>/dev/null || true
    fi
    for n in $HOSTS; do
        ip netns del "pbi-$tag-h$n" 2>/dev/null || true
    done
    ip netns del "pbi-$tag-lan" 2>/dev/null || true  # takes the bridge and the veth ends with it
}

up() {
    tag=$1
    owner=${2:-}
    lan="pbi-$tag-lan"
    trap 'down "$tag"' EXIT
    ip netns add "$lan"
    ip -n "$lan" link set lo up
    ip -n "$lan" link add br0 type bridge mcast_snooping 0
    ip -n "$lan" link set br0 up
    for n in $HOSTS; do
        h="pbi-$tag-h$n"
        ip netns add "$h"
        ip -n "$h" link set lo up
        ip -n "$lan" link add "h$n" type veth peer name eth0 netns "$h"
        ip -n "$lan" link set "h$n" master br0
        ip -n "$lan" link set "h$n" up
        ip -n "$h" addr add "10.77.0.$n/24" dev eth0
        ip -n "$h" link set eth0 up multicast on
        ip -n "$h" route add 224.0.0.0/4 dev eth0
    done
    # Wait until the bridge forwards on every port (STP is off: at once, but not before
    # the links are up).
    tries=0
    while [ "$(bridge -n "$lan" link show | grep -c 'state forwarding')" -lt 3 ]; do
        tries=$((tries + 1))
        [ $tries -le 50 ] || { echo "hosts.sh: the bridge in $lan does not forward" >&2; exit 1; }
        sleep 0.1
    done
    trap - EXIT
    if [ -n "$owner" ]; then
        # Detached: removes the namespaces once the owner is gone, whatever way it ended.
        (
            trap '' HUP INT
            while kill -0 "$owner" 2>/dev/null; do sleep 1; done
            down "$tag"
        ) </dev/null >/dev/null 2>&1 &
    fi
}

check() {
    tag="chk$$"
    ip netns add "pbi-$tag-lan" 2>/dev/null || { echo "cannot create a network namespace (needs root / CAP_NET_ADMIN)"; exit 1; }
    ok=0
    ip -n "pbi-$tag-lan" link add br0 type bridge 2>/dev/null || ok=1
    ip netns del "pbi-$tag-lan"
    [ $ok = 0 ] || { echo "cannot create a bridge in a network namespace"; exit 1; }
}

case "${1:-}" in
up) [ $# -ge 2 ] || { echo "usage: $0 up TAG [OWNER_PID]" >&2; exit 2; }; up "$2" "${3:-}" ;;
down) [ $# -ge 2 ] || { echo "usage: $0 down TAG" >&2; exit 2; }; down "$2" ;;
check) check ;;
*) echo "usage: $0 up TAG [OWNER_PID] | down TAG | check" >&2; exit 2 ;;
esac
