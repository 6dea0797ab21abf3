#!/usr/bin/env python3
"""Writes the example missions around the Lake Waverley trial datum (geometry, rewards,
environment); `tune_budgets.py` then sets their energy budgets with the real model.

Task positions are hand-placed in local east/north metres about home (varied, not a grid) and
converted to WGS-84 with the local radii of curvature of the WGS-84 ellipsoid (true north; the
product's UTM grid differs from it by the meridian convergence, about 0.12 deg here, which does
not matter for example data). Coordinates are written with 7 decimals (about 1 cm).

Usage: python3 examples/missions/generate.py && python3 examples/missions/tune_budgets.py
"""
import json
import math
import os

HOME = (-41.431043, 147.188485)  # "Waverley Lake basecamp" datum (lat, lon)
PLACEHOLDER_BUDGET_J = 10000  # replaced by tune_budgets.py

ENVIRONMENT = {
    "wind": {"speed_mps": 3.0, "from_deg": 270.0, "gust_mps": 1.0},
    "current": {"speed_mps": 0.05, "to_deg": 160.0},
}

# (id, east_m, north_m, reward, hold_s or None)
CLOSE = [
    ("c1", 8.3, 12.1, 3, None), ("c2", -6.7, 15.4, 5, None), ("c3", -17.9, 6.2, 2, None),
    ("c4", -21.5, -9.8, 7, None), ("c5", -9.1, -18.6, 4, None), ("c6", 4.4, -22.3, 8, None),
    ("c7", 15.8, -11.7, 6, None), ("c8", 22.6, 3.9, 9, None), ("c9", 12.9, 19.8, 2, None),
    ("c10", -2.2, 5.1, 3, None),
]
MEDIUM = [
    ("m1", 12.4, 28.7, 4, None), ("m2", -8.6, 39.2, 7, 30), ("m3", -27.3, 24.1, 3, None),
    ("m4", -41.2, 7.6, 6, None), ("m5", -33.8, -19.5, 5, 45), ("m6", -18.2, -36.9, 2, None),
    ("m7", 3.7, -43.1, 9, None), ("m8", 21.5, -30.4, 4, None), ("m9", 38.6, -14.2, 6, None),
    ("m10", 42.9, 9.8, 8, 20), ("m11", 29.4, 31.6, 5, None), ("m12", 6.1, 14.3, 2, None),
    ("m13", -14.7, -6.8, 3, None), ("m14", 17.2, -9.5, 3, None),
]
LONG = [
    ("l1", 14.2, 21.7, 2, None), ("l2", -11.6, 34.8, 4, None), ("l3", -38.9, 52.3, 6, 40),
    ("l4", -12.4, 71.6, 5, None), ("l5", 21.8, 63.2, 7, None), ("l6", 47.5, 74.1, 9, None),
    ("l7", 68.3, 41.9, 8, 60), ("l8", 83.6, 12.7, 10, None), ("l9", 59.2, -18.3, 5, None),
    ("l10", 71.4, -52.6, 7, 25), ("l11", 32.7, -61.8, 6, None), ("l12", 2.3, -38.4, 3, None),
    ("l13", -27.9, -55.3, 4, None), ("l14", -56.1, -29.7, 6, None), ("l15", -64.8, 8.2, 5, None),
    ("l16", -31.4, -4.6, 2, None), ("l17", 38.4, 24.6, 3, 30), ("l18", -76.2, 44.1, 8, None),
]


def rectangle():
    """A 36 m x 20 m survey rectangle, long side 20 deg north of east, near corner at (6, 4) m:
    the four corners and two points on each long edge, in driving order (anticlockwise)."""
    a = math.radians(20.0)
    u = (36.0 * math.cos(a), 36.0 * math.sin(a))
    v = (-20.0 * math.sin(a), 20.0 * math.cos(a))
    o = (6.0, 4.0)
    fractions = [(0, 0), (1 / 3, 0), (2 / 3, 0), (1, 0), (1, 1), (2 / 3, 1), (1 / 3, 1), (0, 1)]
    rewards = [5, 3, 3, 5, 5, 3, 3, 5]
    out = []
    for i, ((fu, fv), r) in enumerate(zip(fractions, rewards)):
        out.append((f"r{i + 1}", o[0] + fu * u[0] + fv * v[0], o[1] + fu * u[1] + fv * v[1], r,
                    None))
    return out


def to_latlon(east, north):
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    phi = math.radians(HOME[0])
    s = 1 - e2 * math.sin(phi) ** 2
    meridian = a * (1 - e2) / s ** 1.5
    prime_vertical = a / math.sqrt(s)
    lat = HOME[0] + math.degrees(north / meridian)
    lon = HOME[1] + math.degrees(east / (prime_vertical * math.cos(phi)))
    return round(lat, 7), round(lon, 7)


def write(name, tasks, ordered, description):
    features = [{
        "type": "Feature",
        "geometry": {"type": "Point", "coordinates": [HOME[1], HOME[0]]},
        "properties": {"home": True, "name": "Waverley Lake basecamp (trial datum)"},
    }]
    for tid, e, n, r, hold in tasks:
        lat, lon = to_latlon(e, n)
        props = {"id": tid, "reward": r, "kind": "hold" if hold else "waypoint"}
        if hold:
            props["hold_s"] = hold
        features.append({"type": "Feature",
                         "geometry": {"type": "Point", "coordinates": [lon, lat]},
                         "properties": props})
    doc = {
        "type": "FeatureCollection",
        "version": 1,
        "name": name,
    }
    if ordered:
        doc["ordered"] = True
    doc["vehicles"] = [{"id": "asv-1", "vessel": "waverley-asv", "budget_j": PLACEHOLDER_BUDGET_J}]
    doc["environment"] = ENVIRONMENT
    doc["features"] = features
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), name + ".geojson")
    with open(path, "w") as f:
        f.write(dump(doc))
    reach = max(math.hypot(t[1], t[2]) for t in tasks)
    print(f"{name}: {len(tasks)} tasks, reach {reach:.1f} m -- {description}")


def dump(doc):
    """One feature per line: readable, and diffs stay small when a task moves."""
    head = {k: v for k, v in doc.items() if k != "features"}
    lines = ["{"]
    for k, v in head.items():
        lines.append(f"  {json.dumps(k)}: {json.dumps(v)},")
    lines.append('  "features": [')
    feats = [f"    {json.dumps(f)}" for f in doc["features"]]
    lines.append(",\n".join(feats))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    write("waverley-close", CLOSE, False, "unordered, within 25 m")
    write("waverley-medium", MEDIUM, False, "unordered, within 45 m, 3 holds")
    write("waverley-long", LONG, False, "unordered, reaching 90 m, 4 holds")
    write("waverley-rectangle", rectangle(), True, "ordered survey rectangle")
