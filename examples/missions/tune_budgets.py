#!/usr/bin/env python3
"""Sets each example mission's vehicle budget with the real energy model and planner.

For every mission the budget is the smallest multiple of 100 J with which `waverley plan`
(Monte Carlo matrix of the waverley-asv preset in the mission's environment, paper mode, expected
costs, solver time limit 1 s) collects at least TARGET of the total reward, found by bisection. The
planned reward grows with the budget (the solver is exact up to 12 reachable tasks and reaches the
optimum in tests above that), so bisection is sound. The file's `"budget_j"` value is rewritten
in place; nothing else in it changes.

Usage: python3 examples/missions/tune_budgets.py [--waverley build/bin/waverley]
"""
import argparse
import json
import os
import re
import subprocess

TARGET = 0.70
MISSIONS = ["waverley-close", "waverley-medium", "waverley-long", "waverley-rectangle"]


def planned_fraction(waverley, path, budget):
    doc = json.load(open(path))
    doc["vehicles"][0]["budget_j"] = budget
    tmp = path + ".tune.json"
    with open(tmp, "w") as f:
        json.dump(doc, f)
    try:
        out = subprocess.run([waverley, "plan", "--mission", tmp, "--samples", "2000",
                              "--scenarios", "500", "--time-limit", "1"],
                             check=True, capture_output=True, text=True).stdout
    finally:
        os.remove(tmp)
    plan = json.loads(out)
    return plan["reward"] / plan["reward_available"], plan


def tune(waverley, path):
    lo, hi = 0, 2000  # in units of 100 J
    while planned_fraction(waverley, path, hi * 100)[0] < TARGET:
        lo, hi = hi, hi * 2
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if planned_fraction(waverley, path, mid * 100)[0] >= TARGET:
            hi = mid
        else:
            lo = mid
    fraction, plan = planned_fraction(waverley, path, hi * 100)
    text = open(path).read()
    text, count = re.subn(r'"budget_j": [0-9.]+', f'"budget_j": {hi * 100}', text, count=1)
    assert count == 1, path
    open(path, "w").write(text)
    tour = sum(leg["mean_j"] for v in plan["vehicles"] for leg in v["legs"])
    print(f"{os.path.basename(path)}: budget {hi * 100} J collects {plan['reward']:.0f}/"
          f"{plan['reward_available']:.0f} = {fraction:.0%} (planned route {tour:.0f} J)")


# The campaigns' mission (issue 12): the medium mission on a battery charged so that the tuned
# budget is about 91 % of what it holds at launch (waverley-asv: 302400 J full).
LOW_CHARGE_FRACTION_OF_BATTERY = 0.91
ASV_CAPACITY_J = 302400.0


def write_low_charge(here):
    text = open(os.path.join(here, "waverley-medium.geojson")).read()
    budget = float(re.search(r'"budget_j": ([0-9.]+)', text).group(1))
    charge = round(budget / LOW_CHARGE_FRACTION_OF_BATTERY / ASV_CAPACITY_J, 3)
    text = text.replace('"name": "waverley-medium"', '"name": "waverley-medium-low-charge"', 1)
    text = re.sub(r'("budget_j": [0-9.]+)', rf'\1, "state_of_charge": {charge}', text, count=1)
    open(os.path.join(here, "waverley-medium-low-charge.geojson"), "w").write(text)
    print(f"waverley-medium-low-charge.geojson: state of charge {charge}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--waverley", default="build/bin/waverley")
    args = parser.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    for name in MISSIONS:
        tune(args.waverley, os.path.join(here, name + ".geojson"))
    write_low_charge(here)
