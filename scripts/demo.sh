#!/usr/bin/env bash
# The main job: installs missing Debian packages, builds (Release) and plans the example medium
# mission with the default trial vessel, printing the planned routes.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target waverley
build/bin/waverley plan --mission examples/missions/waverley-medium.geojson \
  --vessel examples/vessels/waverley-asv.json
