#!/usr/bin/python3
"""Draws the analogues of the paper's Figures 4-9 and 11 from a survival (and transfer) output folder.

Usage: plot_figures.py OUT_DIR   (run `analyze OUT_DIR` first; scripts/figures.sh does both)
Reads OUT_DIR/generations.csv, OUT_DIR/analysis/*.csv and, if present, OUT_DIR/transfer.csv;
writes OUT_DIR/figures/*.png. Figures whose data is missing are skipped with a note.
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_with_paper  # noqa: E402  (lambda_matings_points)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"embodied": ("black", "embodied evolution"), "centralized": ("0.55", "centralized selection")}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pooled(rows, key):
    """Mean over runs and the standard deviation over all agents of all runs (the per-run std pooled)."""
    by_gen = defaultdict(list)
    for r in rows:
        by_gen[int(r["generation"])].append((float(r[key + "_mean"]), float(r.get(key + "_std", 0.0) or 0.0)))
    gens = sorted(by_gen)
    means, stds = [], []
    for g in gens:
        v = by_gen[g]
        m = sum(x for x, _ in v) / len(v)
        second = sum(s * s + x * x for x, s in v) / len(v)
        means.append(m)
        stds.append(math.sqrt(max(second - m * m, 0.0)))
    return gens, means, stds


def figure4(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for selection in ("embodied", "centralized"):
        sel = [r for r in rows if r["selection"] == selection]
        if not sel:
            continue
        colour, label = STYLE[selection]
        for ax, key in zip(axes, ("reproductive_matings", "batteries")):
            g, m, s = pooled(sel, key)
            ax.plot(g, m, color=colour, label=label)
            ax.plot(g, [a + b for a, b in zip(m, s)], color=colour, ls="--", lw=0.8)
            ax.plot(g, [a - b for a, b in zip(m, s)], color=colour, ls="--", lw=0.8)
    axes[0].axhline(0.5, color="black", ls=":", lw=1, label="sustainable population (0.5)")
    axes[0].set_ylabel("reproductive matings per agent")
    axes[1].set_ylabel("battery captures per agent")
    for ax, t in zip(axes, ("(a)", "(b)")):
        ax.set_xlabel("generation")
        ax.set_title(t)
    axes[0].legend(fontsize=8)
    fig.suptitle("Figure 4: mean over runs, dashed: ± std over all agents")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_performance.png"), dpi=110)
    plt.close(fig)


def figure8(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    sel = [r for r in rows if r["selection"] == "embodied"] or rows
    for ax, keys in zip(axes, (("alpha", "tau"), ("gamma", "lambda"))):
        for key, colour in zip(keys, ("0.55", "black")):
            g, m, s = pooled(sel, key)
            ax.plot(g, m, color=colour, label=key)
            ax.plot(g, [a + b for a, b in zip(m, s)], color=colour, ls="--", lw=0.8)
            ax.plot(g, [a - b for a, b in zip(m, s)], color=colour, ls="--", lw=0.8)
        ax.set_xlabel("generation")
        ax.legend()
    axes[0].set_title("(a) α and τ")
    axes[1].set_title("(b) γ and λ")
    fig.suptitle("Figure 8: metaparameters (%s selection)" % sel[0]["selection"])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig8_metaparameters.png"), dpi=110)
    plt.close(fig)


def lambda_matings_panel(ax, pts, title):
    """One panel of Figure 9: a point per run and, with 3 or more, the least-squares line and r in the title."""
    ax.scatter([p[0] for p in pts], [p[1] for p in pts], facecolors="none", edgecolors="black")
    if len(pts) >= 3:
        n = len(pts)
        mx = sum(p[0] for p in pts) / n
        my = sum(p[1] for p in pts) / n
        sxx = sum((p[0] - mx) ** 2 for p in pts)
        syy = sum((p[1] - my) ** 2 for p in pts)
        sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
        if sxx > 0 and syy > 0:
            slope = sxy / sxx
            xs = [min(p[0] for p in pts), max(p[0] for p in pts)]
            ax.plot(xs, [my + slope * (x - mx) for x in xs], color="black")
            title += ", r = %.2f" % (sxy / math.sqrt(sxx * syy))
    ax.set_xlabel("mean λ")
    ax.set_ylabel("mean matings per agent")
    ax.set_title(title, fontsize=9)


def figure9(rows, out, window=20):
    """Left: the paper's Figure 9 (each run's means in the last generation). Right: the same with each run's λ and
    matings averaged over its last `window` generations, which averages out one generation's sampling noise."""
    scheme = "embodied" if any(r["selection"] == "embodied" for r in rows) else rows[0]["selection"]
    last = max(int(r["generation"]) for r in rows if r["selection"] == scheme)
    first = max(1, last - window + 1)
    pts = compare_with_paper.lambda_matings_points(rows, scheme, {last})
    averaged = compare_with_paper.lambda_matings_points(rows, scheme, set(range(first, last + 1)))
    fig, axes = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
    lambda_matings_panel(axes[0], pts, "Figure 9: generation %d, %d runs" % (last, len(pts)))
    lambda_matings_panel(axes[1], averaged, "means over generations %d-%d, %d runs" % (first, last, len(averaged)))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig9_lambda_vs_matings.png"), dpi=110)
    plt.close(fig)


def grid(rows, xkey, ykey, vkey):
    xs = sorted({int(r[xkey]) for r in rows})
    ys = sorted({int(r[ykey]) for r in rows})
    value = {(int(r[xkey]), int(r[ykey])): float(r[vkey]) for r in rows}
    return xs, ys, [[value.get((x, y), float("nan")) for x in xs] for y in ys]


def figure5(path, out):
    rows = [r for r in read_csv(path) if r["selection"] == "embodied"] or read_csv(path)
    gens = sorted({int(r["generation"]) for r in rows})
    wanted = [g for g in gens if g in (10, 40)] + [gens[-1]]
    wanted = sorted(set(wanted))
    fig, axes = plt.subplots(2 * len(wanted), 3, figsize=(11, 3.6 * len(wanted)), constrained_layout=True,
                             gridspec_kw={"height_ratios": [4, 1] * len(wanted), "width_ratios": [3, 1, 2]})
    layout = {(0, 0): 2, (0, 1): 3, (0, 2): 1, (1, 0): 4, (1, 2): 5}
    names = {1: "S1 battery + face", 2: "S2 battery + tail LED", 3: "S3 battery", 4: "S4 tail LED", 5: "S5 face"}
    for gi, g in enumerate(wanted):
        for (row, col), t in layout.items():
            ax = axes[2 * gi + row][col]
            sub = [r for r in rows if int(r["generation"]) == g and int(r["state_type"]) == t]
            xs, ys, z = grid(sub, "robot_cm", "battery_cm", "foraging_energy_mean")
            if t in (2, 4):  # the paper's "negative" x-axis: distance to the tail LED
                z = [row[::-1] for row in z]
                extent = [-max(xs) - 2.5, -min(xs) + 2.5, min(ys) - 2.5, max(ys) + 2.5]
            else:
                extent = [min(xs) - 2.5, max(xs) + 2.5, min(ys) - 2.5, max(ys) + 2.5]
            im = ax.imshow(z, origin="lower", aspect="auto", extent=extent, cmap="jet", vmin=0, vmax=500)
            ax.set_title("gen %d: %s" % (g, names[t]), fontsize=8)
            ax.tick_params(labelsize=7)
            if t == 3:
                ax.set_xticks([])
            if row == 1:
                ax.set_yticks([])
            ax.set_xlim(extent[0], extent[1])
        axes[2 * gi + 1][1].axis("off")
    fig.colorbar(im, ax=axes, shrink=0.6, label="energy threshold E_m (forage at or below)")
    fig.suptitle("Figure 5: selection policy. x: distance to tail LED (< 0) or face (> 0), y: to battery (cm)",
                 fontsize=10)
    fig.savefig(os.path.join(out, "fig5_selection_policy.png"), dpi=100)
    plt.close(fig)


def figure6(path, out):
    rows = [r for r in read_csv(path) if r["selection"] == "embodied"] or read_csv(path)
    gens = sorted({int(r["generation"]) for r in rows})
    wanted = [g for g in gens if g in (50, 100, 200, 400)] or gens[-1:]
    fig, axes = plt.subplots(1, len(wanted), figsize=(3.6 * len(wanted), 3.2), squeeze=False)
    for ax, g in zip(axes[0], wanted):
        sub = [r for r in rows if int(r["generation"]) == g]
        xs, ys, z = grid(sub, "angle_deg", "distance_cm", "phi_mean")
        im = ax.imshow(z, origin="lower", aspect="auto", extent=[-77.5, 77.5, -2.5, 122.5], cmap="jet")
        ax.set_title("generation %d" % g, fontsize=9)
        ax.set_xlabel("angle to battery (deg)")
        fig.colorbar(im, ax=ax)
    axes[0][0].set_ylabel("distance to battery (cm)")
    fig.suptitle("Figure 6: mean foraging potential Φ")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6_foraging_potential.png"), dpi=100)
    plt.close(fig)


def figure7(path, out):
    rows = [r for r in read_csv(path) if r["selection"] == "embodied"] or read_csv(path)
    gens = sorted({int(r["generation"]) for r in rows})
    wanted = [g for g in gens if g in (50, 100, 200, 400)] or gens[-1:]
    fig, axes = plt.subplots(len(wanted), 2, figsize=(8, 3 * len(wanted)), squeeze=False)
    for gi, g in enumerate(wanted):
        for col, target in enumerate(("tail_led", "face")):
            sub = [r for r in rows if int(r["generation"]) == g and r["target"] == target]
            xs, ys, z = grid(sub, "angle_deg", "distance_cm", "phi_mean")
            ax = axes[gi][col]
            im = ax.imshow(z, origin="lower", aspect="auto", extent=[-77.5, 77.5, min(ys) - 2.5, max(ys) + 2.5],
                           cmap="jet")
            ax.set_title("gen %d, %s visible (run %s)" % (g, target.replace("_", " "), sub[0]["run"]), fontsize=8)
            fig.colorbar(im, ax=ax)
    fig.suptitle("Figure 7: mean mating potential Φ of the best run (x: angle deg, y: distance cm)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7_mating_potential.png"), dpi=100)
    plt.close(fig)


def figure11(path, out):
    rows = read_csv(path)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    robots = sorted({int(r["robot"]) for r in rows})
    for ax, key, title in zip(axes, ("batteries", "matings"), ("(a) captured batteries", "(b) matings")):
        labels, means, stds = [], [], []
        for shaping in ("1", "0"):
            for robot in robots:
                v = [float(r[key]) for r in rows if r["shaping"] == shaping and int(r["robot"]) == robot]
                if not v:
                    continue
                m = sum(v) / len(v)
                labels.append("CR%d %s" % (robot + 1, "shaping" if shaping == "1" else "no shaping"))
                means.append(m)
                stds.append(math.sqrt(sum((x - m) ** 2 for x in v) / len(v)))
        ax.bar(range(len(means)), means, yerr=stds, color=["0.3", "0.5", "0.7", "0.85"][: len(means)], capsize=4)
        ax.set_xticks(range(len(means)))
        ax.set_xticklabels(labels, fontsize=8, rotation=15)
        ax.set_title(title)
    fig.suptitle("Figure 11 (simulation): one lifetime of the best individuals, with and without shaping")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig11_transfer.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = sys.argv[1]
    figures = os.path.join(root, "figures")
    os.makedirs(figures, exist_ok=True)
    done = []
    generations = os.path.join(root, "generations.csv")
    if os.path.exists(generations):
        rows = read_csv(generations)
        figure4(rows, figures)
        figure8(rows, figures)
        figure9(rows, figures)
        done += ["fig4", "fig8", "fig9"]
    steps = [("fig5", "analysis/fig5_selection_policy.csv", figure5), ("fig6", "analysis/fig6_foraging_potential.csv", figure6),
             ("fig7", "analysis/fig7_mating_potential.csv", figure7), ("fig11", "transfer.csv", figure11)]
    for name, rel, draw in steps:
        path = os.path.join(root, rel)
        if os.path.exists(path):
            draw(path, figures)
            done.append(name)
        else:
            print("plot_figures: %s skipped (no %s)" % (name, rel), file=sys.stderr)
    print("plot_figures: wrote %s to %s" % (", ".join(done), figures), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
