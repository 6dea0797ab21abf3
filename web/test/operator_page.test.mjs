// The operator page in a real browser (Debian's Chromium, headless, driven by playwright-core)
// against a real waverley-server and a simulated vehicle (waverley-agent --sim): sign-in, a
// mission upload refused with its error shown and one accepted, the plan drawn, the vehicle's
// marker moving, a task turning done, a pause command reaching the vehicle, the survival plot
// updating, the onboard belief in the energy table and its plot, the exports, axe-core's
// accessibility check, and a second flight into a wind the plan was not told about whose
// recourses (replans asked, the route shortened out of the shore's range, the point of safe
// return) the events list explains. Screenshots go to test-results/.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { exampleMission, launchBrowser, screenshotPath, startAgent, startServer, until } from "./harness.mjs";

const require = createRequire(import.meta.url);
let server, browser, page, agent, missionId;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  const context = await browser.newContext({ viewport: { width: 1440, height: 1000 }, acceptDownloads: true });
  page = await context.newPage();
  page.on("pageerror", (e) => console.error("page error:", e.message));
});

after(async () => {
  agent?.stop();
  await browser?.close();
  server?.stop();
});

async function signIn(token) {
  await page.goto(server.url + "/");
  await page.fill("#token", token);
  await page.click("#sign-in-form button[type=submit]");
}

test("sign-in refuses an unknown token and admits the operator's", async () => {
  await signIn("not-a-token-of-this-server");
  await page.waitForSelector("#sign-in-error:has-text('not known')");
  assert.equal(await page.isVisible("#workspace"), false);
  await signIn(server.tokens.operator);
  await page.waitForSelector("#workspace:not([hidden])");
  assert.equal(await page.textContent("#who"), "operator");
  // Kept for the tab's session: a reload stays signed in.
  await page.reload();
  await page.waitForSelector("#workspace:not([hidden])");
  await page.screenshot({ path: screenshotPath("01-signed-in") });
});

test("a rejected mission file shows its error next to the field it names", async () => {
  const bad = exampleMission();
  const task = bad.features.findIndex((f) => f.properties?.reward !== undefined);
  bad.features[task].properties.reward = -5;
  await page.setInputFiles("#mission-file", {
    name: "bad-mission.geojson", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(bad)),
  });
  const field = `/features/${task}/properties/reward`;
  await page.waitForSelector(`#upload-result .field:has-text('${field}')`);
  assert.match(await page.textContent("#upload-result"), /refused/);
  assert.match(await page.textContent("#upload-result pre"), /-5/);  // the value it names
  await page.screenshot({ path: screenshotPath("02-rejected-upload") });
});

test("an accepted mission is planned and its plan drawn", async () => {
  await page.setInputFiles("#mission-file", {
    name: "medium.geojson", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(exampleMission())),
  });
  await page.waitForSelector("#upload-result:has-text('accepted')");
  missionId = (await page.textContent("#upload-result")).match(/accepted as (\S+)/)[1];
  await page.waitForSelector(`#mission-list li[data-mission="${missionId}"]`);
  // Every task on the map, the route drawn, the vehicle's panel with its plan.
  const tasks = exampleMission().features.filter((f) => f.properties?.reward !== undefined).length;
  await until(async () => (await page.locator("[data-task]").count()) === tasks, "the tasks drawn");
  await page.waitForSelector(".vehicle[data-vehicle='asv-1'] [data-field='plan']:has-text('tasks')");
  assert.ok((await page.locator("[data-state='planned']").count()) > 0);
  await page.screenshot({ path: screenshotPath("03-plan") });
});

test("the vehicle's marker moves and a task turns done", async () => {
  agent = startAgent(server, missionId, "asv-1", { speedup: 10, extra: ["--forecaster", "physics"] });
  const position = () => page.evaluate(() => {
    const p = window.waverley.map.vehiclePosition("asv-1");
    return p ? [p.lat, p.lng] : null;
  });
  const first = await until(position, "the vehicle on the map", 30000);
  await until(async () => {
    const now = await position();
    return now && (now[0] !== first[0] || now[1] !== first[1]);
  }, "the vehicle's marker to move", 30000);
  await page.waitForSelector("[data-task][data-state='completed']", { timeout: 60000 });
  await page.waitForSelector(".timeline li[data-kind='task_done']");
  await page.screenshot({ path: screenshotPath("04-task-done") });
});

test("the survival and forecast plots update as telemetry arrives", async () => {
  const counts = () => page.evaluate(() => window.waverley.vehicles.get("asv-1").plots.counts());
  const before = await counts();
  await until(async () => (await counts()).survival > before.survival + 2, "new survival points", 20000);
  // The vehicle flies with the physics forecaster: its forecasts reach the plot too.
  await until(async () => (await counts()).forecast > 0, "forecast points", 20000);
  await page.waitForSelector(".vehicle[data-vehicle='asv-1'] [data-field='forecast']:has-text('kJ in')");
});

// A "12.3" or "-1.5" in a cell's text, as numbers.
const numbers = (text) => (text.match(/-?\d+(?:\.\d+)?/g) ?? []).map(Number);

test("the energy table shows the onboard belief and the belief plot draws it", async () => {
  // The same flight: the vehicle flies belief checks (the plan's default).
  const panel = ".vehicle[data-vehicle='asv-1']";
  const cell = (field) => page.textContent(`${panel} tbody.belief [data-b='${field}']`);
  const note = (field) => page.textContent(`${panel} tbody.belief [data-b-note='${field}']`);
  await until(async () => /kJ/.test(await cell("remaining")), "a belief in the energy table", 20000);
  const remaining = await cell("remaining");
  assert.match(remaining, /^\d+\.\d kJ \(\d+\.\d–\d+\.\d\)$/);
  const [mean, low, high] = numbers(remaining);
  assert.ok(low <= mean && mean <= high, remaining);
  assert.match(await cell("usable"), /^\d+\.\d ± \d+\.\d kJ$/);
  assert.match(await note("usable"), /^SoC \d+\.\d %$/);
  assert.match(await cell("margin"), /^-?\d+\.\d kJ$/);
  assert.match(await cell("home"), /^\d+\.\d kJ$/);
  for (const p of ["p_home", "p_fit"]) assert.match(await cell(p), /^(> )?\d+(\.\d+)? %$/);
  assert.match(await note("p_home"), /^δ_r \d+ %$/);
  assert.match(await cell("scale"), /^×\d+\.\d\d$/);
  assert.match(await cell("ess"), /^\d+(\.\d)?$/);
  assert.match(await note("ess"), /^of \d+ worlds$/);
  assert.match(await cell("p_run_out"), /%$/);  // the plan's, from its route flights
  assert.match(await page.textContent(`${panel} tbody.belief tr.section`), /belief checks/);
  // The page keeps the plan without its Monte Carlo worlds.
  assert.equal(await page.evaluate(() => "worlds" in window.waverley.vehicles.get("asv-1").plan), false);

  // The plot: used + remaining inside its band, against used + usable left; the gap between them
  // is the table's margin (read together: the same sample).
  const plots = () => page.evaluate(() => {
    const v = window.waverley.vehicles.get("asv-1");
    return { counts: v.plots.counts(), latest: v.plots.latestBelief(), margin: v.belief.querySelector("[data-b='margin']").textContent };
  });
  const before = (await plots()).counts.belief;
  assert.ok(before > 0, "belief points");
  await until(async () => (await plots()).counts.belief > before, "new belief points", 20000);
  const { latest, margin } = await plots();
  assert.ok(latest.low <= latest.expected && latest.expected <= latest.high, JSON.stringify(latest));
  assert.ok(Math.abs(latest.available - latest.expected - numbers(margin)[0]) < 0.11, `${margin} ${JSON.stringify(latest)}`);
  assert.equal(await page.locator(`${panel} [data-plot='belief'] canvas`).count(), 1);
  // P(safe return) and P(fit) among the survival curves, against δ_r and δ_p.
  const survival = await page.textContent(`${panel} [data-plot='survival']`);
  for (const label of ["P(safe return)", "P(fit)", "δ_r 0.99"]) assert.ok(survival.includes(label), survival);
  await page.locator(`${panel} tbody.belief`).scrollIntoViewIfNeeded();
  await page.screenshot({ path: screenshotPath("09-belief"), fullPage: true });
});

test("a pause command reaches the vehicle and its acknowledgement is shown", async () => {
  await page.click(".vehicle[data-vehicle='asv-1'] button[data-command='pause']");
  await page.waitForSelector("#confirm[open]");
  await page.screenshot({ path: screenshotPath("05-confirm-pause") });
  await page.click("#confirm-ok");
  // The agent's own event: it applied the pause.
  await until(() => agent.events.some((e) => e.kind === "command" && e.command === "pause"),
    "the agent's pause event", 30000);
  await page.waitForSelector(".vehicle[data-vehicle='asv-1'] [data-field='ack']:has-text('applied')", { timeout: 30000 });
  await page.waitForSelector(".vehicle[data-vehicle='asv-1'] [data-field='mode']:has-text('paused')", { timeout: 30000 });
  await page.screenshot({ path: screenshotPath("06-paused") });
  // And resume, so that the flight goes on.
  await page.click(".vehicle[data-vehicle='asv-1'] button[data-command='resume']");
  await page.click("#confirm-ok");
  await until(() => agent.events.some((e) => e.kind === "resumed" || (e.kind === "command" && e.command === "resume")),
    "the agent's resume", 30000);
});

test("go to a typed point with a hold: the vehicle applies it", async () => {
  await page.click(".vehicle[data-vehicle='asv-1'] button[data-command='goto']");
  await page.waitForSelector("#confirm[open] #goto-x");
  await page.fill("#goto-x", "10");
  await page.fill("#goto-y", "-5");
  await page.fill("#goto-hold", "3");
  await page.screenshot({ path: screenshotPath("08-goto") });
  await page.click("#confirm-ok");
  const goto = await until(() => agent.events.find((e) => e.kind === "command" && e.command === "goto"),
    "the agent's goto event", 30000);
  assert.equal(goto.ignored, undefined, JSON.stringify(goto));
  assert.ok(Math.abs(goto.x - 10) < 1e-6 && Math.abs(goto.y + 5) < 1e-6, JSON.stringify(goto));
  await page.click(".vehicle[data-vehicle='asv-1'] button[data-command='resume']");
  await page.click("#confirm-ok");
});

test("a dropped event stream resumes after the last event seen, nothing twice", async () => {
  const streams = [];
  page.on("request", (r) => {
    if (r.url().endsWith(`/v1/missions/${missionId}/events`)) streams.push(r.headers()["last-event-id"] ?? null);
  });
  const timeline = () => page.$$eval(".vehicle[data-vehicle='asv-1'] .timeline li", (items) => items.map((li) => li.textContent));
  await page.evaluate(() => window.waverley.stream.drop());
  await until(() => streams.length >= 1, "the stream reopened", 15000);
  assert.ok(streams[0] !== null && Number(streams[0]) > 0, `Last-Event-ID ${streams[0]}`);
  await page.waitForSelector("#link-state:has-text('live')");
  // Telemetry flows again, and no event is shown twice.
  const count = () => page.evaluate(() => window.waverley.vehicles.get("asv-1").plots.counts().survival);
  const before = await count();
  await until(async () => (await count()) > before, "telemetry after the reconnection", 20000);
  const items = await timeline();
  assert.equal(new Set(items).size, items.length, items.join("\n"));
});

test("the page polls nothing faster than once a second", async () => {
  const seen = new Map();  // path -> request times
  const listener = (r) => {
    const path = new URL(r.url()).pathname;
    if (path.endsWith("/events")) return;  // the stream
    seen.set(path, [...(seen.get(path) ?? []), Date.now()]);
  };
  page.on("request", listener);
  await new Promise((r) => setTimeout(r, 5000));
  page.off("request", listener);
  for (const [path, times] of seen) {
    assert.ok(times.length <= 6, `${path} asked ${times.length} times in 5 s`);
  }
});

test("the plan downloads as GeoJSON and as a QGroundControl plan", async () => {
  const [geojson] = await Promise.all([page.waitForEvent("download"), page.click("#export-geojson")]);
  const doc = JSON.parse(readFileSync(await geojson.path(), "utf8"));
  assert.equal(doc.type, "FeatureCollection");
  const [qgc] = await Promise.all([page.waitForEvent("download"), page.click("#export-qgc")]);
  const plan = JSON.parse(readFileSync(await qgc.path(), "utf8"));
  assert.equal(plan.fileType, "Plan");
});

test("axe-core finds no serious or critical accessibility violation", async () => {
  // The page's CSP admits only its own scripts: axe is injected in a context that bypasses it.
  const context = await browser.newContext({ bypassCSP: true, viewport: { width: 1440, height: 1000 } });
  const audit = await context.newPage();
  await audit.goto(server.url + "/");
  await audit.fill("#token", server.tokens.viewer);
  await audit.click("#sign-in-form button[type=submit]");
  await audit.waitForSelector("#workspace:not([hidden])");
  await audit.click(`#mission-list li[data-mission="${missionId}"] button`);
  await audit.waitForSelector(".vehicle[data-vehicle='asv-1']");
  await audit.addScriptTag({ path: require.resolve("axe-core/axe.min.js") });
  const result = await audit.evaluate(async () => await window.axe.run(document, { resultTypes: ["violations"] }));
  const bad = result.violations.filter((v) => v.impact === "serious" || v.impact === "critical");
  assert.deepEqual(bad.map((v) => `${v.id}: ${v.help} (${v.nodes.length})`), []);
  // A viewer sees the commands but cannot give them.
  assert.equal(await audit.isDisabled(".vehicle[data-vehicle='asv-1'] button[data-command='pause']"), true);
  await audit.screenshot({ path: screenshotPath("07-viewer") });
  await context.close();
});

test("on the paper's checks the vehicle sends no belief: the table says —, the survival plot S_b", async () => {
  // No flight: samples posted as the vehicle would post them.
  const mission = exampleMission();
  mission.planner.checks = "paper";
  await page.setInputFiles("#mission-file", {
    name: "paper.geojson", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(mission)),
  });
  await page.waitForSelector("#upload-result:has-text('paper.geojson: accepted')");
  const id = (await page.textContent("#upload-result")).match(/accepted as (\S+)/)[1];
  const panel = ".vehicle[data-vehicle='asv-1']";
  await page.waitForSelector(`${panel} tbody.belief tr.section:has-text('paper checks')`);
  // One sample as a vehicle on the paper's checks posts it: survivals, no belief.
  const posted = await server.api("POST", `/v1/missions/${id}/vehicles/asv-1/telemetry`,
    { samples: [{ t: Date.now() / 1000, energy_j: 1200, power_w: 80, mode: "transit", survival: { b: 0.97, p: 0.9, t: null }, belief: null }] },
    server.tokens.vehicles["asv-1"]);
  assert.equal(posted.status, 200, JSON.stringify(posted.json));
  await page.waitForSelector(`${panel} [data-field='energy']:has-text('1.20 kJ')`);
  for (const field of ["remaining", "usable", "margin", "home", "p_home", "p_fit", "scale", "ess"]) {
    assert.equal(await page.textContent(`${panel} tbody.belief [data-b='${field}']`), "—", field);
  }
  const survival = await page.textContent(`${panel} [data-plot='survival']`);
  assert.ok(survival.includes("S_b") && survival.includes("δ_b 0.5") && !survival.includes("P(safe return)"), survival);
  assert.equal(await page.evaluate(() => window.waverley.vehicles.get("asv-1").plots.counts().belief), 0);
  // A vehicle told to fly belief checks (waverley-agent --checks) whatever the plan says: its
  // belief is shown and the survival plot relabelled.
  const belief = { remaining_j: 30000, low_j: 26000, high_j: 35500, home_j: 8000, p_home: 0.999, p_fit: 0.93,
    ess: 20.4, scale: 1.08, usable_j: 41000, usable_std_j: 1500, soc: 0.4 };
  await server.api("POST", `/v1/missions/${id}/vehicles/asv-1/telemetry`,
    { samples: [{ t: Date.now() / 1000 + 1, energy_j: 1300, survival: { b: 0.999, p: 0.93, t: null }, belief }] },
    server.tokens.vehicles["asv-1"]);
  await page.waitForSelector(`${panel} tbody.belief tr.section:has-text('(belief checks)')`);
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='remaining']`), "30.0 kJ (26.0–35.5)");
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='usable']`), "41.0 ± 1.5 kJ");
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='margin']`), "11.0 kJ");
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='p_home']`), "99.9 %");
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='p_fit']`), "93.0 %");
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='scale']`), "×1.08");
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='ess']`), "20");
  assert.ok((await page.textContent(`${panel} [data-plot='survival']`)).includes("P(safe return)"));
  assert.equal(await page.evaluate(() => window.waverley.vehicles.get("asv-1").plots.counts().belief), 1);
});

test("in a wind the plan was not told about, the events say why the vehicle replanned, shortened its route and went home", async () => {
  agent?.stop();  // the first flight is not watched any more
  // The low-charge mission (17 % of the battery), one task id that is HTML (shown as text).
  const hostile = 'm13<img src=x onerror="window.pwned=1">&amp;';
  const mission = exampleMission("waverley-medium-low-charge");
  mission.features.find((f) => f.properties?.id === "m13").properties.id = hostile;
  await page.setInputFiles("#mission-file", {
    name: "low-charge.geojson", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(mission)),
  });
  await page.waitForSelector("#upload-result:has-text('low-charge.geojson: accepted')");
  const id = (await page.textContent("#upload-result")).match(/accepted as (\S+)/)[1];
  const panel = ".vehicle[data-vehicle='asv-1']";
  await page.waitForSelector(`${panel} [data-field='plan']:has-text('P(run out)')`);
  // Nothing flown yet: no belief.
  assert.equal(await page.textContent(`${panel} tbody.belief [data-b='remaining']`), "—");
  // A strong southerly on a battery at 14 % (the plan was told 17 %), the shore's Wi-Fi only 10 m
  // out: the route stops fitting (replan asked; out of range, tasks dropped), then the point of
  // safe return.
  const windy = startAgent(server, id, "asv-1",
    { speedup: 20, wind: "7,180,2.5", extra: ["--battery-soc", "0.14", "--shore-range", "10"] });
  let timer;
  const exit = await Promise.race([windy.exited, new Promise((r) => (timer = setTimeout(() => r("timeout"), 90000)))]);
  clearTimeout(timer);
  assert.equal(exit, 0, `the windy flight: ${exit}\n${windy.stderr}`);
  const printed = (kind) => windy.events.filter((e) => e.kind === kind);
  const home = printed("return_home").find((e) => e.reason === "safe_return");
  const asked = printed("replan_requested").filter((e) => e.reason === "usable" || e.reason === "budget");
  const shortened = printed("route_shortened");
  // This flight (seed 1) asks for a replan, shortens its route and reaches the point of safe
  // return; what the page must explain is what the vehicle printed.
  const events = windy.events.map((e) => JSON.stringify(e)).join("\n");
  assert.ok(home && asked.length + shortened.length > 0, `no safe return, or neither replan nor shortening:\n${events}`);

  const items = (kind) => page.$$eval(`${panel} .timeline li[data-kind='${kind}']`, (lis) => lis.map((li) => li.textContent));
  await until(async () => (await items("home")).length > 0, "the end of the flight in the events list", 30000);
  const kj = (j) => (j / 1000).toFixed(1);
  // The point of safe return: its P against δ_r, the energy home against the usable energy.
  const [safe] = await items("return_home");
  assert.match(safe, /^\d+:\d\d return home point of safe return: P\(safe return\) (> )?[\d.]+ % below δ_r; home takes [\d.]+ kJ of [\d.]+ kJ usable/);
  assert.ok(safe.includes(`home takes ${kj(home.home_j)} kJ of ${kj(home.usable_j)} kJ usable`), safe);
  // Replans asked, each with its reason and the energies behind it.
  const replans = await items("replan_requested");
  assert.equal(replans.length, printed("replan_requested").length, replans.join("\n"));
  for (const e of asked) {
    const words = e.reason === "usable" ? "the route may not fit the battery: P(fit)" : "over the plan's budget";
    assert.ok(replans.some((text) => text.includes(words) && text.includes(`${kj(e.remaining_j)} kJ still to go`) &&
      text.includes(`${kj(e.usable_j)} kJ usable`)), `${JSON.stringify(e)}\n${replans.join("\n")}`);
  }
  // The route shortened out of range: the tasks dropped, by id, as text.
  const cuts = await items("route_shortened");
  assert.equal(cuts.length, shortened.length, cuts.join("\n"));
  for (const e of shortened) {
    assert.ok(cuts.some((text) => text.includes(`dropped ${e.dropped.join(", ")}`)), `${JSON.stringify(e)}\n${cuts.join("\n")}`);
  }
  // Every recourse marked.
  assert.ok((await page.locator(`${panel} .timeline li.recourse`).count()) >= replans.length + cuts.length + 1);
  // The dropped tasks' rows say so; the server's text stayed text.
  for (const task of shortened.flatMap((e) => e.dropped)) {
    const row = page.locator(`${panel} tbody tr`, { has: page.locator("td:first-child", { hasText: task }) });
    assert.equal(await row.locator("[data-state]").textContent(), "dropped", task);
  }
  assert.ok((await page.textContent(panel)).includes(hostile), "the HTML task id shown as text");
  assert.equal(await page.evaluate(() => window.pwned), undefined);
  assert.equal(await page.locator("img[src='x']").count(), 0);
  // The belief of this flight in the table and the plot.
  assert.match(await page.textContent(`${panel} tbody.belief [data-b='p_home']`), /%$/);
  // Out of the shore's range the vehicle kept its samples and posted them on its way back in one
  // batch: the page fetched those it had not seen, so the plot has the flight.
  const stored = (await server.api("GET", `/v1/missions/${id}/vehicles/asv-1/telemetry?limit=10000`)).json.samples;
  const withBelief = stored.filter((x) => x.belief).length;
  assert.ok(withBelief > 10, `${withBelief} samples with a belief`);
  // (A batch of a few samples in range may come within FILL_EVERY_MS of the last fetch: missed.)
  await until(async () => (await page.evaluate(() => window.waverley.vehicles.get("asv-1").plots.counts().belief)) >= 0.95 * withBelief,
    `the belief plot with the ${withBelief} samples`, 10000);
  await page.locator(`${panel} .timeline`).scrollIntoViewIfNeeded();
  await page.screenshot({ path: screenshotPath("10-recourse"), fullPage: true });
});
