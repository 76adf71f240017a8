#!/bin/sh
# Configures and builds PBI into build/ (or $PBI_BUILD_DIR).
#   PBI_BUILD_TYPE=Release|Debug (default Release), PBI_DDS=fastdds|cyclonedds (default fastdds)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PBI_BUILD_DIR:-$root/build}
type=${PBI_BUILD_TYPE:-Release}
dds=${PBI_DDS:-fastdds}
launcher=""
if command -v ccache >/dev/null 2>&1; then
  # Paths below the repository hash as relative ones, so the second vendor's build reuses
  # every object that does not depend on the vendor.
  export CCACHE_BASEDIR="$root"
  launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
fi
# shellcheck disable=SC2086
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="$type" -DPBI_DDS="$dds" -DPBI_WERROR=ON $launcher >/dev/null
# Two cores: one compile job each, and the linker is light.
cmake --build "$build" -j "${PBI_JOBS:-$(nproc)}"
