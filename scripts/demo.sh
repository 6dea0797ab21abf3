#!/usr/bin/env bash
# The main job, end to end: installs missing Debian packages, builds (Release), starts the
# planning server on loopback with a fresh database and freshly generated tokens, submits the
# medium example mission, then starts one simulated vehicle (waverley-agent --sim) at 20x real
# time, in the weather the mission forecast (3 m/s from the west with 1 m/s gusts, 0.05 m/s
# current towards 160 degrees; --wind/--current for weather the planner was not told about). The
# mission's events are printed as the server sees them (its event stream): plan, tasks done,
# skips, replans asked and received, home. Finally the agent's summary, the planned energy of
# each task and of the route (mean and 90 % interval) against what the vehicle used, and where
# its logs are; the server is stopped with SIGTERM. The server also serves the operator page
# (web/, built with npm): its URL and the operator token are printed first; with --keep the
# server stays up after the flight (Ctrl-C stops it), and --speedup 1 flies in real time, so that
# a person can watch the vehicle on the page.
#   scripts/demo.sh [--speedup X] [--wind SPEED,FROM_DEG,GUST] [--current SPEED,TO_DEG] [--keep]
set -euo pipefail
cd "$(dirname "$0")/.."
speedup=20
wind="3,270,1"
current="0.05,160"
keep=false
while [[ $# -gt 0 ]]; do
  case "$1" in
    --speedup) speedup="$2"; shift 2 ;;
    --wind) wind="$2"; shift 2 ;;
    --current) current="$2"; shift 2 ;;
    --keep) keep=true; shift ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
scripts/install-deps.sh
scripts/configure.sh build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target waverley-server waverley-agent
(cd web && npm ci --no-audit --no-fund --silent && npm run --silent build) >/dev/null

out=$(mktemp -d /tmp/waverley-demo.XXXXXX)
operator=$(scripts/make-tokens.sh "$out")

build/bin/waverley-server --port 0 --db "$out/waverley.db" --tokens "$out/tokens.json" \
  --web web/dist 2>"$out/server.log" &
server_pid=$!
pids=("$server_pid")
trap 'kill "${pids[@]}" 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  port=$(sed -n 's/.*listening on port \([0-9]*\).*/\1/p' "$out/server.log")
  [[ -n "$port" ]] && break
  sleep 0.1
done
[[ -n "${port:-}" ]] || { cat "$out/server.log" >&2; exit 1; }
url="http://127.0.0.1:$port"
echo "server: $url (database, tokens and logs in $out)"
echo "operator page: $url/  (sign in with the operator token $operator)"

api() {  # api TOKEN METHOD PATH [BODY-FILE]
  local args=(-sS --fail-with-body -H "Authorization: Bearer $1" -X "$2" "$url$3")
  [[ $# -ge 4 ]] && args+=(-H "Content-Type: application/json" --data-binary "@$4")
  curl "${args[@]}"
}

id=$(api "$operator" POST /v1/missions examples/missions/waverley-medium.geojson | jq -r .id)
echo "mission $id queued; planning (10,000 Monte Carlo samples)..."
api "$operator" GET "/v1/missions/$id?wait=120" | jq -c '{status, plan_version}'
api "$operator" GET "/v1/missions/$id/plan" | tee "$out/plan.json" | jq -r '
  "plan v\(.plan_version): reward \(.reward) of \(.reward_available), status \(.status)",
  (.vehicles[] | "  \(.id): \(.tasks | join(" -> "))",
   "    energy \(.energy_mean_j | round) J +- \(.energy_std_j | round) of \(.budget_j) J,"
   + " thresholds delta_b \(.thresholds.delta_b) delta_p \(.thresholds.delta_p)"
   + " delta_t \(.thresholds.delta_t)")'

# The shore's view: the mission's event stream, one line per event (telemetry left out).
curl -sS -N -H "Authorization: Bearer $operator" "$url/v1/missions/$id/events" |
  while IFS= read -r line; do
    case "$line" in
      "event: "*) type=${line#event: } ;;
      "data: "*)
        [[ "${type:-}" == telemetry || "${type:-}" == status ]] && continue
        jq -r --arg type "$type" '
          def r: . * 10 | round / 10;
          if $type == "vehicle_event" then
            "  [\(.vehicle)] \(.kind)"
            + (if .task then " \(.task)" else "" end)
            + (if .energy_j then " (\(.energy_j | round) J, predicted \(.predicted_j | round) J)" else "" end)
            + (if .s_p then " plan survival \(.s_p | . * 1000 | round / 1000)" else "" end)
            + (if .s_t then " task survival \(.s_t | . * 1000 | round / 1000)" else "" end)
            + (if (.tasks | type) == "array" then ": \(if (.tasks | length) > 0 then .tasks | join(" -> ") else "home" end)" else "" end)
            + (if .reason then " (\(.reason))" else "" end)
          elif $type == "replan" then "  shore: replanned \(.vehicle) -> plan v\(.plan_version)"
          else "  shore: \($type) \(. | tostring)" end' <<<"${line#data: }" || true ;;
    esac
  done &
pids+=($!)

echo "vehicle asv-1 (simulated, wind $wind, current $current, ${speedup}x real time):"
build/bin/waverley-agent --server "$url" --token-file "$out/vehicle.token" --mission "$id" \
  --vehicle asv-1 --sim --wind "$wind" --current "$current" --speedup "$speedup" \
  --log "$out/agent" \
  >"$out/agent.out" 2>"$out/agent.err" || { cat "$out/agent.err" >&2; exit 1; }
sleep 1  # the last events reach the stream
echo "summary:"
sed -n '/^{$/,$p' "$out/agent.out" | jq -c '{tasks_completed, tasks_skipped, reward,
  energy_planned_j: (.energy_planned_j | round), energy_used_j: (.energy_used_j | round),
  replans, returned_home, stranded, events}'
# Planned against used: each task of the first plan (the leg that ends at it, its hold included)
# and the route, as the agent's energy monitor counted them.
echo "planned (mean, 90 % interval) against used:"
jq -r --slurpfile events "$out/agent/events.jsonl" '
  def r: round;
  def interval: if .p05_j then " [\(.p05_j | r), \(.p95_j | r)]" else " +- \(.std_j | r)" end;
  def verdict($used): if .p05_j == null then ""
    elif $used >= .p05_j and $used <= .p95_j then "  inside" else "  OUTSIDE" end;
  ($events | map(select(.kind == "task_done")) | map({(.task): .energy_j}) | add // {}) as $used
  | ($events | map(select(.kind == "home")) | first) as $home
  | .vehicles[0] as $v
  | ($v.legs[] | select($used[.to] != null)
     | "  \(.to): planned \(.mean_j | r) J\(interval), used \($used[.to] | r) J"
       + verdict($used[.to])),
    ($v.energy + {mean_j: $v.energy_mean_j, std_j: $v.energy_std_j}
     | "  route: planned \(.mean_j | r) J\(interval), used "
       + (if $home then "\($home.energy_used_j | r) J" + verdict($home.energy_used_j)
          else "(not home)" end))' "$out/plan.json"
echo "agent logs: $out/agent (timeseries.csv, events.jsonl, summary.json)"

if $keep; then
  echo "the server keeps running for the page at $url/ (Ctrl-C stops it)"
  wait "$server_pid" || true
fi
kill -TERM "$server_pid"
wait "$server_pid" || true
echo "server stopped; its request log: $out/server.log"
