// The mission map (Leaflet, from npm): home, the tasks coloured by state, each vehicle's planned
// route, the live tracks with heading, and the shore Wi-Fi range. Tiles are optional: with no
// tile URL the map draws a metric grid around home, so that it works with no internet.
import { escapeHtml } from "./text.js";

const STATE_COLOURS = {
  planned: "#0b5cad",
  completed: "#166534",
  skipped: "#9a3412",
  unassigned: "#4b5563",
};
const ROUTE_COLOURS = ["#0b5cad", "#7c3aed", "#b45309", "#0f766e", "#be185d", "#1d4ed8"];
const METRES_PER_DEG_LAT = 111320;

export class MissionMap {
  constructor(element, { onClick } = {}) {
    this.map = L.map(element, { zoomControl: true, attributionControl: true, keyboard: true });
    this.map.setView([0, 0], 2);
    this.layers = {
      grid: L.layerGroup().addTo(this.map),
      plan: L.layerGroup().addTo(this.map),
      tracks: L.layerGroup().addTo(this.map),
    };
    this.tiles = null;
    this.taskMarkers = new Map();
    this.vehicles = new Map();
    this.home = null;
    this.map.on("click", (e) => onClick?.(e.latlng));
  }

  // A tile layer from `url` ({z}/{x}/{y}); empty: none, and the metric grid instead.
  setTiles(url) {
    if (this.tiles) this.tiles.remove();
    this.tiles = null;
    if (url) {
      this.tiles = L.tileLayer(url, { maxZoom: 22, attribution: "tiles: " + new URL(url, location.href).host });
      this.tiles.addTo(this.map);
    }
    this.drawGrid();
  }

  // The plan (plan.geojson: home, tasks with state, one route per vehicle).
  setPlan(geojson, rangeM) {
    this.layers.plan.clearLayers();
    this.taskMarkers.clear();
    const bounds = [];
    let colour = 0;
    for (const f of geojson.features) {
      const p = f.properties ?? {};
      if (f.geometry.type === "LineString") {
        const line = f.geometry.coordinates.map(([lon, lat]) => [lat, lon]);
        L.polyline(line, { color: ROUTE_COLOURS[colour++ % ROUTE_COLOURS.length], weight: 3, dashArray: "6 4" })
          .bindTooltip(`route of ${escapeHtml(p.vehicle)}: reward ${p.reward}, planned ${(p.energy_mean_j / 1000).toFixed(1)} kJ`)
          .addTo(this.layers.plan);
        bounds.push(...line);
      } else if (f.geometry.type === "Point") {
        const [lon, lat] = f.geometry.coordinates;
        bounds.push([lat, lon]);
        if (p.kind === "home" || p.role === "home" || p.id === "home") {
          this.home = { lat, lon };
          L.marker([lat, lon], { title: "home", alt: "home", keyboard: true })
            .bindTooltip("home").addTo(this.layers.plan);
          if (rangeM > 0) {
            L.circle([lat, lon], { radius: rangeM, color: "#0f766e", weight: 1, fill: false, dashArray: "2 4" })
              .bindTooltip(`shore Wi-Fi range ${rangeM} m`).addTo(this.layers.plan);
          }
        } else {
          const marker = L.circleMarker([lat, lon], { radius: 5 + Math.min(8, p.reward ?? 0), weight: 2 })
            .addTo(this.layers.plan);
          marker.task = p;
          this.taskMarkers.set(p.id, marker);
          this.setTaskState(p.id, p.status ?? "planned");
        }
      }
    }
    this.map.invalidateSize();
    if (bounds.length > 0) this.map.fitBounds(bounds, { padding: [30, 30], maxZoom: 20 });
    this.drawGrid();
  }

  setTaskState(id, state) {
    const marker = this.taskMarkers.get(id);
    if (!marker) return;
    marker.task.status = state;
    const colour = STATE_COLOURS[state] ?? STATE_COLOURS.planned;
    marker.setStyle({ color: colour, fillColor: colour, fillOpacity: state === "completed" ? 0.8 : 0.35 });
    const t = marker.task;
    marker.bindTooltip(escapeHtml(
      `${t.id}: ${state}; reward ${t.reward}, ${t.kind ?? "waypoint"}` +
        (t.hold_s > 0 ? `, hold ${t.hold_s} s` : "") + (t.vehicle ? `; ${t.vehicle}` : "")));
    marker.getElement?.()?.setAttribute("data-task", id);
    marker.getElement?.()?.setAttribute("data-state", state);
  }

  taskState(id) {
    return this.taskMarkers.get(id)?.task.status;
  }

  // The vehicle's position and heading (compass degrees), its track extended.
  moveVehicle(vehicle, lat, lon, headingDeg) {
    let v = this.vehicles.get(vehicle);
    if (!v) {
      const icon = L.divIcon({ className: "", html: `<div class="vehicle-icon" data-vehicle="${escapeHtml(vehicle)}">&#x27A4;</div>`, iconSize: [24, 24], iconAnchor: [12, 12] });
      v = {
        marker: L.marker([lat, lon], { icon, title: vehicle, alt: vehicle, keyboard: false }).addTo(this.layers.tracks),
        track: L.polyline([], { color: "#b91c1c", weight: 2 }).addTo(this.layers.tracks),
        points: 0,
      };
      v.marker.bindTooltip(escapeHtml(vehicle));
      this.vehicles.set(vehicle, v);
    }
    v.marker.setLatLng([lat, lon]);
    const arrow = v.marker.getElement()?.querySelector(".vehicle-icon");
    // The arrow glyph points east: rotate by the compass heading less 90 degrees.
    if (arrow && Number.isFinite(headingDeg)) arrow.style.transform = `rotate(${headingDeg - 90}deg)`;
    // Tracks are capped so that a long mission keeps memory steady.
    if (v.points >= 20000) {
      const kept = v.track.getLatLngs().slice(-10000);
      v.track.setLatLngs(kept);
      v.points = kept.length;
    }
    v.track.addLatLng([lat, lon]);
    v.points += 1;
  }

  // Metres east (x) and north (y) of home.
  toLocal(latlng) {
    const perLon = METRES_PER_DEG_LAT * Math.cos((this.home.lat * Math.PI) / 180);
    return { x: (latlng.lng - this.home.lon) * perLon, y: (latlng.lat - this.home.lat) * METRES_PER_DEG_LAT };
  }

  vehiclePosition(vehicle) {
    return this.vehicles.get(vehicle)?.marker.getLatLng();
  }

  clear() {
    this.layers.plan.clearLayers();
    this.layers.tracks.clearLayers();
    this.taskMarkers.clear();
    this.vehicles.clear();
    this.home = null;
    this.drawGrid();
  }

  // Lines every 10, 50 or 100 m (by the plan's extent) over +-500 m of home, labelled in metres
  // east and north of it; only without tiles.
  drawGrid() {
    this.layers.grid.clearLayers();
    if (this.tiles || !this.home) return;
    const { lat, lon } = this.home;
    const perLon = METRES_PER_DEG_LAT * Math.cos((lat * Math.PI) / 180);
    const extent = 500;
    const step = this.map.getZoom() >= 19 ? 10 : this.map.getZoom() >= 17 ? 50 : 100;
    const toLatLon = (x, y) => [lat + y / METRES_PER_DEG_LAT, lon + x / perLon];
    for (let m = -extent; m <= extent; m += step) {
      const style = { color: m === 0 ? "#6b7280" : "#d1d5db", weight: 1, interactive: false };
      L.polyline([toLatLon(m, -extent), toLatLon(m, extent)], style).addTo(this.layers.grid);
      L.polyline([toLatLon(-extent, m), toLatLon(extent, m)], style).addTo(this.layers.grid);
      if (m !== 0 && Math.abs(m) <= 200 && m % (2 * step) === 0) {  // every other line
        L.marker(toLatLon(m, 0), { interactive: false, keyboard: false, icon: L.divIcon({ className: "grid-label", html: `${m} m E`, iconSize: [44, 12] }) }).addTo(this.layers.grid);
        L.marker(toLatLon(0, m), { interactive: false, keyboard: false, icon: L.divIcon({ className: "grid-label", html: `${m} m N`, iconSize: [50, 12] }) }).addTo(this.layers.grid);
      }
    }
    if (!this.gridZoomHooked) {
      this.map.on("zoomend", () => this.drawGrid());
      this.gridZoomHooked = true;
    }
  }
}
