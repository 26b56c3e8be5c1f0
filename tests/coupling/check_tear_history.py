#!/usr/bin/env python3
"""Checks that a coupled run's history values never go down (docs/coupling.md,
"Failures"): a point that tore (an event 'torn:' in events.csv) keeps a
pore fraction at least its value at the tear in every later points.csv row,
risk 1 in the last risk VTU, and counts in summary.json's n_torn_points.

Usage: check_tear_history.py RUN_DIR"""
import csv, json, os, re, sys

run = sys.argv[1]
torn = {}
with open(os.path.join(run, "events.csv")) as f:
    for row in csv.DictReader(f):
        if row["reason"].startswith("torn:"):
            torn.setdefault(int(row["point"]), float(row["time_s"]))
if not torn:
    sys.exit("no point tore: nothing to check")
errors = []
at_tear = {}
n_points = 0
with open(os.path.join(run, "points.csv")) as f:
    for row in csv.DictReader(f):
        p, t, pf = int(row["point"]), float(row["time_s"]), float(row["pore_fraction"])
        n_points = max(n_points, p + 1)
        if p in torn and t >= torn[p]:
            if p not in at_tear:
                at_tear[p] = pf
            elif pf < at_tear[p]:
                errors.append(f"point {p} at {t} s: pore fraction {pf} < {at_tear[p]} at its tear")
summary = json.load(open(os.path.join(run, "summary.json")))
if summary["n_torn_points"] != len(torn):
    errors.append(f"n_torn_points {summary['n_torn_points']} but {len(torn)} points tore")
vtus = sorted(v for v in os.listdir(run) if re.fullmatch(r"risk-\d+\.vtu", v))
lines = open(os.path.join(run, vtus[-1])).read().splitlines()
start = next(i for i, l in enumerate(lines) if 'Name="hot_tear_risk"' in l) + 1
risk = [float(v) for v in lines[start:start + n_points]]
for p in torn:
    if risk[p] != 1.:
        errors.append(f"point {p}: risk {risk[p]} in {vtus[-1]} after its tear")
if errors:
    sys.exit("\n".join(errors))
print(f"{len(torn)} torn points keep their history")
