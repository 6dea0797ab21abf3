// The operator page: sign in, missions, the map, each vehicle's energy and survival, the
// supervisor's events, commands and exports. Live updates come from the mission's event stream;
// the only polling is the planning progress and the mission list, at most once a second.
import { api, ApiError, forgetToken, openEventStream, savedToken, saveToken } from "./api.js";
import { MissionMap } from "./map.js";
import { VehiclePlots } from "./plots.js";
import { beliefSection, showBelief, showPlanFacts } from "./belief.js";
import { reason, when } from "./events.js";
import { isNumber, percent } from "./format.js";
import { escapeHtml } from "./text.js";

const SHORE_RANGE_M = 55;  // the agent's default Wi-Fi range (waverley-agent --shore-range)
const TILE_KEY = "waverley.tiles";
const $ = (id) => document.getElementById(id);

const state = {
  session: null,        // {role, vehicle?}
  mission: null,        // the selected mission's id
  stream: null,          // the mission's event stream ({close, drop})
  vehicles: new Map(),  // id -> {plots, panel, plan (no worlds), tasks: Map(task -> row), belief: tbody, ...}
  taskStates: new Map(),  // task -> "completed" | "skipped", as the vehicles reported
  planVersion: null,      // of the plan drawn
  pendingGoto: null,    // vehicle waiting for a map click
  progressTimer: null,
};
window.waverley = state;  // for the tests and the curious operator

// --- sign-in -------------------------------------------------------------------------------

async function signIn(token) {
  saveToken(token);
  try {
    state.session = await api.session();
  } catch (e) {
    forgetToken();
    throw e;
  }
  $("sign-in").hidden = true;
  $("workspace").hidden = false;
  $("sign-out").hidden = false;
  map.map.invalidateSize();  // the map was laid out while the workspace was hidden
  const role = state.session.role;
  $("who").textContent = role === "vehicle" ? `vehicle ${state.session.vehicle}` : role;
  document.body.dataset.role = role;
  await refreshMissions();
}

function signOut() {
  forgetToken();
  location.reload();
}

$("sign-in-form").addEventListener("submit", async (e) => {
  e.preventDefault();
  $("sign-in-error").textContent = "";
  try {
    await signIn($("token").value.trim());
  } catch (error) {
    $("sign-in-error").textContent =
      error instanceof ApiError && error.status === 401 ? "That token is not known to the server." : String(error.message);
  }
});
$("sign-out").addEventListener("click", signOut);

const canCommand = () => state.session?.role === "operator";
const canUpload = () => state.session?.role === "operator";

// --- missions ------------------------------------------------------------------------------

async function refreshMissions() {
  const { missions } = await api.missions();
  state.names = new Map(missions.map((m) => [m.id, m.name]));
  const list = $("mission-list");
  list.replaceChildren();
  for (const m of missions) {
    const li = document.createElement("li");
    li.dataset.mission = m.id;
    li.setAttribute("aria-current", String(m.id === state.mission));
    const open = document.createElement("button");
    open.type = "button";
    open.className = "link";
    open.textContent = m.name || m.id;
    open.title = m.id;
    const status = document.createElement("span");
    status.className = "status";
    status.textContent = m.status;
    li.append(open, status);
    open.addEventListener("click", () => selectMission(m.id));
    list.append(li);
  }
  $("drop-zone").hidden = !canUpload();
}

// The value at a JSON pointer of a document (for showing what an error names), or undefined.
function atPointer(doc, pointer) {
  if (!pointer || !pointer.startsWith("/")) return undefined;
  let at = doc;
  for (const raw of pointer.slice(1).split("/")) {
    const key = raw.replaceAll("~1", "/").replaceAll("~0", "~");
    if (at === null || typeof at !== "object" || !(key in at)) return undefined;
    at = at[key];
  }
  return at;
}

async function upload(file) {
  const out = $("upload-result");
  out.replaceChildren();
  const text = await file.text();
  let doc;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    out.textContent = `${file.name}: not JSON (${e.message})`;
    return;
  }
  try {
    const created = await api.createMission(text);
    out.textContent = `${file.name}: accepted as ${created.id}`;
    await refreshMissions();
    await selectMission(created.id);
  } catch (e) {
    if (!(e instanceof ApiError)) throw e;
    const head = document.createElement("p");
    head.append(`${file.name} refused: `);
    const field = document.createElement("span");
    field.className = "field";
    field.textContent = e.field || "(no field)";
    head.append(field, ` ${e.message}`);
    out.append(head);
    const value = atPointer(doc, e.field);
    if (value !== undefined) {
      const pre = document.createElement("pre");
      pre.textContent = `the file has there: ${JSON.stringify(value, null, 1)}`;
      out.append(pre);
    }
  }
}

const drop = $("drop-zone");
drop.addEventListener("dragover", (e) => {
  e.preventDefault();
  drop.classList.add("over");
});
drop.addEventListener("dragleave", () => drop.classList.remove("over"));
drop.addEventListener("drop", (e) => {
  e.preventDefault();
  drop.classList.remove("over");
  const file = e.dataTransfer.files[0];
  if (file) upload(file);
});
drop.addEventListener("click", () => $("mission-file").click());
drop.addEventListener("keydown", (e) => {
  if (e.key === "Enter" || e.key === " ") {
    e.preventDefault();
    $("mission-file").click();
  }
});
$("mission-file").addEventListener("change", (e) => {
  const file = e.target.files[0];
  if (file) upload(file);
  e.target.value = "";
});

// --- the selected mission ------------------------------------------------------------------

const map = new MissionMap($("map"), { onClick: (latlng) => mapClicked(latlng) });
state.map = map;
$("tile-url").value = localStorage.getItem(TILE_KEY) ?? "";
map.setTiles($("tile-url").value);
$("tile-apply").addEventListener("click", () => {
  localStorage.setItem(TILE_KEY, $("tile-url").value.trim());
  map.setTiles($("tile-url").value.trim());
});

function showStatus(status, progress) {
  $("mission-status").textContent = status + (status === "planning" ? ` ${Math.round(100 * (progress ?? 0))} %` : "");
  const bar = $("planning-progress");
  bar.hidden = !(status === "queued" || status === "planning");
  bar.value = progress ?? 0;
}

async function selectMission(id) {
  state.stream?.close();
  clearInterval(state.progressTimer);
  for (const v of state.vehicles.values()) v.plots.destroy();
  state.vehicles.clear();
  state.taskStates.clear();
  state.planVersion = null;
  $("vehicle-list").replaceChildren();
  map.clear();
  state.mission = id;
  for (const li of $("mission-list").children) li.setAttribute("aria-current", String(li.dataset.mission === id));
  $("mission-title").textContent = state.names?.get(id) || `Mission ${id}`;
  $("mission-title").title = id;
  $("export-geojson").disabled = $("export-qgc").disabled = true;

  const status = await api.mission(id);
  showStatus(status.status, status.progress);
  if (status.status === "ready") {
    await loadPlan(id);
  } else if (status.status === "queued" || status.status === "planning") {
    // The planning progress is not on the event stream: asked for once a second meanwhile.
    state.progressTimer = setInterval(async () => {
      const s = await api.mission(id);
      if (state.mission !== id) return;
      showStatus(s.status, s.progress);
      if (s.status !== "queued" && s.status !== "planning") clearInterval(state.progressTimer);
    }, 1000);
  } else if (status.error) {
    $("mission-status").textContent = `${status.status}: ${status.error.message}`;
  }
  state.stream = openEventStream(`/v1/missions/${id}/events`, (type, data) => onEvent(id, type, data),
    (s) => ($("link-state").textContent = s === "open" ? "live" : s));
}

// Plan loads one after another: the mission's status and its event stream may both ask for one.
function loadPlan(id) {
  state.planLoads = (state.planLoads ?? Promise.resolve()).then(() => loadPlanNow(id)).catch((e) => {
    $("mission-status").textContent = `plan: ${e.message}`;
  });
  return state.planLoads;
}

async function loadPlanNow(id) {
  if (state.mission !== id) return;
  const geojson = await api.planGeojson(id);
  if (state.mission !== id || geojson.plan_version === state.planVersion) return;
  state.planVersion = geojson.plan_version;
  map.setPlan(geojson, SHORE_RANGE_M);
  // What the vehicles reported stands, whatever the plan's own record says.
  for (const [task, taskState] of state.taskStates) map.setTaskState(task, taskState);
  $("export-geojson").disabled = false;
  // Every vehicle of the plan, those without a route too (they wait at home).
  const { vehicles, plan_version } = await api.plan(id);
  if (state.mission !== id) return;
  for (const part of vehicles) {
    const plan = pagePlan(part);
    const known = state.vehicles.get(plan.id);
    if (!known) {
      await addVehicle(id, plan, plan_version);
    } else {  // a new plan version (a replan): its facts; the energies so far stay
      known.plan = plan;
      known.panel.querySelector('[data-field="plan"]').textContent = planFacts(plan, plan_version);
      showPlanFacts(known.belief, plan, known.plots.checks);
    }
  }
  $("export-qgc").disabled = state.vehicles.size === 0;
}

// A vehicle's part of the plan as the page keeps it: without its Monte Carlo worlds (per-world
// arrays for the onboard belief, large), of which only their number is shown.
function pagePlan(part) {
  const { worlds, ...plan } = part;
  plan.worldCount = Array.isArray(worlds?.index) ? worlds.index.length : null;
  return plan;
}

function planFacts(plan, planVersion) {
  const runOut = isNumber(plan.p_run_out) ? `, P(run out) ${percent(plan.p_run_out)}` : "";
  return `v${planVersion}: ${plan.tasks.length} tasks, reward ${plan.reward}${runOut}`;
}

async function addVehicle(id, plan, plan_version) {
  const vehicle = plan.id;
  const html = escapeHtml;
  const panel = document.createElement("section");
  panel.className = "vehicle";
  panel.dataset.vehicle = vehicle;
  panel.setAttribute("aria-label", `vehicle ${vehicle}`);
  panel.innerHTML = `
    <h3>${html(vehicle)} <span class="status" data-field="mode"></span></h3>
    <dl class="facts">
      <dt>plan</dt><dd data-field="plan">${html(planFacts(plan, plan_version))}</dd>
      <dt>energy</dt><dd data-field="energy"></dd>
      <dt>power</dt><dd data-field="power"></dd>
      <dt>voltage</dt><dd data-field="voltage"></dd>
      <dt>task</dt><dd data-field="task"></dd>
      <dt>forecast</dt><dd data-field="forecast"></dd>
    </dl>
    <div class="commands" role="group" aria-label="commands for ${html(vehicle)}">
      <button type="button" data-command="pause">Pause</button>
      <button type="button" data-command="resume" class="secondary">Resume</button>
      <button type="button" data-command="return_home" class="danger">Return home</button>
      <button type="button" data-command="goto" class="secondary">Go to…</button>
    </div>
    <p class="ack" data-field="ack" role="status" aria-live="polite"></p>
    <table aria-label="energy per task of ${html(vehicle)}">
      <thead><tr><th scope="col">task</th><th scope="col">planned kJ (p05–p95)</th><th scope="col">used kJ</th><th scope="col">state</th></tr></thead>
      <tbody></tbody>
    </table>
    <div class="plots"></div>
    <h3>Supervisor events</h3>
    <ol class="timeline" tabindex="0" aria-label="supervisor events of ${html(vehicle)}"></ol>`;
  $("vehicle-list").append(panel);
  const tbody = panel.querySelector("tbody");
  const tasks = new Map();
  plan.legs.forEach((leg, i) => {
    const tr = document.createElement("tr");
    const name = leg.to === "home" ? "home (route)" : leg.to;
    tr.innerHTML = `<td>${escapeHtml(name)}</td><td>${(leg.mean_j / 1000).toFixed(1)} (${(leg.p05_j / 1000).toFixed(1)}–${(leg.p95_j / 1000).toFixed(1)})</td><td data-used></td><td data-state>${leg.to === "home" ? "" : "planned"}</td>`;
    tbody.append(tr);
    tasks.set(leg.to, tr);
    if (i === plan.legs.length - 1) {
      const total = document.createElement("tr");
      total.innerHTML = `<th scope="row">route</th><td>${(plan.energy_mean_j / 1000).toFixed(1)} (p95 ${((plan.energy?.p95_j ?? NaN) / 1000).toFixed(1)})</td><td data-used-route></td><td>budget ${(plan.budget_j / 1000).toFixed(1)}</td>`;
      tbody.append(total);
    }
  });
  for (const button of panel.querySelectorAll("[data-command]")) {
    button.disabled = !canCommand();
    button.addEventListener("click", () => askCommand(vehicle, button.dataset.command));
  }
  const plots = new VehiclePlots(panel.querySelector(".plots"), {
    thresholds: plan.thresholds ?? {},
    planned: { mean_j: plan.energy_mean_j, p95_j: plan.energy?.p95_j, budget_j: plan.budget_j },
    limitVoltage: plan.battery?.limit_voltage_v ?? null,
  });
  const belief = beliefSection();
  panel.querySelector("table").append(belief);
  showPlanFacts(belief, plan, plots.checks);
  // `pending`: what the stream brings while the history loads, applied after it in order.
  const v = { panel, plots, plan, tasks, belief, checks: plots.checks, acks: new Map(), answered: new Set(), pending: [], lastT: null, filledAt: 0 };
  state.vehicles.set(vehicle, v);
  // What the vehicle reported before the page opened: its track, plots and events.
  await loadHistory(id, vehicle, v, null);
}

// The vehicle's samples after `since` (all: null) from the server, then what the stream brought
// meanwhile (v.pending).
async function loadHistory(id, vehicle, v, since) {
  try {
    const { samples } = await api.telemetry(id, vehicle, since);
    if (state.mission === id) for (const s of samples) applyTelemetry(vehicle, v, s);
  } catch (e) {
    if (!(e instanceof ApiError)) throw e;
  } finally {
    const pending = v.pending;
    v.pending = null;
    for (const apply of pending) apply();
  }
}

// The stream carries the latest sample of each batch a vehicle posts: after a Wi-Fi dropout the
// vehicle posts what it kept in one batch, and the page fetches the samples it missed (a gap
// longer than the vehicle's 1 Hz reports; at most every FILL_EVERY_MS).
const GAP_S = 1.5;
const FILL_EVERY_MS = 2000;

// --- live updates --------------------------------------------------------------------------

function onEvent(id, type, data) {
  if (state.mission !== id) return;
  if (type === "status") {
    showStatus(data.status, data.status === "ready" ? 1 : undefined);
    refreshMissions().catch(() => {});
    if (data.status === "ready") loadPlan(id);
  } else if (type === "plan") {
    $("mission-status").textContent = `plan v${data.plan_version}`;
    loadPlan(id);
  } else if (type === "telemetry") {
    onTelemetry(data.vehicle, data);
  } else if (type === "vehicle_event") {
    onVehicleEvent(data.vehicle, data);
  } else if (type === "command") {
    const v = state.vehicles.get(data.vehicle);
    // A command the vehicle has already answered (the stream replays its history) stays answered.
    if (v && !v.answered.has(data.seq)) {
      v.panel.querySelector('[data-field="ack"]').textContent = `${data.command} #${data.seq} sent; waiting for the vehicle`;
    }
  } else if (type === "replan") {
    const v = state.vehicles.get(data.vehicle);
    // The server's event has no time: the vehicle's latest sample's.
    if (v) later(v, () => addTimeline(v, { ...data, kind: "replan", t: v.lastT }));
  }
}

// Applied now, or after the vehicle's history when it is still loading.
function later(v, apply) {
  if (v.pending) v.pending.push(apply);
  else apply();
}

function onTelemetry(vehicle, s) {
  const v = state.vehicles.get(vehicle);
  if (!v) {
    if (typeof s.lat === "number") map.moveVehicle(vehicle, s.lat, s.lon, s.heading_deg);
    return;
  }
  if (!v.pending && v.lastT !== null && s.t - v.lastT > GAP_S && Date.now() - v.filledAt >= FILL_EVERY_MS) {
    v.filledAt = Date.now();
    v.pending = [];
    loadHistory(state.mission, vehicle, v, v.lastT).catch(() => {});  // the next gap asks again
  }
  later(v, () => applyTelemetry(vehicle, v, s));
}

function applyTelemetry(vehicle, v, s) {
  if (v.lastT !== null && s.t < v.lastT) return;  // older than what is shown
  v.lastT = s.t;
  if (typeof s.lat === "number") map.moveVehicle(vehicle, s.lat, s.lon, s.heading_deg);
  const set = (field, text) => (v.panel.querySelector(`[data-field="${field}"]`).textContent = text);
  set("mode", s.mode ?? "");
  set("energy", `${((s.energy_j ?? 0) / 1000).toFixed(2)} kJ of ${(v.plan.energy_mean_j / 1000).toFixed(1)} planned`);
  set("power", `${(s.power_w ?? 0).toFixed(0)} W`);
  set("voltage", typeof s.voltage_v === "number" ? `${s.voltage_v.toFixed(2)} V` : "");
  set("task", s.task ?? "none");
  const f = s.forecast;
  set("forecast", f ? `${(f.energy_j / 1000).toFixed(2)} kJ in ${f.horizon_s.toFixed(0)} s` +
    (typeof f.low_j === "number" ? ` (${(f.low_j / 1000).toFixed(2)}–${(f.high_j / 1000).toFixed(2)})` : "") : "");
  const route = v.panel.querySelector("[data-used-route]");
  if (route) route.textContent = ((s.energy_j ?? 0) / 1000).toFixed(1);
  v.plots.add(s);
  // The plots tell belief checks from the paper's by the samples (the agent may override the plan).
  if (v.plots.checks !== v.checks) {
    v.checks = v.plots.checks;
    showPlanFacts(v.belief, v.plan, v.checks);
  }
  showBelief(v.belief, s.belief, { thresholds: v.plan.thresholds ?? {}, worlds: v.plan.worldCount });
  for (const e of s.events ?? []) addVehicleEvent(v, { ...e, t: s.t });
}

// What changed the vehicle's course: marked in the events list.
const RECOURSE = new Set(["task_skipped", "route_shortened", "replan_requested", "replan_failed", "return_home", "emergency"]);

// One event in the vehicle's list, newest first: mission time, kind and why (text, not HTML).
function addTimeline(v, e) {
  const li = document.createElement("li");
  li.dataset.kind = e.kind;
  if (RECOURSE.has(e.kind)) li.className = "recourse";
  const at = document.createElement("span");
  at.className = "at";
  at.textContent = when(e, v.plots.t0);
  const kind = document.createElement("span");
  kind.className = "kind";
  kind.textContent = String(e.kind).replaceAll("_", " ");
  const why = document.createElement("span");
  why.className = "why";
  why.textContent = reason(e);
  li.append(at, " ", kind, " ", why);
  const list = v.panel.querySelector(".timeline");
  list.prepend(li);
  while (list.children.length > 200) list.lastChild.remove();
}

function onVehicleEvent(vehicle, e) {
  const v = state.vehicles.get(vehicle);
  if (v) later(v, () => addVehicleEvent(v, e));
}

function addVehicleEvent(v, e) {
  if (v.plots.t0 === null && isNumber(e.t)) v.plots.t0 = e.t;  // mission time from the first report
  const key = `${e.kind}@${e.t}@${e.task ?? e.seq ?? ""}`;
  if (v.acks.has(key)) return;  // the same event from history and from the stream
  v.acks.set(key, true);
  addTimeline(v, e);
  if (e.kind === "task_done" || e.kind === "task_skipped") {
    const done = e.kind === "task_done";
    state.taskStates.set(e.task, done ? "completed" : "skipped");
    map.setTaskState(e.task, done ? "completed" : "skipped");
    const row = v.tasks.get(e.task);
    if (row) {
      row.querySelector("[data-state]").textContent = done ? "done" : "skipped";
      if (done) row.querySelector("[data-used]").textContent = (e.energy_j / 1000).toFixed(1);
    }
  }
  if (e.kind === "route_shortened" && Array.isArray(e.dropped)) {  // given up: they no longer fit
    for (const task of e.dropped) {
      state.taskStates.set(task, "skipped");
      map.setTaskState(task, "skipped");
      const row = v.tasks.get(task);
      if (row) row.querySelector("[data-state]").textContent = "dropped";
    }
  }
  if (e.kind === "command") {
    v.answered.add(e.seq);
    v.panel.querySelector('[data-field="ack"]').textContent =
      `vehicle: ${e.command} #${e.seq} ${e.ignored ? "ignored (" + e.ignored + ")" : "applied"}`;
  }
}

// --- commands ------------------------------------------------------------------------------

function confirmDialog(text, extra) {
  const dialog = $("confirm");
  $("confirm-text").textContent = text;
  $("confirm-extra").replaceChildren(...(extra ? [extra] : []));
  dialog.returnValue = "";
  dialog.showModal();
  return new Promise((resolve) => dialog.addEventListener("close", () => resolve(dialog.returnValue === "ok"), { once: true }));
}

async function send(vehicle, command) {
  const v = state.vehicles.get(vehicle);
  try {
    const stored = await api.command(state.mission, vehicle, command);
    v.panel.querySelector('[data-field="ack"]').textContent = `${command.command} #${stored.seq ?? "?"} sent; waiting for the vehicle`;
  } catch (e) {
    v.panel.querySelector('[data-field="ack"]').textContent = `refused: ${e.message}`;
  }
}

async function askCommand(vehicle, kind) {
  if (kind === "goto") return askGoto(vehicle);
  const words = { pause: "Pause (hold position)", resume: "Resume the plan", return_home: "Return home now" };
  if (await confirmDialog(`${words[kind]}: ${vehicle}?`)) await send(vehicle, { command: kind });
}

// Go to a point: typed as metres east and north of home (keyboard), or picked on the map.
async function askGoto(vehicle, picked = null) {
  const fields = document.createElement("div");
  fields.className = "goto-fields";
  fields.innerHTML = `
    <label for="goto-x">east of home (m)</label><input id="goto-x" type="number" step="0.1" required>
    <label for="goto-y">north of home (m)</label><input id="goto-y" type="number" step="0.1" required>
    <label for="goto-hold">hold there (s, optional)</label><input id="goto-hold" type="number" min="0" step="1">
    <button type="button" id="goto-pick" class="secondary">Pick on the map</button>`;
  const x = fields.querySelector("#goto-x"), y = fields.querySelector("#goto-y");
  if (picked) {
    x.value = picked.x.toFixed(1);
    y.value = picked.y.toFixed(1);
  }
  fields.querySelector("#goto-pick").addEventListener("click", () => {
    state.pendingGoto = vehicle;
    state.vehicles.get(vehicle).panel.querySelector('[data-field="ack"]').textContent = "click the map where it should go";
    $("confirm").close("pick");
  });
  if (!(await confirmDialog(`Go to: ${vehicle}`, fields))) return;
  if (x.value === "" || y.value === "") return;
  const hold = fields.querySelector("#goto-hold").value;
  const command = { command: "goto", x: Number(x.value), y: Number(y.value) };
  if (hold !== "" && Number(hold) > 0) command.hold_s = Number(hold);
  await send(vehicle, command);
}

function mapClicked(latlng) {
  const vehicle = state.pendingGoto;
  if (!vehicle) return;
  state.pendingGoto = null;
  askGoto(vehicle, map.toLocal(latlng));
}

// --- exports -------------------------------------------------------------------------------

async function download(path, filename) {
  const response = await api.download(path);
  const url = URL.createObjectURL(await response.blob());
  const a = document.createElement("a");
  a.href = url;
  a.download = filename;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

$("export-geojson").addEventListener("click", () => download(`/v1/missions/${state.mission}/plan.geojson`, `${state.mission}-plan.geojson`));
$("export-qgc").addEventListener("click", () => {
  for (const vehicle of state.vehicles.keys()) {
    download(`/v1/missions/${state.mission}/vehicles/${vehicle}/mission.plan`, `${state.mission}-${vehicle}.plan`);
  }
});

// --- start ---------------------------------------------------------------------------------

// The mission list follows new missions from other operators, at a gentle pace.
setInterval(() => state.session && refreshMissions().catch(() => {}), 10000);

if (savedToken()) {
  signIn(savedToken()).catch(() => {
    $("sign-in").hidden = false;
  });
}
