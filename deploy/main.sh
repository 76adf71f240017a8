#!/bin/sh
# Installs what PBI needs, builds it and runs the main job: the embedded default, every
# service on this host with the simulated robot and the simulated person of scenario 1,
# the GUI at the address pbi-display prints, until Ctrl-C. Run as root on Debian 12.
#   deploy/main.sh             the simulated person teaches, runs and corrects program one
#   deploy/main.sh --no-user   no simulated person: you, with the GUI (and a microphone
#                              piped into pbi-speech, see services/speech/README.md)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build=${PBI_BUILD_DIR:-$root/build}
# The launch file names its configs relative to the repository's root.
cd "$root"
if [ "${1:-}" = "--no-user" ]; then
  exec "$build/bin/pbi" up deploy/embedded.launch --without pbi-user
fi
exec "$build/bin/pbi" up deploy/embedded.launch
