// Numbers as an operator reads them: energies in kJ, probabilities in per cent, "—" where the
// vehicle or the plan sent nothing (paper checks send no belief).
export const DASH = "—";

export const isNumber = (x) => typeof x === "number" && Number.isFinite(x);

// J -> "12.3" (kJ, no unit) or DASH.
export function kj(j, digits = 1) {
  return isNumber(j) ? (j / 1000).toFixed(digits) : DASH;
}

// J -> "12.3 kJ" or DASH.
export function kjUnit(j, digits = 1) {
  return isNumber(j) ? `${kj(j, digits)} kJ` : DASH;
}

// A probability in [0, 1] -> "96.0 %": one decimal, the small tail with two significant digits
// (a planned P(run out) is of the order of 0.1 %), never "100.0 %" for what is not certain.
export function percent(p) {
  if (!isNumber(p)) return DASH;
  if (p <= 0) return "0 %";
  if (p >= 1) return "100 %";
  const x = 100 * p;
  if (x >= 99.95) return "> 99.9 %";
  if (x < 0.05) return `${Number(x.toPrecision(2))} %`;
  return `${x.toFixed(1)} %`;
}

// A threshold (< 0: the check is off) -> "99 %" or "off".
export function threshold(delta) {
  return isNumber(delta) && delta >= 0 ? `${Number((100 * delta).toPrecision(3))} %` : "off";
}

// Seconds of mission time -> "1:05" (or "1:02:05").
export function clock(s) {
  if (!isNumber(s)) return "";
  const t = Math.max(0, Math.round(s));
  const hh = Math.floor(t / 3600), mm = Math.floor((t % 3600) / 60), ss = String(t % 60).padStart(2, "0");
  return hh > 0 ? `${hh}:${String(mm).padStart(2, "0")}:${ss}` : `${mm}:${ss}`;
}
