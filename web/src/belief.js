// The onboard belief in a vehicle's energy table (belief checks; the paper's checks send none):
// the rest of the route's expected energy and its 90 % band, the usable energy left and its
// spread, the margin between them, the energy straight home, P(safe return) and P(fit) against
// their thresholds, the learned overrun scale, the effective sample size of the plan's worlds,
// and the plan's P(run out). Values the vehicle or plan did not send read "—".
import { DASH, isNumber, kj, kjUnit, percent, threshold } from "./format.js";

// label, the field, a hint (the row's title).
const ROWS = [
  ["rest of route (90 %)", "remaining", "the expected energy of the rest of the route, home included, and its 90 % band"],
  ["usable left (±1σ)", "usable", "the battery's usable energy left, as the vehicle estimates it, and its spread"],
  ["margin", "margin", "usable energy left less the expected energy of the rest of the route"],
  ["straight home", "home", "the expected energy to go straight home from here"],
  ["P(safe return)", "p_home", "the probability that the energy home fits the usable energy left"],
  ["P(route fits)", "p_fit", "the probability that the rest of the route fits the usable energy left"],
  ["learned scale", "scale", "the overrun of the plan's energies the vehicle has learned (×1: as planned)"],
  ["effective sample size", "ess", "of the plan's Monte Carlo worlds, as the vehicle weighs them now"],
  ["plan: P(run out)", "p_run_out", "the plan's probability that the route takes more than the battery's usable energy"],
];

// The rows, to append to the energy table (a tbody of their own).
export function beliefSection() {
  const tbody = document.createElement("tbody");
  tbody.className = "belief";
  tbody.dataset.belief = "";
  const head = document.createElement("tr");
  head.className = "section";
  head.innerHTML = `<th scope="rowgroup" colspan="4">onboard belief <span data-b="checks"></span></th>`;
  tbody.append(head);
  for (const [label, field, hint] of ROWS) {
    const tr = document.createElement("tr");
    tr.title = hint;
    tr.innerHTML = `<th scope="row"></th><td colspan="2" data-b="${field}">${DASH}</td><td data-b-note="${field}"></td>`;
    tr.querySelector("th").textContent = label;
    tbody.append(tr);
  }
  return tbody;
}

const setText = (tbody, field, value, note) => {
  tbody.querySelector(`[data-b="${field}"]`).textContent = value;
  if (note !== undefined) tbody.querySelector(`[data-b-note="${field}"]`).textContent = note;
};

// What the plan says: the checks it asks for, the thresholds, P(run out), the number of worlds.
export function showPlanFacts(tbody, plan, checks) {
  const t = plan.thresholds ?? {};
  tbody.querySelector('[data-b="checks"]').textContent = checks === "belief" ? "(belief checks)" : "(paper checks: no belief)";
  const usable = plan.battery?.usable_j;
  setText(tbody, "p_run_out", percent(plan.p_run_out),
    isNumber(usable) ? `usable ${kjUnit(usable)}` : "");
  tbody.querySelector('[data-b-note="p_home"]').textContent = `δ_r ${threshold(t.delta_r)}`;
  tbody.querySelector('[data-b-note="p_fit"]').textContent = `δ_p ${threshold(t.delta_p)}`;
}

// One telemetry sample's belief (null or absent: every value "—").
export function showBelief(tbody, belief, { thresholds = {}, worlds = null } = {}) {
  const b = belief && typeof belief === "object" ? belief : {};
  const band = isNumber(b.low_j) && isNumber(b.high_j) ? ` (${kj(b.low_j)}–${kj(b.high_j)})` : "";
  setText(tbody, "remaining", isNumber(b.remaining_j) ? `${kjUnit(b.remaining_j)}${band}` : DASH);
  setText(tbody, "usable", isNumber(b.usable_j) ? `${kj(b.usable_j)} ± ${kj(b.usable_std_j)} kJ` : DASH,
    isNumber(b.soc) ? `SoC ${(100 * b.soc).toFixed(1)} %` : "");
  const margin = isNumber(b.usable_j) && isNumber(b.remaining_j) ? b.usable_j - b.remaining_j : null;
  setText(tbody, "margin", margin === null ? DASH : kjUnit(margin));
  tbody.querySelector('[data-b="margin"]').classList.toggle("below", margin !== null && margin < 0);
  setText(tbody, "home", kjUnit(b.home_j));
  setText(tbody, "p_home", percent(b.p_home));
  setText(tbody, "p_fit", percent(b.p_fit));
  const under = (p, delta) => isNumber(p) && isNumber(delta) && delta >= 0 && p < delta;
  tbody.querySelector('[data-b="p_home"]').classList.toggle("below", under(b.p_home, thresholds.delta_r));
  tbody.querySelector('[data-b="p_fit"]').classList.toggle("below", under(b.p_fit, thresholds.delta_p));
  setText(tbody, "scale", isNumber(b.scale) ? `×${b.scale.toFixed(2)}` : DASH);
  setText(tbody, "ess", isNumber(b.ess) ? b.ess.toFixed(b.ess < 10 ? 1 : 0) : DASH,
    isNumber(b.ess) && worlds ? `of ${worlds} worlds` : "");
}
