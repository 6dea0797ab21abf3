#!/usr/bin/env bash
# Runs every test: installs missing Debian packages, configures and builds (Release), runs ctest.
#   scripts/test.sh              Release build in build/
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build_dir=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [[ "${1:-}" == "--sanitize" ]]; then
  build_dir=build-asan
  # -O1 with line tables: what the sanitizers' documentation recommends for reasonable speed
  # with usable stack traces, and far quicker to compile than -O2 -g.
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
         -DWAVERLEY_SANITIZE=ON -DWAVERLEY_BUILD_BENCH=OFF)
fi
[[ "${CI:-}" == "true" ]] && flags+=(-DWAVERLEY_WERROR=ON)
scripts/configure.sh "$build_dir" "${flags[@]}"
cmake --build "$build_dir" -j "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
# The operator page in a real browser against this build's server and agent (once: the
# sanitizers add nothing to JavaScript).
if [[ "$build_dir" == build ]]; then
  (cd web && npm ci --no-audit --no-fund && npm run build &&
     WAVERLEY_BIN_DIR="$PWD/../$build_dir/bin" npm test)
fi
