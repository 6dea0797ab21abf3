#!/usr/bin/env bash
# The storage soak of issue 11: a waverley-server on a fresh database under waverley-loadtest
# (V vehicles replanning back to back and posting telemetry at 1 Hz) for S seconds, sampling the
# server's RSS and the database's size (file + WAL) every INTERVAL seconds. Prints the samples,
# then the load test's replan p50/p99, errors and requests, and the RSS and database maxima.
#   bench/loadtest/soak.sh [BUILD_DIR] [VEHICLES] [SECONDS] [INTERVAL]   (default build 64 600 30)
# Extra server options go in SOAK_SERVER_ARGS (e.g. "--keep-plan-versions 20"); the mission in
# SOAK_MISSION (default bench/missions/fleet-30.geojson).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
vehicles=${2:-64}
seconds=${3:-600}
interval=${4:-30}
mission=${SOAK_MISSION:-bench/missions/fleet-30.geojson}
work=$(mktemp -d /tmp/waverley-soak.XXXXXX)
token=soak-operator-token-0123456789
echo "{\"tokens\": [{\"token\": \"$token\", \"role\": \"operator\"}]}" >"$work/tokens.json"
db="$work/soak.db"

# shellcheck disable=SC2086  # SOAK_SERVER_ARGS is a list of options
"$build/bin/waverley-server" --tokens "$work/tokens.json" --port 0 --db "$db" \
  --max-vehicles "$vehicles" ${SOAK_SERVER_ARGS:-} 2>"$work/server.log" &
server=$!
cleanup() {
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
}
trap cleanup EXIT
port=""
for _ in $(seq 100); do
  port=$(sed -n 's/.*listening on port \([0-9]*\).*/\1/p' "$work/server.log" | head -1)
  [[ -n $port ]] && break
  sleep 0.1
done
[[ -n $port ]] || { cat "$work/server.log" >&2; exit 1; }

"$build/bin/waverley-loadtest" --server "http://127.0.0.1:$port" --token "$token" \
  --vehicles "$vehicles" --duration "$seconds" --mission "$mission" --json \
  >"$work/loadtest.json" 2>"$work/loadtest.log" &
load=$!

size() { du -cb "$db" "$db-wal" 2>/dev/null | tail -1 | cut -f1; }
rss() { awk '/VmRSS/ {print $2}' "/proc/$server/status"; }
echo "elapsed_s rss_kib db_bytes"
start=$(date +%s)
max_rss=0
max_db=0
while kill -0 "$load" 2>/dev/null; do
  r=$(rss)
  d=$(size)
  ((r > max_rss)) && max_rss=$r
  ((d > max_db)) && max_db=$d
  echo "$(($(date +%s) - start)) $r $d"
  for _ in $(seq "$interval"); do
    kill -0 "$load" 2>/dev/null || break
    sleep 1
  done
done
wait "$load" || { cat "$work/loadtest.log" >&2; exit 1; }
echo "$(($(date +%s) - start)) $(rss) $(size) (end)"
jq -r --arg rss "$max_rss" --arg db "$max_db" '
  .endpoints["POST /v1/missions/{id}/vehicles/{vid}/replan"] as $r |
  .endpoints["POST /v1/missions/{id}/vehicles/{vid}/telemetry"] as $t |
  "replans \($r.requests): p50 \($r.p50_ms) ms, p99 \($r.p99_ms) ms, max \($r.max_ms) ms\n" +
  "telemetry \($t.requests): p50 \($t.p50_ms) ms, p99 \($t.p99_ms) ms\n" +
  "errors \(.errors) \(.failures)\nrequests/s \(.requests_per_s)\n" +
  "max RSS \($rss) KiB, max database \($db) bytes"' "$work/loadtest.json"
cp "$work/loadtest.json" "${SOAK_JSON:-/dev/null}"
rm -rf "$work"
