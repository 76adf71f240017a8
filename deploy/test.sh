#!/bin/sh
# Installs what PBI needs, builds it and runs every test. The README's test command;
# .ci/run calls it and nothing else. Run as root on Debian 12.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build=${PBI_BUILD_DIR:-$root/build}
cd "$build"
ctest --output-on-failure -j "$(nproc)" --timeout 600
