#!/bin/sh
# Installs what PBI needs, builds it and runs the main job: the embedded default
# (simulated robot and simulated user) with every service this tree has, until Ctrl-C.
# Run as root on Debian 12.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build=${PBI_BUILD_DIR:-$root/build}
# The launch file names its configs relative to the repository's root.
cd "$root"
exec "$build/bin/pbi" up deploy/embedded.launch
