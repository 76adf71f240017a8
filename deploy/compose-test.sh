#!/bin/sh
# Scenario 1 with every service in its own container (deploy/compose.yaml) under podman
# and podman-compose: builds the image, starts the services, runs the simulated person
# until the scenario ends, then checks the stored program and where the robot ended.
# Run as root on Debian 12:
#   deploy/compose-test.sh                   the whole image (docker/Dockerfile), built from
#                                            the sources: about 40 min on 2 cores
#                                            (PBI_JOBS=1: one compile job)
#   deploy/compose-test.sh --prebuilt build  the runtime image from a tree built outside
#                                            (Fast DDS, deploy/build.sh): what deploy/test.sh runs
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
prebuilt=""
if [ "${1:-}" = --prebuilt ]; then
  prebuilt=$(cd "${2:?--prebuilt needs the build directory}" && pwd)
fi
project=pbi-compose-test
compose() { podman-compose -p "$project" -f deploy/compose.yaml "$@"; }

# podman (deploy/debian-packages.txt), and a debian:bookworm base image made locally (no
# registry is reachable here).
command -v podman-compose >/dev/null 2>&1 || apt-get install -y -qq podman podman-compose runc debootstrap >/dev/null
[ -f /etc/containers/containers.conf ] || {
  mkdir -p /etc/containers
  printf '[containers]\ndefault_ulimits = ["nofile=4096:4096", "nproc=4096:4096"]\n[engine]\nruntime = "runc"\n' \
    > /etc/containers/containers.conf
}
if ! podman image exists docker.io/library/debian:bookworm; then
  mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources)
  rootfs=$(mktemp -d)
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null
  tar -C "$rootfs" -c . | podman import - docker.io/library/debian:bookworm >/dev/null
  rm -rf "$rootfs"
fi
if [ -n "$prebuilt" ]; then
  # The services and the pbi tool of the built tree, with the packages their libraries
  # come from, in an image at the build stage's paths; the runtime stage takes them.
  echo "== the runtime image from $prebuilt/bin" >&2
  stage=$(mktemp -d)
  mkdir -p "$stage/build/bin"
  for exe in pbi pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-display pbi-foxglove pbi-user pbi-glove; do
    cp "$prebuilt/bin/$exe" "$stage/build/bin/"
  done
  docker/runtime-packages.sh "$stage/build/bin" > "$stage/build/runtime-packages.txt"
  printf 'FROM scratch\nCOPY build/ /build/\n' > "$stage/Dockerfile"
  podman build --pull=never -q -t pbi-prebuilt -f "$stage/Dockerfile" "$stage" >/dev/null
  rm -rf "$stage"
  podman build --pull=never --build-arg PBI_BINARIES=localhost/pbi-prebuilt --target runtime \
    -t pbi -f docker/Dockerfile .
else
  echo "== building the image" >&2
  # The host's CA bundle, for npm behind a TLS-inspecting proxy (docker/Dockerfile).
  podman build --pull=never -v /etc/ssl/certs:/etc/ssl/host-certs:ro --build-arg PBI_JOBS="${PBI_JOBS:-}" \
    -t pbi -f docker/Dockerfile .
fi

trap 'compose down -v >/dev/null 2>&1 || true' EXIT
echo "== starting the services and the simulated person" >&2
compose up -d
# The person (pbi-user --stay) prints DONE when scenario 1 is over, or why it failed.
user=$(podman ps --filter "label=io.podman.compose.project=$project" --format '{{.Names}}' | grep '_user_' | head -n 1)
[ -n "$user" ] || { echo "compose-test: no user container" >&2; exit 1; }
deadline=$(( $(date +%s) + 600 ))
until podman logs "$user" 2>&1 | grep -q '^DONE$'; do
  if podman logs "$user" 2>&1 | grep -q '^pbi-user: '; then
    podman logs "$user" 2>&1 | grep '^pbi-user: ' >&2
    exit 1
  fi
  [ "$(date +%s)" -lt "$deadline" ] || { echo "compose-test: scenario 1 not done within 600 s" >&2; exit 1; }
  sleep 5
done
echo "== checking" >&2
programs=$(compose run --rm interpret pbi program list --file /var/lib/pbi/programs.pb)
echo "$programs"
echo "$programs" | grep -q '^one ' || { echo "compose-test: no program 'one' stored" >&2; exit 1; }
# Where the robot truly is (the simulation's ground truth), and where it believes it is.
truth=$(compose run --rm robot pbi topic echo pbi/sim/truth -n 1 --timeout 20)
state=$(compose run --rm robot pbi topic echo pbi/robot/state -n 1 --timeout 20)
python3 - "$truth" "$state" <<'PY'
import json, math, sys
# podman-compose prints its own lines around the sample: take the JSON one.
def pose(text):
    s = json.loads([l for l in text.splitlines() if l.startswith("{")][-1])
    return s["pose"]["x"], s["pose"]["y"]
(x, y), (bx, by) = pose(sys.argv[1]), pose(sys.argv[2])
d = math.hypot(x - 3.2, y - 0.2)
print(f"robot truly at {x:.2f} {y:.2f}, {d:.2f} m from the program's second point; believes {bx:.2f} {by:.2f}")
sys.exit(0 if d < 0.35 and math.hypot(x - bx, y - by) < 0.3 else 1)
PY
echo "compose-test: scenario 1 passed in containers" >&2
