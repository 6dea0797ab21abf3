// A vehicle's plots (uPlot, from npm): energy used against the plan; the onboard belief (what is
// used plus the rest of the route's expected energy and its 90 % band, against what is used plus
// the usable energy left); the survival functions with their thresholds (on belief checks
// P(safe return) against δ_r and P(fit) against δ_p); the forecast and its band; the battery
// voltage; all against mission time. Samples are appended as telemetry arrives and drawn at most
// once a second.

const MAX_POINTS = 7200;  // two hours at 1 Hz: older points are dropped, memory stays flat

function makePlot(element, title, series, { yLabel, width = 420, height = 150, bands, data }) {
  const opts = {
    title,
    width,
    height,
    scales: { x: { time: false } },
    axes: [{ label: "mission time (s)" }, { label: yLabel }],
    series: [{ label: "t (s)" }, ...series],
    legend: { live: false },
  };
  if (bands) opts.bands = bands;
  data ??= [[], ...series.map(() => [])];
  return { plot: new uPlot(opts, data, element), data, element, title, yLabel };
}

function push(p, values) {
  p.data.forEach((column, i) => column.push(values[i]));
  if (p.data[0].length > MAX_POINTS) p.data.forEach((column) => column.splice(0, column.length - MAX_POINTS));
}

const on = (d) => typeof d === "number" && d >= 0;
const orNull = (x) => (on(x) ? x : null);

// The survival plot's series: what the supervisor checks, by its kind of checks.
function survivalSeries(checks, thresholds) {
  const label = (name, key) => (on(thresholds[key]) ? `${name} ${thresholds[key]}` : `${name} off`);
  // The belief's checks put P(safe return) and P(fit) where the paper's put S_b and S_p.
  const belief = checks === "belief";
  const [first, firstDelta, firstKey] = belief ? ["P(safe return)", "δ_r", "delta_r"] : ["S_b", "δ_b", "delta_b"];
  return [
    { label: first, stroke: "#166534", width: 2 },
    { label: belief ? "P(fit)" : "S_p", stroke: "#0b5cad", width: 2 },
    { label: "S_t", stroke: "#9a3412", width: 2 },
    { label: label(firstDelta, firstKey), stroke: "#166534", dash: [4, 4] },
    { label: label("δ_p", "delta_p"), stroke: "#0b5cad", dash: [4, 4] },
    { label: label("δ_t", "delta_t"), stroke: "#9a3412", dash: [4, 4] },
  ];
}

export class VehiclePlots {
  // `thresholds`: {checks: "belief" | "paper", delta_b, delta_p, delta_t, delta_r} (< 0: off);
  // `planned`: {mean_j, p95_j, budget_j}; `limitVoltage`: the battery's limit, V.
  constructor(element, { thresholds = {}, planned = {}, limitVoltage = null } = {}) {
    this.element = element;
    this.thresholds = thresholds;
    this.checks = thresholds.checks === "belief" ? "belief" : "paper";
    this.planned = planned;
    this.limitVoltage = limitVoltage;
    this.t0 = null;
    this.lastT = -Infinity;
    this.dirty = false;
    const box = (name) => {
      const div = document.createElement("div");
      div.className = "plot";
      div.dataset.plot = name;
      element.append(div);
      return div;
    };
    this.energy = makePlot(box("energy"), "Energy used against the plan", [
      { label: "used (kJ)", stroke: "#b91c1c", width: 2 },
      { label: "plan mean (kJ)", stroke: "#0b5cad", dash: [6, 4] },
      { label: "plan p95 (kJ)", stroke: "#7c3aed", dash: [2, 4] },
      { label: "budget (kJ)", stroke: "#111827", dash: [8, 2] },
    ], { yLabel: "kJ" });
    // The mission's energy at home as the vehicle expects it now, against what the battery can
    // give: the gap between them is the margin. (What is used alone is on the plot above; here
    // it would pull the axis down to 0 and flatten the margin.) The band's edges, series 2 and 3,
    // are filled between.
    this.belief = makePlot(box("belief"), "Belief: used + rest of route against used + usable left", [
      { label: "used + remaining (kJ)", stroke: "#0b5cad", width: 2 },
      { label: "90 % low", stroke: "#6b7280" },
      { label: "90 % high", stroke: "#6b7280" },
      { label: "used + usable left (kJ)", stroke: "#111827", width: 2, dash: [8, 2] },
    ], { yLabel: "kJ", bands: [{ series: [3, 2], fill: "rgba(11, 92, 173, 0.2)" }] });
    this.survivalBox = box("survival");
    this.survival = this.makeSurvival();
    this.forecast = makePlot(box("forecast"), "Forecast energy over the horizon, with its band", [
      { label: "forecast (kJ)", stroke: "#0b5cad", width: 2 },
      { label: "band low (kJ)", stroke: "#6b7280" },
      { label: "band high (kJ)", stroke: "#6b7280" },
    ], { yLabel: "kJ" });
    this.voltage = makePlot(box("voltage"), "Battery voltage", [
      { label: "V", stroke: "#111827", width: 2 },
      { label: limitVoltage ? `limit ${limitVoltage} V` : "limit", stroke: "#b91c1c", dash: [4, 4] },
    ], { yLabel: "V" });
    this.timer = setInterval(() => this.draw(), 1000);
  }

  // The thresholds the survival plot draws: δ_r for P(safe return) on belief checks, else δ_b.
  survivalThresholds() {
    const t = this.thresholds;
    return [orNull(this.checks === "belief" ? t.delta_r : t.delta_b), orNull(t.delta_p), orNull(t.delta_t)];
  }

  makeSurvival(data) {
    const title = this.checks === "belief"
      ? "Survival: P(safe return), P(fit), S_t and thresholds"
      : "Survival S_b, S_p, S_t and thresholds";
    return makePlot(this.survivalBox, title, survivalSeries(this.checks, this.thresholds), { yLabel: "probability", data });
  }

  // The vehicle flies belief checks whatever the plan said (the agent's --checks): the survival
  // plot is labelled again, its threshold lines redrawn.
  switchToBelief() {
    this.checks = "belief";
    const data = this.survival.data;
    const lines = this.survivalThresholds();
    for (let i = 0; i < 3; ++i) data[4 + i].fill(lines[i]);
    this.survival.plot.destroy();
    this.survivalBox.replaceChildren();
    this.survival = this.makeSurvival(data);
  }

  // One telemetry sample (as the server stores it); one older than the latest drawn is dropped.
  add(sample) {
    if (this.t0 === null) this.t0 = sample.t;
    const t = sample.t - this.t0;
    if (!(t > this.lastT)) return;
    this.lastT = t;
    const kj = (j) => (typeof j === "number" ? j / 1000 : null);
    push(this.energy, [t, kj(sample.energy_j), kj(this.planned.mean_j), kj(this.planned.p95_j), kj(this.planned.budget_j)]);
    const b = sample.belief;
    if (b && typeof b === "object") {
      if (this.checks !== "belief") this.switchToBelief();
      const used = sample.energy_j ?? 0;
      const at = (j) => (typeof j === "number" ? (used + j) / 1000 : null);
      push(this.belief, [t, at(b.remaining_j), at(b.low_j), at(b.high_j), at(b.usable_j)]);
    }
    const s = sample.survival ?? {};
    push(this.survival, [t, s.b ?? null, s.p ?? null, s.t ?? null, ...this.survivalThresholds()]);
    const f = sample.forecast;
    if (f) push(this.forecast, [t, kj(f.energy_j), kj(f.low_j), kj(f.high_j)]);
    if (typeof sample.voltage_v === "number") push(this.voltage, [t, sample.voltage_v, this.limitVoltage]);
    this.dirty = true;
  }

  plots() {
    return [this.energy, this.belief, this.survival, this.forecast, this.voltage];
  }

  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    for (const p of this.plots()) p.plot.setData(p.data);
  }

  // Points drawn so far per plot (the tests read these).
  counts() {
    return {
      energy: this.energy.data[0].length,
      belief: this.belief.data[0].length,
      survival: this.survival.data[0].length,
      forecast: this.forecast.data[0].length,
      voltage: this.voltage.data[0].length,
    };
  }

  // The belief plot's latest point in kJ (the tests read it): used + remaining, its band, used +
  // usable left; null before the first belief.
  latestBelief() {
    const d = this.belief.data;
    const i = d[0].length - 1;
    if (i < 0) return null;
    return { t: d[0][i], expected: d[1][i], low: d[2][i], high: d[3][i], available: d[4][i] };
  }

  destroy() {
    clearInterval(this.timer);
    for (const p of this.plots()) p.plot.destroy();
    this.element.replaceChildren();
  }
}
