// The operator page's benchmark (docs/performance.md, "Operator page"): first load over loopback,
// and the page following N vehicles at 1 Hz for M minutes (telemetry posted by this script with
// each vehicle's own token, as waverley-agent posts it), sampling the browser's JS heap and DOM
// size (after a forced collection: what the page retains) and counting long tasks (> 50 ms) in
// its performance timeline.
//   WAVERLEY_BIN_DIR=../build/bin node bench/page_bench.mjs [--vehicles 16] [--minutes 10]
import { exampleMission, launchBrowser, startServer, until } from "../test/harness.mjs";

const args = process.argv.slice(2);
if (args.includes("--help") || args.includes("-h")) {
  console.log("node bench/page_bench.mjs [--vehicles N (16)] [--minutes M (10)]: the page's first load and N vehicles at 1 Hz for M minutes");
  process.exit(0);
}
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? Number(args[i + 1]) : fallback;
};
const vehicles = option("--vehicles", 16);
const minutes = option("--minutes", 10);
const ids = Array.from({ length: vehicles }, (_, i) => `asv-${i + 1}`);

const server = await startServer({ vehicles: ids });
const mission = exampleMission("waverley-medium");
mission.vehicles = ids.map((id) => ({ ...mission.vehicles[0], id }));
mission.planner = { samples: 200, scenarios: 50, route_scenarios: 8, mode: "paper", time_limit_s: 2 };
const created = await server.api("POST", "/v1/missions", mission);
if (created.status !== 201) throw new Error(JSON.stringify(created.json));
const id = created.json.id;
await until(async () => (await server.api("GET", `/v1/missions/${id}`)).json.status === "ready", "the plan", 120000, 500);
const home = mission.vehicles[0].start ?? null;
const plan = (await server.api("GET", `/v1/missions/${id}/plan`)).json;

const browser = await launchBrowser();
const page = await browser.newPage({ viewport: { width: 1440, height: 1000 } });
const cdp = await page.context().newCDPSession(page);
await cdp.send("Performance.enable");

// First load: navigation to the load event, and to the sign-in form shown.
const t0 = Date.now();
await page.goto(server.url + "/", { waitUntil: "load" });
await page.waitForSelector("#sign-in-form");
const firstLoadMs = Date.now() - t0;
const navigation = await page.evaluate(() => {
  const n = performance.getEntriesByType("navigation")[0];
  return { dom_content_loaded_ms: n.domContentLoadedEventEnd, load_ms: n.loadEventEnd, transfer_bytes: n.transferSize };
});

await page.fill("#token", server.tokens.operator);
await page.click("#sign-in-form button[type=submit]");
await page.waitForSelector(`#mission-list li[data-mission="${id}"] button`);
const t1 = Date.now();
await page.click(`#mission-list li[data-mission="${id}"] button`);
await until(async () => (await page.locator(".vehicle").count()) === vehicles, "every vehicle's panel", 60000);
const missionOpenMs = Date.now() - t1;

// Long tasks from the page's start (buffered), split at the start of the 1 Hz phase.
const followFrom = await page.evaluate(() => {
  window.benchLongTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.benchLongTasks.push({ start: e.startTime, ms: e.duration });
  }).observe({ type: "longtask", buffered: true });
  return performance.now();
});

// Each vehicle goes round a circle about home at 0.7 m/s, its energy, survivals and belief moving.
const geo = plan.vehicles[0].home;
const perLon = 111320 * Math.cos((geo.lat * Math.PI) / 180);
const start = Date.now() / 1000;
const post = async (vehicle, k) => {
  const t = start + k;
  const phase = (k / 60) * 2 * Math.PI + ids.indexOf(vehicle);
  const r = 20 + 2 * ids.indexOf(vehicle);
  const x = r * Math.cos(phase), y = r * Math.sin(phase);
  const sample = {
    t, x, y, lat: geo.lat + y / 111320, lon: geo.lon + x / perLon,
    heading_deg: ((90 - (phase * 180) / Math.PI - 90) % 360 + 360) % 360, speed_mps: 0.7,
    power_w: 120 + 20 * Math.sin(k / 7), energy_j: 125 * k, voltage_v: 12.6 - 0.0005 * k,
    survival: { b: 1, p: Math.max(0, 1 - k / 2000), t: 0.9 },
    forecast: { horizon_s: 30, energy_j: 3600, low_j: 3300, high_j: 3900 },
    // The onboard belief (belief checks): the table's rows and the belief plot.
    belief: { remaining_j: Math.max(0, 45000 - 125 * k), low_j: Math.max(0, 40000 - 125 * k), high_j: Math.max(0, 51000 - 125 * k),
      home_j: 4000, p_home: 1, p_fit: Math.max(0, 1 - k / 2000), ess: 20, scale: 1.05,
      usable_j: Math.max(0, 50000 - 125 * k), usable_std_j: 1500, soc: Math.max(0, 0.9 - k / 5000) },
    mode: "transit", task: null,
  };
  if (k % 60 === 59) sample.events = [{ kind: "replan_requested", s_p: sample.survival.p }];
  await server.api("POST", `/v1/missions/${id}/vehicles/${vehicle}/telemetry`, { samples: [sample] }, server.tokens.vehicles[vehicle]);
};

const samples = [];
const seconds = Math.round(minutes * 60);
for (let k = 0; k < seconds; ++k) {
  const tick = Date.now();
  await Promise.all(ids.map((v) => post(v, k)));
  if (k % 30 === 0 || k === seconds - 1) {
    // After a full collection: what the page keeps, not what the collector has yet to free.
    await cdp.send("HeapProfiler.collectGarbage");
    const { metrics } = await cdp.send("Performance.getMetrics");
    const m = Object.fromEntries(metrics.map((x) => [x.name, x.value]));
    samples.push({ t_s: k, heap_mb: m.JSHeapUsedSize / 1e6, nodes: m.Nodes, long_tasks: await page.evaluate(() => window.benchLongTasks.length) });
    process.stderr.write(`\r${k + 1}/${seconds} s, heap ${(m.JSHeapUsedSize / 1e6).toFixed(1)} MB`);
  }
  await new Promise((r) => setTimeout(r, Math.max(0, 1000 - (Date.now() - tick))));
}
process.stderr.write("\n");
const allLongTasks = await page.evaluate(() => window.benchLongTasks);
const openingTasks = allLongTasks.filter((t) => t.start < followFrom).map((t) => t.ms);
const longTasks = allLongTasks.filter((t) => t.start >= followFrom).map((t) => t.ms);
// The observer's own check: an 80 ms busy loop in the page must be seen as a long task.
const seenBefore = allLongTasks.length;
await page.evaluate(() => setTimeout(() => {
  const t = performance.now();
  while (performance.now() - t < 80);
}, 0));
await new Promise((r) => setTimeout(r, 500));
const observerSeesLongTasks = (await page.evaluate(() => window.benchLongTasks.length)) > seenBefore;
const plotted = await page.evaluate(() => window.waverley.vehicles.get("asv-1").plots.counts());
const report = {
  vehicles, minutes, first_load_ms: firstLoadMs, navigation, mission_open_ms: missionOpenMs,
  long_tasks_over_50ms: longTasks.length, observer_sees_an_80ms_task: observerSeesLongTasks,
  long_tasks_while_opening: openingTasks, longest_task_ms: longTasks.length ? Math.max(...longTasks) : 0,
  points_per_plot: plotted, samples,
};
console.log(JSON.stringify(report, null, 1));
await browser.close();
server.stop();
