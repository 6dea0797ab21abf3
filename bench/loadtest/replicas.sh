#!/usr/bin/env bash
# Issue 15's benchmark: waverley-loadtest through nginx in front of 1 and then 2 replicas on one
# PostgreSQL database (scripts/cluster.sh), 2 replicas with one killed (SIGKILL) a third of the
# way through and restarted (same --replica-id and port) at two thirds, and for reference one
# server on its SQLite file without nginx. Prints, per run, replan p50/p99, replans/s, requests/s
# and errors (the loadtest's summary) and the CPU the replicas, PostgreSQL and nginx used per
# replan (/proc); for the kill run, the replans acknowledged per second and their p50/p99
# before, during and after the outage (the loadtest's --acks file). Summaries go to
# bench/results/replicas-*.json.
#   bench/loadtest/replicas.sh [BUILD_DIR] [VEHICLES] [SECONDS] [MISSION]
#   (default: build 16 60 bench/missions/fleet-30.geojson, issue 4's load)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
vehicles=${2:-16}
seconds=${3:-60}
mission=${4:-bench/missions/fleet-30.geojson}
port=${WAVERLEY_BENCH_PORT:-18480}
results=bench/results
mkdir -p "$results"
loadtest=$build/bin/waverley-loadtest
[[ -x "$loadtest" ]] || { echo "replicas: no $loadtest: build it first" >&2; exit 1; }
command -v jq >/dev/null || { echo "replicas: needs jq (scripts/install-deps.sh)" >&2; exit 1; }
limits=(--replan-rate 0 --telemetry-rate 0)  # the fleet replans back to back

# CPU seconds (user + system) the processes and their live children have used so far.
cpu_of() {
  local total=0 pid
  for pid in "$@"; do
    for p in "$pid" $(pgrep -P "$pid" 2>/dev/null || true); do
      [[ -r /proc/$p/stat ]] || continue
      total=$((total + $(awk '{print $14 + $15}' "/proc/$p/stat")))
    done
  done
  awk -v t="$total" -v hz="$(getconf CLK_TCK)" 'BEGIN { print t / hz }'
}
minus() { awk -v a="$1" -v b="$2" 'BEGIN { print a - b }'; }

# Starts a cluster of $1 replicas; sets token, run, pids[], ports[], pg_uri, pg_pid, nginx_pid.
start_cluster() {
  local out
  out=$(scripts/cluster.sh --build "$build" --replicas "$1" --port "$port" --keep -- "${limits[@]}")
  token=$(sed -n 's/^operator token: \([^ ]*\).*/\1/p' <<<"$out")
  run=$(sed -n 's/^left running; stop it with: \(.*\)\/stop.sh$/\1/p' <<<"$out")
  mapfile -t pids < <(sed -n 's/^replica r[0-9]*: pid \([0-9]*\),.*/\1/p' <<<"$out")
  mapfile -t ports < <(sed -n 's/^replica r[0-9]*: pid [0-9]*, http:\/\/127.0.0.1:\([0-9]*\).*/\1/p' <<<"$out")
  pg_uri=$(sed -n 's/^postgresql: \([^ ]*\).*/\1/p' <<<"$out")
  nginx_pid=$(sed -n 's/.*(nginx pid \([0-9]*\),.*/\1/p' <<<"$out")
  pg_pid=$(head -1 "$run/pg/data/postmaster.pid")
  [[ -n "$token" && -n "$run" ]] || { echo "replicas: cluster.sh said: $out" >&2; exit 1; }
}

load() {  # $1: run name, $2: URL; further args to the loadtest
  local name=$1 url=$2
  shift 2
  "$loadtest" --server "$url" --token "$token" --vehicles "$vehicles" --duration "$seconds" \
    --mission "$mission" --json "$@" >"$results/replicas-$name.json" 2>"$run/$name.log"
}

# One line from a loadtest summary, with the CPU ms per replan of the server(s), PostgreSQL and
# nginx ($2 $3 $4: CPU seconds).
summary() {
  jq -r --arg name "$1" --argjson srv "$2" --argjson pg "$3" --argjson ngx "$4" '
    def r1: . * 10 | round / 10;
    .endpoints["POST /v1/missions/{id}/vehicles/{vid}/replan"] as $r |
    "\($name): replan p50 \($r.p50_ms | r1) ms, p99 \($r.p99_ms | r1) ms; \($r.requests / .duration_s | r1) replans/s, \(.requests_per_s | r1) requests/s, errors \(.errors); CPU per replan: server \($srv * 1000 / $r.requests | r1) ms, PostgreSQL \($pg * 1000 / $r.requests | r1) ms, nginx \($ngx * 1000 / $r.requests | r1) ms"
  ' "$results/replicas-$1.json"
}

measure() {  # $1: run name, then the load's extra args; CPU of the cluster around the load
  local name=$1 s0 p0 n0
  shift
  s0=$(cpu_of "${pids[@]}"); p0=$(cpu_of "$pg_pid"); n0=$(cpu_of "$nginx_pid")
  load "$name" "http://127.0.0.1:$port" "$@" || true
  summary "$name" "$(minus "$(cpu_of "${pids[@]}")" "$s0")" \
    "$(minus "$(cpu_of "$pg_pid")" "$p0")" "$(minus "$(cpu_of "$nginx_pid")" "$n0")"
}

echo "replicas: SQLite, one server, no nginx; $vehicles vehicles, $seconds s, $mission" >&2
run=$(mktemp -d)
token=sqlite-bench-operator-token
echo "{\"tokens\": [{\"token\": \"$token\", \"role\": \"operator\"}]}" >"$run/tokens.json"
"$build/bin/waverley-server" --tokens "$run/tokens.json" --port "$port" --db "$run/bench.db" \
  "${limits[@]}" 2>"$run/server.log" &
sqlite_pid=$!
until grep -q "listening on port" "$run/server.log"; do sleep 0.1; done
s0=$(cpu_of "$sqlite_pid")
load sqlite "http://127.0.0.1:$port" || true
summary sqlite "$(minus "$(cpu_of "$sqlite_pid")" "$s0")" 0 0
kill "$sqlite_pid"
wait "$sqlite_pid" || true
rm -rf "$run"

for n in 1 2; do
  echo "replicas: $n replica(s) on PostgreSQL behind nginx" >&2
  start_cluster "$n"
  measure "$n"
  "$run/stop.sh" 2>/dev/null
done

echo "replicas: 2 replicas, r1 killed at $((seconds / 3)) s and restarted at $((2 * seconds / 3)) s" >&2
start_cluster 2
acks=$run/acks.jsonl
load kill "http://127.0.0.1:$port" --acks "$acks" &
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
  "${limits[@]}" >>"$run/r1.log" 2>&1 &
restarted_pid=$!
wait "$loader" || true
end=$(date +%s.%N)
summary kill 0 0 0 | sed 's/; CPU per replan.*//'
jq -rs --argjson t0 "$t0" --argjson k "$killed" --argjson r "$restarted" --argjson e "$end" '
  def pct(p): sort | if length == 0 then null else .[((length - 1) * p | floor)] * 10 | round / 10 end;
  [.[] | select(.kind == "replan")] as $all |
  ([["before", $t0, $k], ["one replica down", $k, $r], ["after restart", $r, $e]][] as [$name, $a, $b] |
   ([$all[] | select(.at >= $a and .at < $b) | .ms]) as $ms |
   "  \($name): \($ms | length / ($b - $a) | . * 10 | round / 10) replans/s acknowledged, p50 \($ms | pct(0.5)) ms, p99 \($ms | pct(0.99)) ms")
' "$acks"
jq -r '"  failures: \(.failures)"' "$results/replicas-kill.json"
# stop.sh knows the replicas cluster.sh started, not the restarted r1.
kill "$restarted_pid" 2>/dev/null || true
wait "$restarted_pid" 2>/dev/null || true
"$run/stop.sh" 2>/dev/null
