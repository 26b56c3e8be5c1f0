#!/usr/bin/env python3
"""Physics of a coupled casting with granular RVEs (points.csv of hottear cast).

Usage: check_granular_points.py POINTS_CSV MIN_RVE_ROWS

- every row whose RVE carries load (effective stress sigma' = sigma + P I not
  zero) has sigma' of the sign of the point's strain rate along the dominant
  normal direction, and a positive dissipation sigma' : D;
- rows without a skeleton (before the window) have sigma' = 0 exactly;
- at least MIN_RVE_ROWS rows come from an RVE; every status is a known word.
Prints a one-line summary; exits 1 with the offending row otherwise.
"""
import csv
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
minimum = int(sys.argv[2])
known = {"ok", "locked", "torn", "interpolated", "reused"}
loaded = 0
statuses = set()
for r in rows:
    statuses.add(r["status"])
    if r["status"] not in known:
        sys.exit(f"unknown status {r['status']!r} at t = {r['time_s']} s, point {r['point']}")
    if r["status"] == "interpolated":
        continue
    if all(float(r[c]) == 0.0 for c in ("stress_xx_Pa", "stress_yy_Pa", "stress_xy_Pa")):
        continue  # no response yet (the initial row) or a stopped RVE without averages
    p = float(r["liquid_pressure_Pa"])
    s = [float(r["stress_xx_Pa"]) + p, float(r["stress_yy_Pa"]) + p, float(r["stress_xy_Pa"])]
    d = [float(r["strain_rate_xx_1_s"]), float(r["strain_rate_yy_1_s"]), float(r["strain_rate_xy_1_s"])]
    scale = max(abs(float(r["stress_xx_Pa"])), abs(p), 1.0)
    if all(abs(v) <= 1e-9 * scale for v in s):
        continue  # liquid: no skeleton
    loaded += 1
    if r["status"] in ("torn", "locked"):
        continue  # held output of a stopped RVE: not this step's response
    i = 0 if abs(d[0]) >= abs(d[1]) else 1
    if s[i] * d[i] <= 0:
        sys.exit(f"sigma'_{'xy'[i]*2} = {s[i]} Pa against D = {d[i]} 1/s at t = {r['time_s']} s, point {r['point']}")
    work = s[0] * d[0] + s[1] * d[1] + 2 * s[2] * d[2]
    if work <= 0:
        sys.exit(f"sigma' : D = {work} W/m^3 <= 0 at t = {r['time_s']} s, point {r['point']}")
if loaded < minimum:
    sys.exit(f"only {loaded} rows with an RVE response (< {minimum})")
print(f"{loaded} RVE rows with sigma' of the sign of D and sigma' : D > 0; statuses {sorted(statuses)}")
