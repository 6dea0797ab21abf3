#!/usr/bin/env bash
# Writes a throwaway tokens file for a local server (scripts/demo.sh, scripts/cluster.sh):
# DIR/tokens.json with a random operator token and a vehicle token for asv-1, the vehicle token
# alone in DIR/vehicle.token (for waverley-agent --token-file), both readable by the owner only.
# Prints the operator token on stdout.
#   scripts/make-tokens.sh DIR
set -euo pipefail
[[ $# -eq 1 && -d "$1" ]] || { echo "make-tokens: usage: scripts/make-tokens.sh DIR (an existing folder)" >&2; exit 2; }
dir=$1
operator=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
vehicle=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
cat >"$dir/tokens.json" <<JSON
{"tokens": [{"token": "$operator", "role": "operator"},
            {"token": "$vehicle", "role": "vehicle", "vehicle": "asv-1"}]}
JSON
printf '%s\n' "$vehicle" >"$dir/vehicle.token"
chmod 600 "$dir/tokens.json" "$dir/vehicle.token"
echo "$operator"
