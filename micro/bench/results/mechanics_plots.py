#!/usr/bin/python3
"""Plots of docs/benchmarks.md, section "RVE mechanics", from the CSV files
that `bench_mechanics --csv DIR` writes (the committed ones are next to this
script):

    /usr/bin/python3 micro/bench/results/mechanics_plots.py [DIR [IMAGES]]

DIR defaults to this script's folder, IMAGES to docs/images. Needs matplotlib
(Debian: python3-matplotlib).
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
data = sys.argv[1] if len(sys.argv) > 1 else here
images = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "..", "..", "docs", "images")


def rows(name):
    with open(os.path.join(data, name)) as f:
        return list(csv.DictReader(f))


def work_precision():
    families = defaultdict(list)
    for r in rows("mechanics_steps.csv"):
        families[(r["feeding"], r["control"] + " + " + r["scheme"])].append(r)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    panels = [
        ("ideal", "branch_error", "ideal feeding: stress error"),
        ("none", "branch_error", "no feeding: stress error up to 0.9 eps_lock"),
        ("none", "end_strain_error", "no feeding: locking strain error"),
    ]
    style = {"fixed + euler": "s-", "closure + euler": "o-", "closure + heun": "^-", "adaptive + heun": "d-"}
    for ax, (feeding, column, title) in zip(axes, panels):
        for family, marker in style.items():
            runs = families.get((feeding, family), [])
            points = sorted((float(r["wall_s"]), float(r[column]), r["parameter"]) for r in runs)
            points = [p for p in points if p[1] > 0]
            if not points:
                continue
            ax.loglog([p[0] for p in points], [p[1] for p in points], marker, label=family)
            for x, y, label in points:
                ax.annotate(label, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        # The default step control.
        for r in families.get((feeding, "closure + euler"), []):
            if float(r["parameter"]) == 0.2 and float(r[column]) > 0:
                ax.loglog([float(r["wall_s"])], [float(r[column])], "o", ms=12, mfc="none", mec="k",
                          label="current default")
        ax.set_xlabel("wall time of run_tension_test (s)")
        ax.set_ylabel("error")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Step controls, 200 grains, g = 0.92, 4 % strain (reference: Heun + closure 0.01)")
    fig.tight_layout()
    fig.savefig(os.path.join(images, "bench_mechanics_work_precision.png"), dpi=110)


def stress_strain():
    curves = defaultdict(list)
    for r in rows("mechanics_curves.csv"):
        curves[(r["feeding"], r["run"])].append((float(r["strain"]), float(r["stress_xx"])))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for ax, feeding in zip(axes, ["ideal", "none"]):
        for (f, run), points in sorted(curves.items()):
            if f != feeding:
                continue
            ax.plot([100 * p[0] for p in points], [p[1] for p in points], "-" if "reference" in run else ".-",
                    lw=2.5 if "reference" in run else 1, ms=3, label=run)
        if feeding == "none":
            ax.set_yscale("log")
        ax.set_xlabel("strain (%)")
        ax.set_ylabel("sigma_xx (Pa)")
        ax.set_title(("ideal feeding" if feeding == "ideal" else "no feeding (locks)") + ", P_0 = 0", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(images, "bench_mechanics_stress_strain.png"), dpi=110)


def scaling():
    series = defaultdict(list)
    for r in rows("mechanics_scaling.csv"):
        if r["symmetry"] == "symmetric":
            series[r["backend"]].append((int(r["grains"]), float(r["step_s"]), float(r["factorization_s"])))
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    for backend, points in sorted(series.items()):
        points.sort()
        n = [p[0] for p in points]
        line, = ax.loglog(n, [p[1] for p in points], "o-", label=backend + ": step")
        ax.loglog(n, [p[2] for p in points], "x--", color=line.get_color(), label=backend + ": factorization")
    if series:
        n0, t0 = min(min(points) for points in series.values())[:2]
        guide = [n0, 2e5]
        for exponent in (1.0, 1.3):
            ax.loglog(guide, [t0 * (x / n0) ** exponent for x in guide], ":", color="gray")
            ax.annotate("N^%.1f" % exponent, (guide[1], t0 * (guide[1] / n0) ** exponent), fontsize=8)
    ax.set_xlabel("grains N")
    ax.set_ylabel("seconds per step")
    ax.set_title("One solve of the tension test, g = 0.92 (after the analysis)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(images, "bench_mechanics_scaling.png"), dpi=110)


os.makedirs(images, exist_ok=True)
work_precision()
stress_strain()
scaling()
