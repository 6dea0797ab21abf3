// A vehicle's plots (uPlot, from npm): energy used against the plan, the survival functions with
// their thresholds, the forecast and its band, and the battery voltage; all against mission time.
// Samples are appended as telemetry arrives and drawn at most once a second.

const MAX_POINTS = 7200;  // two hours at 1 Hz: older points are dropped, memory stays flat

function makePlot(element, title, series, { yLabel, width = 420, height = 150 }) {
  const opts = {
    title,
    width,
    height,
    scales: { x: { time: false } },
    axes: [{ label: "mission time (s)" }, { label: yLabel }],
    series: [{ label: "t (s)" }, ...series],
    legend: { live: false },
  };
  const data = [[], ...series.map(() => [])];
  return { plot: new uPlot(opts, data, element), data };
}

function push(p, values) {
  p.data.forEach((column, i) => column.push(values[i]));
  if (p.data[0].length > MAX_POINTS) p.data.forEach((column) => column.splice(0, column.length - MAX_POINTS));
}

export class VehiclePlots {
  // `thresholds`: {delta_b, delta_p, delta_t} (< 0: off); `planned`: {mean_j, p95_j, budget_j};
  // `limitVoltage`: the battery's limit, V.
  constructor(element, { thresholds = {}, planned = {}, limitVoltage = null } = {}) {
    this.element = element;
    this.thresholds = thresholds;
    this.planned = planned;
    this.limitVoltage = limitVoltage;
    this.t0 = null;
    this.dirty = false;
    const box = (name) => {
      const div = document.createElement("div");
      div.className = "plot";
      div.dataset.plot = name;
      element.append(div);
      return div;
    };
    const on = (d) => typeof d === "number" && d >= 0;
    this.energy = makePlot(box("energy"), "Energy used against the plan", [
      { label: "used (kJ)", stroke: "#b91c1c", width: 2 },
      { label: "plan mean (kJ)", stroke: "#0b5cad", dash: [6, 4] },
      { label: "plan p95 (kJ)", stroke: "#7c3aed", dash: [2, 4] },
      { label: "budget (kJ)", stroke: "#111827", dash: [8, 2] },
    ], { yLabel: "kJ" });
    this.survival = makePlot(box("survival"), "Survival S_b, S_p, S_t and thresholds", [
      { label: "S_b", stroke: "#166534", width: 2 },
      { label: "S_p", stroke: "#0b5cad", width: 2 },
      { label: "S_t", stroke: "#9a3412", width: 2 },
      { label: on(thresholds.delta_b) ? `δ_b ${thresholds.delta_b}` : "δ_b off", stroke: "#166534", dash: [4, 4] },
      { label: on(thresholds.delta_p) ? `δ_p ${thresholds.delta_p}` : "δ_p off", stroke: "#0b5cad", dash: [4, 4] },
      { label: on(thresholds.delta_t) ? `δ_t ${thresholds.delta_t}` : "δ_t off", stroke: "#9a3412", dash: [4, 4] },
    ], { yLabel: "probability" });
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

  // One telemetry sample (as the server stores it).
  add(sample) {
    if (this.t0 === null) this.t0 = sample.t;
    const t = sample.t - this.t0;
    const kj = (j) => (typeof j === "number" ? j / 1000 : null);
    const orNull = (x) => (typeof x === "number" && x >= 0 ? x : null);
    push(this.energy, [t, kj(sample.energy_j), kj(this.planned.mean_j), kj(this.planned.p95_j), kj(this.planned.budget_j)]);
    const s = sample.survival ?? {};
    push(this.survival, [t, s.b ?? null, s.p ?? null, s.t ?? null,
      orNull(this.thresholds.delta_b), orNull(this.thresholds.delta_p), orNull(this.thresholds.delta_t)]);
    const f = sample.forecast;
    if (f) push(this.forecast, [t, kj(f.energy_j), kj(f.low_j), kj(f.high_j)]);
    if (typeof sample.voltage_v === "number") push(this.voltage, [t, sample.voltage_v, this.limitVoltage]);
    this.dirty = true;
  }

  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    for (const p of [this.energy, this.survival, this.forecast, this.voltage]) p.plot.setData(p.data);
  }

  // Points drawn so far per plot (the tests read these).
  counts() {
    return {
      energy: this.energy.data[0].length,
      survival: this.survival.data[0].length,
      forecast: this.forecast.data[0].length,
      voltage: this.voltage.data[0].length,
    };
  }

  destroy() {
    clearInterval(this.timer);
    for (const p of [this.energy, this.survival, this.forecast, this.voltage]) p.plot.destroy();
    this.element.replaceChildren();
  }
}
