#!/usr/bin/env bash
# The main job: installs missing Debian packages, builds (Release), starts the planning server
# on loopback with a fresh database and freshly generated tokens, submits the medium example
# mission, prints the plan, asks for one replan as the vehicle would after its first task,
# writes the GeoJSON and QGroundControl exports, and stops the server with SIGTERM.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target waverley waverley-server

out=$(mktemp -d /tmp/waverley-demo.XXXXXX)
operator=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
vehicle=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
cat >"$out/tokens.json" <<JSON
{"tokens": [{"token": "$operator", "role": "operator"},
            {"token": "$vehicle", "role": "vehicle", "vehicle": "asv-1"}]}
JSON
chmod 600 "$out/tokens.json"

build/bin/waverley-server --port 0 --db "$out/waverley.db" --tokens "$out/tokens.json" \
  2>"$out/server.log" &
server_pid=$!
trap 'kill "$server_pid" 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  port=$(sed -n 's/.*listening on port \([0-9]*\).*/\1/p' "$out/server.log")
  [[ -n "$port" ]] && break
  sleep 0.1
done
[[ -n "${port:-}" ]] || { cat "$out/server.log" >&2; exit 1; }
url="http://127.0.0.1:$port"
echo "server: $url (database, tokens and logs in $out)"

api() {  # api TOKEN METHOD PATH [BODY-FILE]
  local args=(-sS --fail-with-body -H "Authorization: Bearer $1" -X "$2" "$url$3")
  [[ $# -ge 4 ]] && args+=(-H "Content-Type: application/json" --data-binary "@$4")
  curl "${args[@]}"
}

id=$(api "$operator" POST /v1/missions examples/missions/waverley-medium.geojson | jq -r .id)
echo "mission $id queued; planning (10,000 Monte Carlo samples)..."
api "$operator" GET "/v1/missions/$id?wait=60" | jq -c '{status, plan_version}'
api "$operator" GET "/v1/missions/$id/plan" | tee "$out/plan.json" | jq -r '
  "plan v\(.plan_version): reward \(.reward) of \(.reward_available), status \(.status)",
  (.vehicles[] | "  \(.id): \(.tasks | join(" -> "))",
   "    energy \(.energy_mean_j | round) J +- \(.energy_std_j | round) of \(.budget_j) J,"
   + " P(exceed) \(.p_exceed_gaussian * 1000 | round / 1000) (Gaussian),"
   + " \(.p_exceed_scenarios * 1000 | round / 1000) (scenarios)")'

# The vehicle, after its first task, reports where it is and what it used; the shore replans.
jq --arg version "$(jq .plan_version "$out/plan.json")" '
  .vehicles[0] as $v | $v.ordered_tasks[0] as $t |
  {request_id: "demo-1", plan_version: ($version | tonumber), completed: [$t.id], skipped: [],
   location: {lat: $t.lat, lon: $t.lon}, energy_consumed_j: ($v.legs[0].mean_j * 1.2)}' \
  "$out/plan.json" >"$out/replan-request.json"
echo "replan request (first task done, 20 % over its predicted energy):"
jq -c . "$out/replan-request.json"
api "$vehicle" POST "/v1/missions/$id/vehicles/asv-1/replan" "$out/replan-request.json" |
  tee "$out/replan.json" | jq -r '
  "plan v\(.plan_version) for \(.vehicle.id): \(.vehicle.tasks | join(" -> "))",
  "  budget \(.replan.budget_j | round) J, solved in \(.replan.solve_s * 1000 | round) ms"'

api "$operator" GET "/v1/missions/$id/plan.geojson" >"$out/plan.geojson"
api "$operator" GET "/v1/missions/$id/vehicles/asv-1/mission.plan" >"$out/asv-1.plan"
echo "exports: $out/plan.geojson (map), $out/asv-1.plan (QGroundControl)"

kill -TERM "$server_pid"
wait "$server_pid" || true
trap - EXIT
echo "server stopped; its request log: $out/server.log"
