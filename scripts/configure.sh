#!/usr/bin/env bash
# Configures a build directory the way the scripts build: Ninja (when the directory is new; an
# existing one keeps its generator) and a unity build, which compiles each target's sources in
# batches of 8 so that the heavy headers (Eigen, nlohmann-json, GoogleTest, CLI11) are parsed
# and instantiated once per batch instead of once per file: a clean build takes about a third of
# the CPU time (docs/performance.md, "Build").
#   scripts/configure.sh BUILD_DIR [CMAKE_ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="$1"
shift
generator=()
[[ -f "$build_dir/CMakeCache.txt" ]] || generator=(-G Ninja)
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_UNITY_BUILD=ON "$@" >/dev/null
