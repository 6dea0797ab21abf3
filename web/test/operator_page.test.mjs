// The operator page in a real browser (Debian's Chromium, headless, driven by playwright-core)
// against a real waverley-server and a simulated vehicle (waverley-agent --sim): sign-in, a
// mission upload refused with its error shown and one accepted, the plan drawn, the vehicle's
// marker moving, a task turning done, a pause command reaching the vehicle, the survival plot
// updating, the exports, and axe-core's accessibility check. Screenshots go to test-results/.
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
