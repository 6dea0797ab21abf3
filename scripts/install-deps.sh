#!/usr/bin/env bash
# Installs the Debian packages waverley builds with, only those missing. Needs root or sudo.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libceres-dev libnlopt-cxx-dev libnlopt-dev
  libcpp-httplib-dev nlohmann-json3-dev libgeographiclib-dev libsqlite3-dev
  libcli11-dev libspdlog-dev libgtest-dev libgmock-dev
  libvalijson-dev  # the server tests validate every answer against /openapi.json
  libopenmpi-dev openmpi-bin  # campaigns split over MPI ranks (mpirun -np N waverley campaign)
  openssl  # the TLS test makes a self-signed certificate
  curl jq  # the demo talks to the server
  postgresql libpq-dev  # the PostgreSQL store and its tests (scripts/pg-cluster.sh)
  nginx  # scripts/cluster.sh: server replicas behind it (Debian 12's nginx, core modules)
)
# The operator page (web/): Node and npm build it and run its tests, which drive Chromium. A
# machine that already has node and npm from elsewhere (NodeSource) keeps them.
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)
command -v chromium >/dev/null || packages+=(chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  echo "installing: ${missing[*]}" >&2
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
