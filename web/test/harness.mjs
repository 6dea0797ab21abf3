// What the page's tests run against: a real waverley-server (fresh database, generated tokens,
// the built page from dist/), real simulated vehicles (waverley-agent --sim) and Debian's
// Chromium driven by playwright-core. Binaries come from WAVERLEY_BIN_DIR (default ../build/bin).
import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { randomBytes } from "node:crypto";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
export const webDir = resolve(here, "..");
export const repoDir = resolve(webDir, "..");
export const binDir = resolve(process.env.WAVERLEY_BIN_DIR ?? join(repoDir, "build", "bin"));
export const artefacts = resolve(process.env.WAVERLEY_WEB_ARTEFACTS ?? join(webDir, "test-results"));
mkdirSync(artefacts, { recursive: true });

const token = () => randomBytes(20).toString("hex");

export function chromiumPath() {
  for (const p of [process.env.CHROMIUM, "/usr/bin/chromium", "/usr/bin/chromium-browser"]) {
    if (p && existsSync(p)) return p;
  }
  throw new Error("no Chromium: install Debian's chromium package (scripts/install-deps.sh)");
}

export async function launchBrowser() {
  return chromium.launch({
    executablePath: chromiumPath(),
    headless: true,
    // No sandbox (CI runs as root); nothing that reaches out to the internet, which this machine
    // closes (background networking, updates, sync, QUIC).
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
}

// Resolves when `pattern` appears on the stream, with its first group.
function waitFor(stream, pattern, what, ms = 20000) {
  return new Promise((resolveWait, reject) => {
    let text = "";
    const timer = setTimeout(() => reject(new Error(`no ${what} within ${ms} ms:\n${text}`)), ms);
    stream.on("data", (chunk) => {
      text += chunk;
      const m = text.match(pattern);
      if (m) {
        clearTimeout(timer);
        resolveWait(m[1]);
      }
    });
  });
}

// A server on a free loopback port serving the built page, with an operator, a viewer and one
// vehicle token per id.
export async function startServer({ vehicles = ["asv-1"] } = {}) {
  const dir = mkdtempSync(join(tmpdir(), "waverley-web-"));
  const tokens = { operator: token(), viewer: token(), vehicles: {} };
  const entries = [
    { token: tokens.operator, role: "operator" },
    { token: tokens.viewer, role: "viewer" },
  ];
  for (const v of vehicles) {
    tokens.vehicles[v] = token();
    entries.push({ token: tokens.vehicles[v], role: "vehicle", vehicle: v });
  }
  writeFileSync(join(dir, "tokens.json"), JSON.stringify({ tokens: entries }));
  const dist = join(webDir, "dist");
  if (!existsSync(join(dist, "index.html"))) throw new Error("build the page first: npm run build");
  const child = spawn(join(binDir, "waverley-server"),
    ["--port", "0", "--db", join(dir, "w.db"), "--tokens", join(dir, "tokens.json"), "--web", dist],
    { stdio: ["ignore", "ignore", "pipe"] });
  child.stderr.setEncoding("utf8");
  const spawned = new Promise((_, reject) => child.on("error", (e) =>
    reject(new Error(`cannot start ${join(binDir, "waverley-server")} (WAVERLEY_BIN_DIR): ${e.message}`))));
  const port = await Promise.race([waitFor(child.stderr, /listening on port (\d+)/, "server port"), spawned]);
  const url = `http://127.0.0.1:${port}`;
  return {
    url, dir, tokens, child,
    async api(method, path, body, as = tokens.operator) {
      const r = await fetch(url + path, {
        method,
        headers: { Authorization: `Bearer ${as}`, "Content-Type": "application/json" },
        body: body === undefined ? undefined : typeof body === "string" ? body : JSON.stringify(body),
      });
      const text = await r.text();
      return { status: r.status, json: text ? JSON.parse(text) : null };
    },
    stop() {
      child.kill("SIGTERM");
    },
  };
}

// One simulated vehicle flying the mission's plan in `wind` (SPEED,FROM_DEG,GUST); `events`
// collects the events it printed (one JSON object per line on stdout).
export function startAgent(server, mission, vehicle, { speedup = 10, wind = "3,270,0.5", extra = [] } = {}) {
  const tokenFile = join(server.dir, `${vehicle}.token`);
  writeFileSync(tokenFile, server.tokens.vehicles[vehicle] + "\n");
  const child = spawn(join(binDir, "waverley-agent"),
    ["--server", server.url, "--token-file", tokenFile, "--mission", mission, "--vehicle", vehicle,
      "--sim", "--speedup", String(speedup), "--wind", wind, ...extra],
    { stdio: ["ignore", "pipe", "pipe"] });
  const agent = { child, events: [], stderr: "" };
  child.stderr.setEncoding("utf8");
  child.stderr.on("data", (chunk) => (agent.stderr += chunk));
  child.stdout.setEncoding("utf8");
  let partial = "";
  child.stdout.on("data", (chunk) => {
    const lines = (partial + chunk).split("\n");
    partial = lines.pop();
    for (const line of lines) {
      try {
        const event = JSON.parse(line);
        if (event && typeof event.kind === "string") agent.events.push(event);
      } catch {
        // the summary at the end is printed over several lines
      }
    }
  });
  agent.exited = new Promise((resolveExit) => child.on("exit", (code, signal) => resolveExit(code ?? signal)));
  agent.stop = () => child.kill("SIGTERM");
  return agent;
}

// The example mission with a small Monte Carlo budget (the page is under test, not the plan).
export function exampleMission(name = "waverley-medium") {
  const m = JSON.parse(readFileSync(join(repoDir, "examples", "missions", `${name}.geojson`), "utf8"));
  m.planner = { samples: 300, scenarios: 100, route_scenarios: 24 };
  return m;
}

export async function until(check, what, ms = 30000, every = 200) {
  const start = Date.now();
  for (;;) {
    const value = await check();
    if (value) return value;
    if (Date.now() - start > ms) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, every));
  }
}

export function screenshotPath(name) {
  return join(artefacts, `${name}.png`);
}
