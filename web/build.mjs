// Builds the operator page into dist/: the page's own files from src/ and the libraries it uses
// from node_modules (installed by `npm ci` from the committed lockfile), so that the server
// serves every asset itself and the page works with no internet (no CDN).
//   node build.mjs [--out DIR]   (default dist)
import { cpSync, mkdirSync, rmSync, existsSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
if (args.includes("--help") || args.includes("-h")) {
  console.log("node build.mjs [--out DIR]: the page (src/) and its libraries into DIR (dist)");
  process.exit(0);
}
const outIndex = args.indexOf("--out");
const out = outIndex >= 0 ? args[outIndex + 1] : join(here, "dist");

// What the page loads, from the packages the lockfile pins.
const vendor = [
  ["leaflet/dist/leaflet.js", "vendor/leaflet.js"],
  ["leaflet/dist/leaflet.css", "vendor/leaflet.css"],
  ["leaflet/dist/images", "vendor/images"],
  ["uplot/dist/uPlot.iife.min.js", "vendor/uPlot.iife.min.js"],
  ["uplot/dist/uPlot.min.css", "vendor/uPlot.min.css"],
];

rmSync(out, { recursive: true, force: true });
mkdirSync(join(out, "vendor"), { recursive: true });
cpSync(join(here, "src"), out, { recursive: true });
for (const [from, to] of vendor) {
  const source = join(here, "node_modules", from);
  if (!existsSync(source)) {
    console.error(`missing ${source}: run npm ci in web/ first`);
    process.exit(1);
  }
  cpSync(source, join(out, to), { recursive: true });
}
console.log(`operator page in ${out}`);
