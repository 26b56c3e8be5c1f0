#!/usr/bin/python3
"""Plots of the RVE solidification study (docs/rve-solidification-study.md).

    /usr/bin/python3 micro/bench/results/study_plots.py [RESULTS_DIR [IMAGES_DIR]]

Reads the CSV files written by `study_solidification all --csv RESULTS_DIR`
(default: this script's directory) and writes docs/images/study_*.png.
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = sys.argv[1] if len(sys.argv) > 1 else HERE
IMAGES = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "..", "..", "..", "docs", "images")
D_AV = 100e-6


def read(name):
    with open(os.path.join(RESULTS, name)) as f:
        rows = list(csv.DictReader(f))
    out = {}
    for key in rows[0]:
        values = []
        for r in rows:
            try:
                values.append(float(r[key]))
            except ValueError:
                values.append(r[key])
        out[key] = np.array(values, dtype=object if isinstance(values[0], str) else float)
    return out


def hexagonal(gs):
    s = D_AV * math.sqrt(math.pi / (2 * math.sqrt(3)))
    r = np.sqrt(gs)
    return s * s / 12 * (1 - r) ** 3 / r


def kozeny_carman(gs):
    return D_AV**2 * (1 - gs) ** 3 / (180 * gs**2)


def save(fig, name):
    fig.tight_layout()
    path = os.path.join(IMAGES, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote", os.path.normpath(path))


def seeds_of(data, model="back-diffusion"):
    out = []
    for seed in sorted(set(data["seed"][data["model"] == model])):
        m = (data["model"] == model) & (data["seed"] == seed) & (data["eutectic"] == 0)
        out.append({k: v[m] for k, v in data.items()})
    return out


def permeability(path, stats):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8))
    gs = stats["solid_fraction"]
    # K against the liquid fraction 1 - gs on log axes (gs grows to the right).
    for run in seeds_of(path):
        m = (run["solid_fraction"] >= 0.78) & (run["K_xx_m2"] > 0)
        a.loglog(1 - run["solid_fraction"][m], run["K_xx_m2"][m], color="tab:blue", lw=0.5, alpha=0.45)
    mean, sd = stats["K_xx_mean"], stats["K_xx_sd"]
    pos = mean > 0
    a.loglog(1 - gs[pos], mean[pos], color="tab:blue", lw=2, label="K_xx, mean of 8 seeds (thin: each seed)")
    a.fill_between(1 - gs[pos], np.maximum(mean - sd, 1e-30)[pos], (mean + sd)[pos], color="tab:blue", alpha=0.25,
                   label="± 1 sd")
    pos_y = stats["K_yy_mean"] > 0
    a.loglog(1 - gs[pos_y], stats["K_yy_mean"][pos_y], color="tab:orange", lw=1.5, ls="--", label="K_yy, mean")
    scheil = seeds_of(path, "scheil")[0]
    m = scheil["solid_fraction"] >= 0.78
    a.loglog(1 - scheil["solid_fraction"][m], scheil["K_xx_m2"][m], color="tab:green", lw=1.2, ls="-.",
             label="K_xx, Scheil, seed 1 (to the eutectic, gs = 0.985)")
    g = 1 - np.logspace(np.log10(0.2), np.log10(4e-4), 400)
    a.loglog(1 - g, hexagonal(g), color="k", lw=1, label="hexagonal closed form, same grain area")
    a.loglog(1 - g, kozeny_carman(g), color="tab:red", lw=1, ls=":", label="Kozeny–Carman, d = D_av, constant 180")
    a.set_xlim(0.2, 4e-4)
    a.set_ylim(1e-21, 3e-12)
    a.set_xlabel("liquid fraction 1 − gs (gs = 0.8 … 0.9996)")
    a.set_ylabel("permeability K (m², per unit depth)")
    a.set_title("200-grain box RVEs, back-diffusion, −1 K/s")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8, loc="upper right")

    kh = hexagonal(gs)
    b.plot(gs, stats["K_xx_mean"] / kh, color="tab:blue", lw=2, label="K_xx / K_hex (mean ± sd)")
    b.fill_between(gs, (stats["K_xx_mean"] - stats["K_xx_sd"]) / kh, (stats["K_xx_mean"] + stats["K_xx_sd"]) / kh,
                   color="tab:blue", alpha=0.25)
    b.plot(gs, stats["K_yy_mean"] / kh, color="tab:orange", lw=1.5, ls="--", label="K_yy / K_hex (mean)")
    b.plot(gs, stats["K_xx_scheil_mean"] / kh, color="tab:green", lw=1.2, ls="-.",
           label="K_xx / K_hex, Scheil (mean of the same 8 seeds)")
    ratio, ratio_sd = stats["K_xx_bd_over_scheil_mean"], stats["K_xx_bd_over_scheil_sd"]
    b.plot(gs, ratio, color="tab:purple", lw=1.5, label="K_xx back-diffusion / Scheil, same seed (mean ± sd)")
    b.fill_between(gs, ratio - ratio_sd, ratio + ratio_sd, color="tab:purple", alpha=0.15)
    b.plot(gs, kozeny_carman(gs) / kh, color="tab:red", lw=1, ls=":", label="K_KC / K_hex")
    b.axhline(1, color="k", lw=0.8)
    b.set_xlim(0.8, 1.0)
    b.set_ylim(0, 1.5)
    b.set_xlabel("mean solid fraction gs")
    b.set_ylabel("K / K_hex(gs)")
    b.set_title("relative to the hexagonal array")
    b.grid(True, alpha=0.3)
    b.legend(fontsize=8, loc="lower left")
    save(fig, "study_permeability.png")


def percolation(path, stats):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    gs = stats["solid_fraction"]
    runs = seeds_of(path)
    a, b, c = axes
    for run in runs:
        a.plot(run["solid_fraction"], 100 * run["isolated_all_sides"], color="tab:blue", lw=0.5, alpha=0.4)
        a.plot(run["solid_fraction"], 100 * run["isolated_top"], color="tab:red", lw=0.5, alpha=0.4)
    for key, color, label in (("isolated_all", "tab:blue", "fed from all four sides"),
                              ("isolated_top", "tab:red", "fed from the top only")):
        mean, sd = 100 * stats[key + "_mean"], 100 * stats[key + "_sd"]
        a.plot(gs, mean, color=color, lw=2, label=label + " (mean; thin: seeds)")
        a.fill_between(gs, np.maximum(mean - sd, 0), mean + sd, color=color, alpha=0.2)
    a.axhline(1, color="k", lw=0.8, ls="--", label="1 %")
    a.set_xlim(0.97, 1.0)
    a.set_ylim(0, 100)
    a.set_xlabel("mean solid fraction gs")
    a.set_ylabel("isolated liquid channels (% of liquid channels)")
    a.set_title("isolated liquid, 200 grains, 8 seeds")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8, loc="upper left")
    inset = a.inset_axes([0.12, 0.38, 0.42, 0.32])
    for key, color in (("isolated_all", "tab:blue"), ("isolated_top", "tab:red")):
        inset.plot(gs, 100 * stats[key + "_mean"], color=color, lw=1.5)
    inset.axhline(1, color="k", lw=0.8, ls="--")
    inset.set_xlim(0.985, 0.996)
    inset.set_ylim(0, 5)
    inset.tick_params(labelsize=7)
    inset.grid(True, alpha=0.3)

    for run in runs:
        b.plot(run["solid_fraction"], run["largest_cluster_fraction"], color="tab:purple", lw=0.5, alpha=0.4)
    b.plot(gs, stats["largest_cluster_mean"], color="tab:purple", lw=2, label="largest cluster / grains")
    b.fill_between(gs, stats["largest_cluster_mean"] - stats["largest_cluster_sd"],
                   stats["largest_cluster_mean"] + stats["largest_cluster_sd"], color="tab:purple", alpha=0.2)
    b.plot(gs, stats["n_clusters_mean"] / 200, color="tab:gray", lw=2, label="clusters / grains (singletons count)")
    b.fill_between(gs, (stats["n_clusters_mean"] - stats["n_clusters_sd"]) / 200,
                   (stats["n_clusters_mean"] + stats["n_clusters_sd"]) / 200, color="tab:gray", alpha=0.2)
    span = [r["solid_fraction"][np.argmax(r["cluster_spans_x"] > 0)] for r in runs if np.any(r["cluster_spans_x"] > 0)]
    b.axvspan(min(span), max(span), color="tab:olive", alpha=0.2, label="a cluster spans left–right (range of seeds)")
    b.set_xlim(0.97, 1.0)
    b.set_ylim(0, 1.02)
    b.set_xlabel("mean solid fraction gs")
    b.set_title("clusters of bridged grains")
    b.grid(True, alpha=0.3)
    b.legend(fontsize=8, loc="center left")

    # Channels of each kind: every channel is bridged at the eutectic.
    at_eutectic = (path["model"] == "back-diffusion") & (path["eutectic"] == 1)
    n_att = path["bridges_attractive"][at_eutectic]
    n_rep = path["bridges_repulsive"][at_eutectic]
    att = np.array([np.interp(gs, r["solid_fraction"], r["bridges_attractive"]) / n for r, n in zip(runs, n_att)])
    rep = np.array([np.interp(gs, r["solid_fraction"], r["bridges_repulsive"]) / n for r, n in zip(runs, n_rep)])
    held = np.array([np.interp(gs, r["solid_fraction"], r["held_films"]) / n for r, n in zip(runs, n_rep)])
    c.plot(gs, 100 * att.mean(0), color="tab:cyan", lw=2,
           label="attractive boundaries bridged (%.0f %% of channels)" % (100 * n_att.sum() / (n_att + n_rep).sum()))
    c.plot(gs, 100 * rep.mean(0), color="tab:brown", lw=2, ls="--", label="repulsive boundaries bridged")
    c.plot(gs, 100 * held.mean(0), color="k", lw=1, ls=":", label="repulsive films held at d/2")
    c.set_xlim(0.97, 1.0)
    c.set_ylim(0, 100)
    c.set_xlabel("mean solid fraction gs")
    c.set_ylabel("% of the channels of that kind (mean of 8 seeds)")
    c.set_title("bridges by boundary kind")
    c.grid(True, alpha=0.3)
    c.legend(fontsize=8, loc="upper left")
    save(fig, "study_percolation.png")


def films(data):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.6))
    bins = np.linspace(0, 3, 61)
    for model, color in (("scheil", "tab:green"), ("back-diffusion", "tab:blue")):
        for target, ls in ((0.95, "-"), (0.98, "--")):
            m = (data["model"] == model) & (np.abs(data["target_solid_fraction"] - target) < 1e-9)
            a.hist(data["h_um"][m], bins=bins, histtype="step", color=color, ls=ls, lw=1.5,
                   label="%s, gs = %.2f" % (model, target))
    a.set_xlabel("film half-width h (µm; bridged channels at 0)")
    a.set_ylabel("channels")
    a.set_title("film widths, seed 1 (548 channels)")
    a.legend(fontsize=8)
    a.grid(True, alpha=0.3)
    for model, color, marker in (("scheil", "tab:green", "s"), ("back-diffusion", "tab:blue", "o")):
        m = (data["model"] == model) & (np.abs(data["target_solid_fraction"] - 0.98) < 1e-9)
        bridged = data["bridged"][m] > 0
        b.scatter(data["H_um"][m][~bridged], 1 - data["g"][m][~bridged], s=8, color=color, marker=marker,
                  label=model + ", liquid", alpha=0.7)
        if bridged.any():
            b.scatter(data["H_um"][m][bridged], np.full(bridged.sum(), 2e-5), s=14, color="tab:red", marker="x",
                      label=model + ", bridged (drawn at 2e-5)")
    b.set_yscale("log")
    b.set_xlabel("triangle height H (µm)")
    b.set_ylabel("liquid fraction 1 − g of the channel's triangles")
    b.set_title("channels at the same mean gs = 0.98 (each model at its own T)")
    b.legend(fontsize=8)
    b.grid(True, which="both", alpha=0.3)
    save(fig, "study_films.png")


def size(data, paths):
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    sizes = sorted(set(data["n_grains"]))
    N = np.array(sizes)
    (a, b), (c, d) = axes
    for key, label, color in (("K_xx_900", "gs = 0.90", "tab:blue"), ("K_xx_950", "gs = 0.95", "tab:orange"),
                              ("K_xx_980", "gs = 0.98", "tab:green"), ("K_xx_995", "gs = 0.995", "tab:red")):
        ref = data[key][data["n_grains"] == sizes[-1]].mean()
        mean = np.array([data[key][data["n_grains"] == n].mean() for n in sizes]) / ref
        sd = np.array([data[key][data["n_grains"] == n].std(ddof=1) for n in sizes]) / ref
        if key != "K_xx_995":  # near the percolation threshold: off this scale (table and panel b)
            a.errorbar(N * (1 + 0.05 * (color == "tab:orange") - 0.05 * (color == "tab:green")), mean, yerr=sd,
                       marker="o", capsize=3, color=color, label=label)
        rel = np.array([data[key][data["n_grains"] == n].std(ddof=1) / data[key][data["n_grains"] == n].mean()
                        for n in sizes])
        b.loglog(N, 100 * rel, marker="o", color=color, label=label)
    a.axhline(1, color="k", lw=0.8)
    a.set_xscale("log")
    a.set_xlabel("grains N")
    a.set_ylabel("K_xx / mean K_xx at N = %d (± 1 sd over seeds)" % sizes[-1])
    a.set_title("permeability: drift of the mean (gs = 0.995: see the table)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)
    b.loglog(N, 6.4 * np.sqrt(200 / N), color="k", lw=0.8, ls="--", label="∝ N^(-1/2)")
    b.set_xlabel("grains N")
    b.set_ylabel("sd / mean of K_xx over seeds (%)")
    b.set_title("permeability: spread over seeds")
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=8)

    for key, label, color in (("gs_1pct_all", "gs at 1 % isolated, fed from all sides", "tab:blue"),
                              ("gs_1pct_top", "gs at 1 % isolated, fed from the top", "tab:red"),
                              ("gs_no_liquid_path_x", "gs where no liquid path crosses (x)", "tab:gray"),
                              ("gs_cluster_spans_x", "gs where a cluster spans left–right", "tab:olive")):
        mean = np.array([np.nanmean(data[key][data["n_grains"] == n]) for n in sizes])
        sd = np.array([np.nanstd(data[key][data["n_grains"] == n], ddof=1) for n in sizes])
        c.errorbar(N, mean, yerr=sd, marker="o", capsize=3, color=color, label=label)
    c.set_xscale("log")
    c.set_xlabel("grains N")
    c.set_ylabel("mean solid fraction gs (± 1 sd over seeds)")
    c.set_title("percolation thresholds")
    c.grid(True, which="both", alpha=0.3)
    c.legend(fontsize=8, loc="lower right")

    colors = plt.cm.viridis(np.linspace(0, 0.9, len(sizes)))
    grid = np.linspace(0.97, 0.9994, 300)
    for n, color in zip(sizes, colors):
        curves = []
        for seed in sorted(set(paths["seed"][paths["n_grains"] == n])):
            m = (paths["n_grains"] == n) & (paths["seed"] == seed) & (paths["eutectic"] == 0)
            curves.append(np.interp(grid, paths["solid_fraction"][m], paths["largest_cluster_fraction"][m],
                                    right=np.nan))
        d.plot(grid, np.nanmean(curves, 0), color=color, lw=1.5, label="N = %d (%d seeds)" % (n, len(curves)))
    d.set_xlim(0.98, 1.0)
    d.set_xlabel("mean solid fraction gs")
    d.set_ylabel("largest cluster / grains (mean over seeds)")
    d.set_title("largest cluster against gs and N")
    d.grid(True, alpha=0.3)
    d.legend(fontsize=8, loc="upper left")
    save(fig, "study_size.png")


def size_isolated(paths):
    fig, ax = plt.subplots(1, 1, figsize=(7, 4.6))
    sizes = sorted(set(paths["n_grains"]))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(sizes)))
    grid = np.linspace(0.97, 0.9994, 300)
    for n, color in zip(sizes, colors):
        for key, ls in (("isolated_all_sides", "-"), ("isolated_top", "--")):
            curves = []
            for seed in sorted(set(paths["seed"][paths["n_grains"] == n])):
                m = (paths["n_grains"] == n) & (paths["seed"] == seed) & (paths["eutectic"] == 0)
                curves.append(np.interp(grid, paths["solid_fraction"][m], paths[key][m], right=np.nan))
            ax.plot(grid, 100 * np.nanmean(curves, 0), color=color, ls=ls, lw=1.3,
                    label="N = %d" % n if ls == "-" else None)
    ax.plot([], [], color="k", ls="-", label="fed from all sides")
    ax.plot([], [], color="k", ls="--", label="fed from the top")
    ax.axhline(1, color="k", lw=0.8, ls=":")
    ax.set_xlim(0.985, 1.0)
    ax.set_ylim(0, 100)
    ax.set_xlabel("mean solid fraction gs")
    ax.set_ylabel("isolated liquid channels (%, mean over seeds)")
    ax.set_title("isolated liquid against gs and N")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    save(fig, "study_size_isolated.png")


def main():
    os.makedirs(IMAGES, exist_ok=True)
    path = read("study_path.csv")
    stats = read("study_path_stats.csv")
    permeability(path, stats)
    percolation(path, stats)
    films(read("study_films.csv"))
    size_data, size_paths = read("study_size.csv"), read("study_size_paths.csv")
    size(size_data, size_paths)
    size_isolated(size_paths)


if __name__ == "__main__":
    main()
