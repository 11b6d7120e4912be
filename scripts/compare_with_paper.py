#!/usr/bin/python3
"""Prints our numbers beside the paper's (Sections 4.1-4.4 and 5) as a Markdown table, from a survival output
folder (after analyze) and optionally a transfer output folder.

Usage: compare_with_paper.py OUT_DIR [TRANSFER_DIR]
"""
import csv
import json
import math
import os
import sys
from collections import defaultdict


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def by_generation(rows, selection, key):
    d = defaultdict(list)
    for r in rows:
        if r["selection"] == selection:
            d[int(r["generation"])].append(float(r[key]))
    return {g: sum(v) / len(v) for g, v in d.items()}, d


def first_generation_at_least(series, threshold):
    for g in sorted(series):
        if series[g] >= threshold:
            return g
    return None


def all_agent_tau_medians(out, selection):
    """{generation: median of τ over every agent of every run} from the saved populations (populations/), the
    statistic of the paper's Figure 8; {} when none are saved."""
    folder = os.path.join(out, "populations")
    if not os.path.isdir(folder):
        return {}
    taus = defaultdict(list)
    for name in sorted(os.listdir(folder)):
        if not (name.startswith(selection + "_run") and name.endswith(".json") and "_gen" in name):
            continue
        with open(os.path.join(folder, name)) as f:
            population = json.load(f)
        offset = next(seg["offset"] for seg in population["segments"] if seg["name"] == "tau")
        taus[int(population["generation"])].extend(a["genotype"][offset] for a in population["agents"])
    runs = defaultdict(int)
    for name in os.listdir(folder):
        if name.startswith(selection + "_run") and "_gen" in name:
            runs[int(name.split("_gen")[1].split(".")[0])] += 1
    most = max(runs.values()) if runs else 0
    medians = {}
    for g, values in taus.items():
        if runs[g] < most:
            continue  # a generation saved by only some runs is not a median over all of them
        values.sort()
        n = len(values)
        medians[g] = values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2])
    return medians


def mean_std(values):
    m = sum(values) / len(values)
    return m, math.sqrt(sum((x - m) ** 2 for x in values) / len(values))


def pooled_std(rows, selection, key, generations):
    """Std over all agents of all runs, pooled from the per-run means and stds, over a range of generations."""
    vals = [(float(r[key + "_mean"]), float(r[key + "_std"])) for r in rows
            if r["selection"] == selection and int(r["generation"]) in generations]
    m = sum(x for x, _ in vals) / len(vals)
    second = sum(s * s + x * x for x, s in vals) / len(vals)
    return m, math.sqrt(max(second - m * m, 0.0))


def pearson(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")


def incomplete_beta(a, b, x):
    """The regularized incomplete beta function I_x(a, b), by its continued fraction (Lentz's method)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    if x > (a + 1.0) / (a + b + 2.0):
        return 1.0 - incomplete_beta(b, a, 1.0 - x)
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1.0 - x)) / a
    tiny = 1e-300
    f, c, d = 1.0, 1.0, 0.0
    for i in range(400):
        m = i // 2
        if i == 0:
            numerator = 1.0
        elif i % 2 == 0:
            numerator = (m * (b - m) * x) / ((a + 2.0 * m - 1.0) * (a + 2.0 * m))
        else:
            numerator = -((a + m) * (a + b + m) * x) / ((a + 2.0 * m) * (a + 2.0 * m + 1.0))
        d = 1.0 + numerator * d
        d = tiny if abs(d) < tiny else d
        d = 1.0 / d
        c = 1.0 + numerator / c
        c = tiny if abs(c) < tiny else c
        f *= c * d
        if abs(1.0 - c * d) < 1e-15:
            break
    return front * (f - 1.0)


def pearson_p_value(r, n):
    """Two-sided p-value of a Pearson correlation r over n points (t = r sqrt((n - 2) / (1 - r^2)), n - 2 df)."""
    if n < 3 or not abs(r) < 1.0:
        return float("nan") if n < 3 else 0.0
    df = n - 2
    t = r * math.sqrt(df / (1.0 - r * r))
    return incomplete_beta(df / 2.0, 0.5, df / (df + t * t))


def lambda_matings_points(rows, selection, generations):
    """Figure 9's points: per run (in run order), its mean λ (lambda_mean) and mean matings (matings_mean), both
    averaged over the given generations (the paper's: the last generation alone)."""
    lam, mat = defaultdict(list), defaultdict(list)
    for r in rows:
        if r["selection"] == selection and int(r["generation"]) in generations:
            lam[r["run"]].append(float(r["lambda_mean"]))
            mat[r["run"]].append(float(r["matings_mean"]))
    return [(sum(lam[k]) / len(lam[k]), sum(mat[k]) / len(mat[k])) for k in sorted(lam)]


def lambda_matings_correlation(rows, selection, generations):
    """Figure 9's statistic over a set of generations: (r, p, runs) of lambda_matings_points. With the last
    generation alone it is the paper's; a window of generations averages out one generation's sampling noise."""
    points = lambda_matings_points(rows, selection, generations)
    r = pearson([x for x, _ in points], [y for _, y in points])
    return r, pearson_p_value(r, len(points)), len(points)


def single_generation_correlations(rows, selection, last, count=10):
    """Figure 9's r in each of the generations last-count+1..last: (min, median, max, how many meet the
    reproduction's target r <= -0.4 with p < 0.05)."""
    singles = [lambda_matings_correlation(rows, selection, {g}) for g in range(max(1, last - count + 1), last + 1)]
    rs = sorted(r for r, _, _ in singles)
    median = 0.5 * (rs[(len(rs) - 1) // 2] + rs[len(rs) // 2])
    return rs[0], median, rs[-1], sum(1 for r, p, _ in singles if r <= -0.4 and p < 0.05)


def stable_generation(series, fraction=0.95, window=10):
    """First generation after which the 10-generation moving mean stays above `fraction` of the final level."""
    gens = sorted(series)
    final = sum(series[g] for g in gens[-50:]) / min(50, len(gens))
    smooth = {}
    for i, g in enumerate(gens):
        lo = max(0, i - window + 1)
        smooth[g] = sum(series[h] for h in gens[lo:i + 1]) / (i + 1 - lo)
    for g in gens:
        if all(smooth[h] >= fraction * final for h in gens if h >= g):
            return g, final
    return None, final


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    rows = read_csv(os.path.join(out, "generations.csv"))
    selections = sorted({r["selection"] for r in rows})
    lines = ["| quantity | paper | " + " | ".join("ours, " + s for s in selections) + " |",
             "|---|---|" + "---|" * len(selections)]

    def add(name, paper, values):
        lines.append("| %s | %s | %s |" % (name, paper, " | ".join(values)))

    cols = defaultdict(dict)
    for s in selections:
        repro, _ = by_generation(rows, s, "reproductive_matings_mean")
        batt, _ = by_generation(rows, s, "batteries_mean")
        last = max(repro)
        runs = len({r["run"] for r in rows if r["selection"] == s})
        cols[s]["runs"] = "%d runs × %d generations" % (runs, last)
        cols[s]["g05"] = str(first_generation_at_least(repro, 0.5))
        cols[s]["r1"] = "%.2f" % repro[1]
        cols[s]["r100"] = "%.2f" % repro.get(100, float("nan"))
        late = [g for g in repro if g > 300]
        cols[s]["r300"] = "%.2f" % (sum(repro[g] for g in late) / len(late)) if late else "—"
        g_stable, level = stable_generation(batt)
        m, sd = pooled_std(rows, s, "batteries", set(range(max(1, last - 49), last + 1)))
        cols[s]["batt"] = "%.1f ± %.1f" % (m, sd)
        cols[s]["batt_stable"] = str(g_stable)
    add("what was run", "20 runs × 400 generations", [cols[s]["runs"] for s in selections])
    add("reproductive matings, generation 1", "≈ 0.3", [cols[s]["r1"] for s in selections])
    add("first generation with ≥ 0.5 reproductive matings", "≈ 5 (embodied), ≈ 10 (centralized)",
        [cols[s]["g05"] for s in selections])
    add("reproductive matings, generation 100", "≈ 7", [cols[s]["r100"] for s in selections])
    add("reproductive matings after generation 300", "≈ 9", [cols[s]["r300"] for s in selections])
    add("battery captures, last 50 generations (mean ± std over agents)", "≈ 42, large variance",
        [cols[s]["batt"] for s in selections])
    add("generation the battery level stabilizes (95 % of final)", "≈ 45 (embodied), ≈ 75 (centralized)",
        [cols[s]["batt_stable"] for s in selections])

    s = "embodied" if "embodied" in selections else selections[0]
    med, _ = by_generation(rows, s, "tau_median")
    taum, _ = by_generation(rows, s, "tau_mean")
    zero_after = None
    for g in sorted(med, reverse=True):
        if med[g] > 0:
            zero_after = g
            break
    last = max(med)
    lines.append("")
    lines.append("Metaparameters (%s selection; the paper reports only this scheme):" % s)
    lines.append("")
    lines.append("| quantity | paper | ours |")
    lines.append("|---|---|---|")
    lines.append("| τ | drops to ≈ 0; median exactly 0 after generation 194 | mean %.3f at generation %d; mean over runs of the run medians %s |"
                 % (taum[last], last, "0 after generation %d" % zero_after if zero_after and zero_after < last else
                    "%.4f at generation %d" % (med[last], last)))
    pooled = all_agent_tau_medians(out, s)
    if pooled:
        saved = sorted(pooled)
        stays_zero = None
        for g in reversed(saved):
            if pooled[g] > 0:
                break
            stays_zero = g
        after200 = [pooled[g] for g in saved if g > 200]
        lines.append("| τ, median over all agents of all runs (the paper's Figure 8), at the %d saved generations | median exactly 0 after generation 194 | %s; largest after generation 200: %s |"
                     % (len(saved), "exactly 0 from saved generation %d on" % stays_zero if stays_zero else
                        "%.4f at generation %d" % (pooled[saved[-1]], saved[-1]),
                        "%.4f" % max(after200) if after200 else "none saved"))
    gens = set(range(min(150, max(1, last // 2)), last + 1))
    for key, paper in (("alpha", "0.24 ± 0.09"), ("gamma", "0.94 ± 0.08")):
        m, sd = pooled_std(rows, s, key, gens)
        lines.append("| %s after generation 150 (mean ± std over agents) | %s | %.2f ± %.2f |" % (key, paper, m, sd))
    lam, _ = by_generation(rows, s, "lambda_mean")
    m, sd = pooled_std(rows, s, "lambda", set(range(max(1, last // 2), last + 1)))
    lines.append("| λ, first → last generation | ≈ 0.5 → 0.3; std ≈ 0.21 in the last half | %.2f → %.2f; std %.2f in the last half |"
                 % (lam[1], lam[last], sd))
    final = [r for r in rows if r["selection"] == s and int(r["generation"]) == last]
    r, p, n = lambda_matings_correlation(rows, s, {last})
    mat = [float(x["matings_mean"]) for x in final]
    lines.append("| correlation of run-mean λ and matings, last generation | r = −0.68 (p = 0.0009) | r = %.2f (p = %.2g) over %d runs |"
                 % (r, p, n))
    low, median, high, meeting = single_generation_correlations(rows, s, last)
    lines.append("| the same in each of the last %d generations | — | r from %.2f to %.2f (median %.2f); r ≤ −0.4 with p < 0.05 in %d of them |"
                 % (min(10, last), low, high, median, meeting))
    windows = [w for w in (10, 20, 50) if w <= last]
    if windows:
        cells = ["last %d: r = %.2f (p = %.2g)" % ((w,) + lambda_matings_correlation(rows, s, set(range(last - w + 1, last + 1)))[:2])
                 for w in windows]
        lines.append("| the same with λ and matings averaged over the last generations | — | %s |" % "; ".join(cells))
    lines.append("| matings per agent, last generation, range over runs | 8.1 to 12.4 | %.1f to %.1f |" % (min(mat), max(mat)))

    fig5 = os.path.join(out, "analysis", "fig5_selection_policy.csv")
    if os.path.exists(fig5):
        f5 = [x for x in read_csv(fig5) if x["selection"] == s]
        g5 = max(int(x["generation"]) for x in f5)
        def thr(t, b, rr):
            for x in f5:
                if int(x["generation"]) == g5 and int(x["state_type"]) == t and int(x["battery_cm"]) == b and int(x["robot_cm"]) == rr:
                    return float(x["foraging_energy_mean"])
            return float("nan")
        lines.append("")
        lines.append("Selection policy, generation %d (mean energy up to which an agent forages, E_m):" % g5)
        lines.append("")
        lines.append("| state type | distances | paper E_m | ours E_m |")
        lines.append("|---|---|---|---|")
        for d, p in ((0, 337), (40, 400), (120, 490)):
            lines.append("| S2 battery + tail LED | both %d cm | %d | %.0f |" % (d, p, thr(2, d, d)))
        for d, p in ((0, 440), (40, 471), (120, 490)):
            lines.append("| S4 tail LED only | %d cm | %d | %.0f |" % (d, p, thr(4, 0, d)))
        for d in (0, 40, 80):
            lines.append("| S5 face only | %d cm | mating (low E_m) | %.0f |" % (d, thr(5, 0, d)))
        for d in (0, 40, 120):
            lines.append("| S3 battery only | %d cm | foraging up to ≈ 495 | %.0f |" % (d, thr(3, d, 0)))

    fig6 = os.path.join(out, "analysis", "fig6_foraging_potential.csv")
    if os.path.exists(fig6):
        f6 = [x for x in read_csv(fig6) if x["selection"] == s]
        lines.append("")
        lines.append("| foraging potential Φ (Figure 6) | paper | ours |")
        lines.append("|---|---|---|")
        for g, paper in ((50, "max − min ≈ 0.07, max at ≈ −12°, 0 cm"), (400, "max − min ≈ 0.385, max at ≈ 0°, 0 cm; min at ±75°, 120 cm")):
            cells = [x for x in f6 if int(x["generation"]) == g]
            if not cells:
                continue
            hi = max(cells, key=lambda x: float(x["phi_mean"]))
            lo = min(cells, key=lambda x: float(x["phi_mean"]))
            lines.append("| generation %d | %s | max − min %.3f, max at %s°, %s cm; min at %s°, %s cm |"
                         % (g, paper, float(hi["phi_mean"]) - float(lo["phi_mean"]), hi["angle_deg"], hi["distance_cm"],
                            lo["angle_deg"], lo["distance_cm"]))
    fig7 = os.path.join(out, "analysis", "fig7_mating_potential.csv")
    if os.path.exists(fig7):
        f7 = [x for x in read_csv(fig7) if x["selection"] == s]
        g7 = max(int(x["generation"]) for x in f7)
        lines.append("")
        lines.append("| mating potential Φ, best run, generation %d (Figure 7) | paper | ours |" % g7)
        lines.append("|---|---|---|")
        for target, paper in (("face", "0.14 to 0.44; max at ≈ −10° (0 cm) to −32° (80 cm)"), ("tail_led", "−0.31 to 0.05")):
            cells = [x for x in f7 if int(x["generation"]) == g7 and x["target"] == target]
            if not cells:
                continue
            hi = max(cells, key=lambda x: float(x["phi_mean"]))
            lo = min(cells, key=lambda x: float(x["phi_mean"]))
            extra = ""
            if target == "face":
                best = {}
                for x in cells:
                    d = int(x["distance_cm"])
                    if d in (0, 80) and (d not in best or float(x["phi_mean"]) > float(best[d]["phi_mean"])):
                        best[d] = x
                extra = "; max at %s° (0 cm), %s° (80 cm)" % (best[0]["angle_deg"], best[80]["angle_deg"]) if 0 in best and 80 in best else ""
            lines.append("| %s visible | %s | %.2f to %.2f%s |" % (target.replace("_", " "), paper, float(lo["phi_mean"]),
                                                                 float(hi["phi_mean"]), extra))

    if len(sys.argv) == 3:
        t = json.load(open(os.path.join(sys.argv[2], "transfer_summary.json")))
        lines.append("")
        lines.append("| transfer test (Section 5, simulation) | paper | ours |")
        lines.append("|---|---|---|")
        w, wo = t["matings_with_shaping"], t["matings_without_shaping"]
        lines.append("| matings per lifetime with shaping | 6.3 ± 3.4 | %.1f ± %.1f (n = %d) |" % (w["mean"], w["std"], w["n"]))
        lines.append("| matings per lifetime without shaping | 2.1 ± 2.4 | %.1f ± %.1f (n = %d) |" % (wo["mean"], wo["std"], wo["n"]))
        for cr in ("CR1", "CR2"):
            a, b = t["batteries_with_shaping_" + cr], t["batteries_without_shaping_" + cr]
            lines.append("| batteries, %s, with / without shaping | about twice as many with | %.1f ± %.1f / %.1f ± %.1f |"
                         % (cr, a["mean"], a["std"], b["mean"], b["std"]))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
