#!/usr/bin/env python3
"""Writes fleet-30.geojson, the 30-task mission of issue 4's load benchmark: the medium example
(home, vehicle, environment, its 14 tasks) plus the close example's 10 tasks and the long
example's tasks within 45 m of home, all from examples/missions/ (positions as they are there,
ids kept), topped up to 30 with waypoints x1, x2... on a 30 m circle. One vehicle: waverley-loadtest copies it V times.

Usage: python3 bench/missions/make_fleet30.py
"""
import json
import math
import os

here = os.path.dirname(os.path.abspath(__file__))
examples = os.path.join(here, "..", "..", "examples", "missions")


def load(name):
    with open(os.path.join(examples, name)) as f:
        return json.load(f)


def tasks(mission):
    return [f for f in mission["features"] if not f["properties"].get("home")]


medium = load("waverley-medium.geojson")
home = next(f for f in medium["features"] if f["properties"].get("home"))
lon0, lat0 = home["geometry"]["coordinates"]


def reach_m(feature):
    lon, lat = feature["geometry"]["coordinates"]
    north = math.radians(lat - lat0) * 6_371_000.0
    east = math.radians(lon - lon0) * 6_371_000.0 * math.cos(math.radians(lat0))
    return math.hypot(east, north)


chosen = tasks(medium) + tasks(load("waverley-close.geojson"))
chosen += [f for f in tasks(load("waverley-long.geojson")) if reach_m(f) <= 45.0]
k = 0
while len(chosen) < 30:
    k += 1
    bearing = math.radians(90.0 + 137.5 * (k - 1))  # golden-angle spacing, first due east
    east, north = 30.0 * math.sin(bearing), 30.0 * math.cos(bearing)
    lon = lon0 + math.degrees(east / (6_371_000.0 * math.cos(math.radians(lat0))))
    lat = lat0 + math.degrees(north / 6_371_000.0)
    chosen.append({
        "type": "Feature",
        "geometry": {"type": "Point", "coordinates": [round(lon, 7), round(lat, 7)]},
        "properties": {"id": f"x{k}", "reward": 4, "kind": "waypoint"},
    })
assert len(chosen) == 30, len(chosen)

mission = dict(medium)
mission["name"] = "fleet-30 (load benchmark)"
mission["features"] = [home] + chosen
with open(os.path.join(here, "fleet-30.geojson"), "w") as f:
    f.write("{\n")
    keys = [k for k in mission if k != "features"]
    for k in keys:
        f.write(f'  "{k}": {json.dumps(mission[k])},\n')
    f.write('  "features": [\n')
    f.write(",\n".join("    " + json.dumps(feat) for feat in mission["features"]))
    f.write("\n  ]\n}\n")
