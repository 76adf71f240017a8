#!/usr/bin/env bash
# The fuzzers' short form for CI: configures the fuzz build dir (clang, -DPBI_FUZZ=ON,
# ASan + UBSan), builds the pbi-fuzz-* executables (PBI_JOBS, default every core), runs each for a few seconds
# (tests/fuzz/run.sh), exits non-zero on a crash, leak, hang or build failure.
#
#   tests/fuzz/ci.sh                 # configure, build, 10 s per harness
#   tests/fuzz/ci.sh 30              # 30 s per harness
#   tests/fuzz/ci.sh --build-only    # configure and build only
# Environment: PBI_FUZZ_BUILD (default <tree>/build-fuzzers), PBI_DDS (fastdds).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${PBI_FUZZ_BUILD:-$root/build-fuzzers}
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=$root
fi
# The whole tree is configured (only the harnesses and what they link are built).
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPBI_FUZZ=ON -DPBI_DDS="${PBI_DDS:-fastdds}" \
  "${launcher[@]}" >"$build.configure.log" 2>&1 \
  || { tail -20 "$build.configure.log"; exit 1; }
cmake --build "$build" -j"${PBI_JOBS:-$(nproc)}" --target pbi-fuzzers
if [[ ${1:-} == --build-only ]]; then
  exit 0
fi
exec "$here/run.sh" "$@"
