// Why the supervisor (or the shore) did what it did, in words, for the events list. The events
// are the vehicle's (protocol/events.hpp) and the server's `replan`; every field may be missing
// (an older vehicle, another kind of checks). The text is put into the page as text, never HTML.
import { clock, isNumber, kjUnit, percent } from "./format.js";

const list = (ids) => (Array.isArray(ids) && ids.length ? ids.map(String).join(", ") : "none");
const seconds = (s) => (isNumber(s) ? `${s.toFixed(s < 10 ? 1 : 0)} s` : "? s");

// A check that fired on a measured value, or on the forecast's (then the measured one with it).
function fired(name, measured, forecast, delta, e) {
  if (!e.forecast) return `${name} ${percent(measured)} below ${delta}`;
  const ahead = isNumber(e.forecast_energy_j)
    ? ` with ${kjUnit(e.forecast_energy_j, 2)} more in ${seconds(e.forecast_horizon_s)}` : "";
  return `${name} ${percent(forecast)} on the forecast${ahead} (${percent(measured)} now) below ${delta}`;
}

const fromShore = (e) => (isNumber(e.from_shore_m) ? `, ${e.from_shore_m.toFixed(0)} m from the shore` : "");

function replanRequested(e) {
  if (e.reason === "usable") {
    return `the route may not fit the battery: ${fired("P(fit)", e.s_p, e.s_p_forecast, "δ_p", e)}; ` +
      `${kjUnit(e.remaining_j)} still to go, ${kjUnit(e.usable_j)} usable${fromShore(e)}`;
  }
  if (e.reason === "budget") {
    return `over the plan's budget: ${kjUnit(e.remaining_j)} still to go on top of what is used ` +
      `(${kjUnit(e.usable_j)} usable, P(fit) ${percent(e.s_p)})${fromShore(e)}`;
  }
  return fired("S_p", e.s_p, e.s_p_forecast, "δ_p", e) + fromShore(e);  // the paper's checks
}

function returnHome(e) {
  switch (e.reason) {
    case "safe_return":
      return `point of safe return: ${fired("P(safe return)", e.p_home, e.p_home_forecast, "δ_r", e)}; ` +
        `home takes ${kjUnit(e.home_j)} of ${kjUnit(e.usable_j)} usable`;
    case "battery":
      return `battery: ${fired("S_b", e.s_b, e.s_b_forecast, "δ_b", e)}`;
    case "low_voltage":
      return `low voltage: ${isNumber(e.voltage_v) ? e.voltage_v.toFixed(2) : "?"} V for ${seconds(e.below_s)}`;
    case "operator":
      return "the operator's command";
    case "shore unreachable":
      return "no replan from the shore (unreachable)";
    default:
      return String(e.reason ?? "");
  }
}

export function reason(e) {
  switch (e.kind) {
    case "plan_started": return `plan v${e.plan_version}: ${list(e.tasks)}`;
    case "task_done": return `${e.task}: ${kjUnit(e.energy_j, 2)} against ${kjUnit(e.predicted_j, 2)} planned`;
    case "task_skipped":
      return `${e.task}: ${fired("S_t", e.s_t, e.s_t_forecast, "δ_t", e)}` +
        (isNumber(e.energy_budget_j) ? ` (budget for it ${kjUnit(e.energy_budget_j, 2)})` : "");
    case "route_shortened":
      return `out of the shore's range, no replan: dropped ${list(e.dropped)}; keeps ${list(e.tasks)}` +
        ` (P(fit) ${percent(e.p_fit)})`;
    case "hold_started": return `${e.task}: holding ${seconds(e.hold_s)}`;
    case "replan_requested": return replanRequested(e);
    case "replan_retry": return "asking the shore again";
    case "replan_unanswered":
      return `${e.status ?? ""}${e.error ? `: ${e.error}` : ""}` + (isNumber(e.retry_in_s) ? `; again in ${seconds(e.retry_in_s)}` : "");
    case "replan_received":
      return `plan v${e.plan_version} after ${seconds(e.held_s)} holding: ` +
        (e.return_home ? "straight home" : `${list(e.tasks)} (${kjUnit(e.energy_mean_j)} planned)`);
    case "replan":  // the server's: a replan it answered
      return `plan v${e.plan_version} from the shore: ${Array.isArray(e.tasks) && e.tasks.length ? list(e.tasks) : "straight home"}`;
    case "replan_failed": return `${e.reason ?? ""}${e.error ? `: ${e.error}` : ""}`;
    case "return_home": return returnHome(e);
    case "emergency": return e.reason ?? `motors off${isNumber(e.voltage_v) ? ` at ${e.voltage_v.toFixed(2)} V` : ""}`;
    case "command": return `${e.command} #${e.seq}` + (e.ignored ? ` ignored: ${e.ignored}` : " applied");
    case "goto_reached": return isNumber(e.x) ? `at ${e.x.toFixed(1)} m east, ${e.y.toFixed(1)} m north of home` : "";
    case "home": return `mission over: ${kjUnit(e.energy_used_j)} used`;
    default: return String(e.reason ?? "");
  }
}

// Mission time of an event for the list ("1:05"), from the vehicle's first sample; "" unknown.
export function when(e, t0) {
  return isNumber(e.t) && isNumber(t0) ? clock(e.t - t0) : "";
}
