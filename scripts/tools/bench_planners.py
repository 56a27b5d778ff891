#!/usr/bin/env python3
"""Compares every global planner of harmonic_nav_plan on the shared maps.

Runs the CLI with --json - for each (map, planner) pair, REPEATS times (default 3), and prints
a Markdown table: status, path length [m], minimum and mean clearance [m] along the path (the
planner's own JSON keys: clearance_min_m / clearance_mean_m, or the harmonic planner's
min_clearance_m / mean_clearance_m), and the median of the CLI's time_ms (the planner call,
after the map is loaded and its C-space built). The planners are read from --help, so planners
added later are picked up; `cells` runs once per decomposition; `navfunction`, which plans on
sphere worlds (--world) and not on grid maps, is left out.

usage: scripts/tools/bench_planners.py [--cli build/core/harmonic_nav_plan] [--repeats 3]
                                        [--timeout 120] [--maps NAME,...] [--planners NAME,...]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# (name, map file, endpoint arguments). YAML maps: C-space with the CLI's default robot radius
# (0.2 m); MovingAI maps: radius 0, the last (longest) scenario of the file, file coordinates.
MAPS = [
    ("lse_arena", "maps/lse_arena/lse_arena.yaml", ["--start", "0.6,2.4", "--goal", "3.4,0.6"]),
    ("turtlebot3_world", "maps/turtlebot3_world/map.yaml", ["--cells", "--start", "170,215", "--goal", "209,156"]),
    ("intel_lab", "maps/intel_lab/intel.yaml", ["--cells", "--start", "184,607", "--goal", "708,246"]),
    ("willow_full", "maps/willow_full/willow-full-0.05.yaml", ["--cells", "--start", "39,225", "--goal", "1116,215"]),
    ("32room_000", "test/data/movingai/32room_000.map", None),
    ("den520d", "test/data/movingai/den520d.map", None),
    ("Boston_0_512", "test/data/movingai/Boston_0_512.map", None),
    ("maze512-4-0", "test/data/movingai/maze512-4-0.map", None),
]

# Extra arguments per planner configuration (a planner not listed runs with its defaults).
VARIANTS = {
    "cells": [("cells trapezoidal", ["--decomposition", "trapezoidal"]),
              ("cells quadtree", ["--decomposition", "quadtree"])],
}


def last_scenario(map_path):
    """Endpoint arguments of the last scenario of MAP.scen (its longest bucket)."""
    with open(os.path.join(ROOT, map_path + ".scen")) as f:
        lines = [l.split() for l in f if l.strip() and not l.startswith("version")]
    cols = lines[-1]
    sx, sy, gx, gy, opt = cols[4], cols[5], cols[6], cols[7], float(cols[8])
    return ["--cells", "--start", f"{sx},{sy}", "--goal", f"{gx},{gy}"], opt


# Planners that take no grid map.
GRIDLESS = {"navfunction"}


def planners(cli):
    out = subprocess.run([cli, "--help"], capture_output=True, text=True).stdout
    names, on = [], False
    for line in out.splitlines():
        if line.startswith("planners:"):
            on = True
            continue
        if on:
            if not line.strip() or line.startswith("mode") or line.startswith("exit"):
                if names and not line.strip():
                    break
                continue
            m = re.match(r"^  ([a-z][a-z0-9_-]*)\s", line)
            if m:
                names.append(m.group(1))
    return [n for n in names if n not in GRIDLESS]


def run(cli, args, timeout):
    try:
        r = subprocess.run([cli] + args + ["--json", "-"], capture_output=True, text=True,
                           timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {"status": f"timeout ({timeout} s)"}
    try:
        return json.loads(r.stdout)
    except json.JSONDecodeError:
        msg = r.stderr.strip().splitlines()
        return {"status": "error", "reason": msg[0] if msg else f"exit {r.returncode}"}


def fmt(v, digits):
    return "-" if v is None else f"{v:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=os.path.join(ROOT, "build/core/harmonic_nav_plan"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--maps", default="")
    ap.add_argument("--planners", default="")
    a = ap.parse_args()
    names = planners(a.cli)
    if a.planners:
        names = [n for n in names if n in a.planners.split(",")]
    maps = [m for m in MAPS if not a.maps or m[0] in a.maps.split(",")]
    print("| map | planner | status | length [m] | min clearance [m] | mean clearance [m] | time [ms] |")
    print("|---|---|---|---|---|---|---|")
    for name, path, ends in maps:
        label = name
        if ends is None:
            ends, opt = last_scenario(path)
            label = f"{name} (octile optimum {opt:.2f})"
        for p in names:
            for vname, extra in VARIANTS.get(p, [(p, [])]):
                args = ["--map", path, "--planner", p] + extra + ends
                times, j = [], None
                for _ in range(max(1, a.repeats)):
                    j = run(a.cli, args, a.timeout)
                    if "time_ms" not in j or j.get("status") != "found":
                        break
                    times.append(j["time_ms"])
                status = j.get("status", "?")
                length = j.get("path_length_m") if status == "found" else None
                cmin = j.get("clearance_min_m", j.get("min_clearance_m"))
                cmean = j.get("clearance_mean_m", j.get("mean_clearance_m"))
                if status != "found":
                    cmin = cmean = None
                t = statistics.median(times) if times else None
                print(f"| {label} | {vname} | {status} | {fmt(length, 2)} | {fmt(cmin, 3)} | "
                      f"{fmt(cmean, 3)} | {fmt(t, 1)} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
