#!/usr/bin/env bash
# Issue 15's benchmark: waverley-loadtest through nginx in front of 1 and then 2 replicas on one
# PostgreSQL database (scripts/cluster.sh), and 2 replicas with one killed (SIGKILL) a third of
# the way through and restarted (same --replica-id and port) at two thirds. Prints, per run,
# replan p50/p99, requests/s and errors (the loadtest's summary), and for the kill run the
# replans acknowledged per second and their p50/p99 before, during and after the outage (from
# the loadtest's --acks file). Summaries go to bench/results/replicas-*.json.
#   bench/loadtest/replicas.sh [BUILD_DIR] [VEHICLES] [SECONDS]   (default: build 16 60)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
vehicles=${2:-16}
seconds=${3:-60}
port=${WAVERLEY_BENCH_PORT:-18480}
results=bench/results
mkdir -p "$results"
loadtest=$build/bin/waverley-loadtest
[[ -x "$loadtest" ]] || { echo "replicas: no $loadtest: build it first" >&2; exit 1; }
command -v jq >/dev/null || { echo "replicas: needs jq (scripts/install-deps.sh)" >&2; exit 1; }

# Starts a cluster of $1 replicas (replan and telemetry limits off: the fleet replans back to
# back); sets token, run, pids[], ports[].
start_cluster() {
  local out
  out=$(scripts/cluster.sh --build "$build" --replicas "$1" --port "$port" --keep -- \
    --replan-rate 0 --telemetry-rate 0)
  token=$(sed -n 's/^operator token: \([^ ]*\).*/\1/p' <<<"$out")
  run=$(sed -n 's/^left running; stop it with: \(.*\)\/stop.sh$/\1/p' <<<"$out")
  mapfile -t pids < <(sed -n 's/^replica r[0-9]*: pid \([0-9]*\),.*/\1/p' <<<"$out")
  mapfile -t ports < <(sed -n 's/^replica r[0-9]*: pid [0-9]*, http:\/\/127.0.0.1:\([0-9]*\).*/\1/p' <<<"$out")
  pg_uri=$(sed -n 's/^postgresql: \([^ ]*\).*/\1/p' <<<"$out")
  [[ -n "$token" && -n "$run" ]] || { echo "replicas: cluster.sh said: $out" >&2; exit 1; }
}

load() {  # $1: output name; further args to the loadtest
  local name=$1
  shift
  "$loadtest" --server "http://127.0.0.1:$port" --token "$token" --vehicles "$vehicles" \
    --duration "$seconds" --json "$@" >"$results/replicas-$name.json" 2>"$run/$name.log"
}

summary() {  # one line from a loadtest summary
  jq -r --arg name "$1" '
    .endpoints["POST /v1/missions/{id}/vehicles/{vid}/replan"] as $r |
    "\($name): replan p50 \($r.p50_ms | . * 10 | round / 10) ms, p99 \($r.p99_ms | . * 10 | round / 10) ms, \($r.requests) replans; \(.requests_per_s | . * 10 | round / 10) requests/s; errors \(.errors)"
  ' "$results/replicas-$1.json"
}

for n in 1 2; do
  echo "replicas: $n replica(s), $vehicles vehicles, $seconds s" >&2
  start_cluster "$n"
  load "$n" || true
  "$run/stop.sh" 2>/dev/null
  summary "$n"
done

echo "replicas: 2 replicas, r1 killed at $((seconds / 3)) s and restarted at $((2 * seconds / 3)) s" >&2
start_cluster 2
acks=$run/acks.jsonl
load kill --acks "$acks" &
loader=$!
# The fleet starts once its mission is planned: time from its first acknowledgement.
until [[ -s "$acks" ]] && grep -q '"kind":"replan"' "$acks"; do sleep 0.2; done
t0=$(date +%s.%N)
sleep $((seconds / 3))
killed=$(date +%s.%N)
kill -9 "${pids[0]}"
sleep $((seconds / 3))
restarted=$(date +%s.%N)
setsid "$build/bin/waverley-server" --tokens "$run/tokens.json" --host 127.0.0.1 \
  --port "${ports[0]}" --db "$pg_uri" --replica-id r1 --max-connections-per-client 2048 \
  --replan-rate 0 --telemetry-rate 0 >>"$run/r1.log" 2>&1 &
wait "$loader" || true
end=$(date +%s.%N)
summary kill
jq -rs --argjson t0 "$t0" --argjson k "$killed" --argjson r "$restarted" --argjson e "$end" '
  def pct(p): sort | if length == 0 then null else .[((length - 1) * p | floor)] * 10 | round / 10 end;
  [.[] | select(.kind == "replan")] as $all |
  ([["before", $t0, $k], ["one replica down", $k, $r], ["after restart", $r, $e]][] as [$name, $a, $b] |
   ([$all[] | select(.at >= $a and .at < $b) | .ms]) as $ms |
   "  \($name): \($ms | length / ($b - $a) | . * 10 | round / 10) replans/s acknowledged, p50 \($ms | pct(0.5)) ms, p99 \($ms | pct(0.99)) ms")
' "$acks"
"$run/stop.sh" 2>/dev/null
