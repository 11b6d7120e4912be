#!/usr/bin/python3
"""The screening table of the reproduction study (docs/RESULTS.md, "Screening"): one row per variant and
selection scheme, from `survival` output folders.

Usage: screen_table.py [--generations 50,100,150] [--markdown | --compact BASE] NAME=DIR [NAME=DIR ...]

For each DIR/generations.csv and each selection scheme in it:
  sustainable   the first generation at which the mean over runs of the agents' mean reproductive matings
                reaches 0.5 (Section 4.1's threshold), and "sustained": the first from which its 5-generation
                moving mean never falls below 0.5 again;
  at each G     reproductive matings, matings and batteries per agent: per run the mean over generations
                G-9..G, then the mean over runs +- its standard error (std over runs / sqrt(runs));
  tau           the median over runs of the per-run mean of tau_median over generations G-9..G, at the last G;
  D             the distance to Figure 4 of the calibration rule (docs/RESULTS.md): over both schemes,
                |sustainable - 5 (embodied) or 10 (centralized)| / target + |repro_100 - 7| / 7
                + |batteries_100 - 42| / 42 + |batteries_150 - 42| / 42 (a scheme never sustainable counts its last
                generation); given on each row of a variant that has both schemes, 100 and 150 among the G;
  bounds        when DIR/bounds/bounds_summary.json exists (the bounds program on the variant's config): the
                oracle forager's captures and the oracle mater's matings per lifetime.
  --compact BASE  instead: one markdown row per variant (both schemes side by side, as in docs/RESULTS.md), sorted
                by D, with the calibration rule's candidate test against the variant named BASE: a candidate moves
                reproductive matings or batteries at generation 100 towards Figure 4's target (7 and 42) by more
                than 2 standard errors of the difference in at least one scheme, and none away by more than 2.
Standard library only (Debian's /usr/bin/python3).
"""
import csv
import json
import math
import os
import statistics
import sys
from collections import defaultdict


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def per_run_series(rows, selection, key):
    """{run: {generation: value}}"""
    out = defaultdict(dict)
    for r in rows:
        if r["selection"] == selection:
            out[int(r["run"])][int(r["generation"])] = float(r[key])
    return out


def mean_over_runs(series):
    gens = sorted(set().union(*[set(s) for s in series.values()]))
    return {g: statistics.fmean([s[g] for s in series.values() if g in s]) for g in gens}


def first_at_least(curve, threshold):
    for g in sorted(curve):
        if curve[g] >= threshold:
            return g
    return None


def sustained_from(curve, threshold, window=5):
    gens = sorted(curve)
    moving = {}
    for i, g in enumerate(gens):
        part = [curve[h] for h in gens[i:i + window]]
        if len(part) == window:
            moving[g] = statistics.fmean(part)
    result = None
    for g in sorted(moving, reverse=True):
        if moving[g] >= threshold:
            result = g
        else:
            break
    return result


def window_stats(series, g, width=10):
    """Mean over runs of each run's mean over generations g-width+1..g, and its standard error."""
    per_run = []
    for s in series.values():
        vals = [s[h] for h in range(g - width + 1, g + 1) if h in s]
        if vals:
            per_run.append(statistics.fmean(vals))
    if not per_run:
        return None, None
    m = statistics.fmean(per_run)
    se = statistics.stdev(per_run) / math.sqrt(len(per_run)) if len(per_run) > 1 else float("nan")
    return m, se


def tau_median(series, g, width=10):
    per_run = []
    for s in series.values():
        vals = [s[h] for h in range(g - width + 1, g + 1) if h in s]
        if vals:
            per_run.append(statistics.fmean(vals))
    return statistics.median(per_run) if per_run else None


def fmt(m, se, digits=2):
    if m is None:
        return "-"
    if se is None or math.isnan(se):
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ± {se:.{digits}f}"


FIGURE4_AT_100 = {"repro": 7.0, "batteries": 42.0}
SCHEME_LABELS = {"embodied": "EE", "centralized": "C"}


def rule_moves(base, variant):
    """The calibration rule's test of one variant against the base (docs/RESULTS.md). Both arguments map
    (scheme, quantity) -> (mean, standard error) for quantity "repro" and "batteries" at generation 100. Returns
    (is_candidate, moves), moves listing each change beyond 2 standard errors of the difference as
    (scheme, quantity, z), z > 0 towards the target, < 0 away from it."""
    moves = []
    for key, (m, se) in sorted(variant.items()):
        if key not in base:
            continue
        bm, bse = base[key]
        spread = math.sqrt(se * se + bse * bse)
        if spread == 0 or math.isnan(spread):
            continue
        z = abs(m - bm) / spread
        if z <= 2:
            continue
        target = FIGURE4_AT_100[key[1]]
        towards = abs(m - target) < abs(bm - target)
        moves.append((key[0], key[1], z if towards else -z))
    candidate = any(z > 0 for _, _, z in moves) and not any(z < 0 for _, _, z in moves)
    return candidate, moves


def compact_table(summaries, base_name):
    """One markdown row per variant (see --compact). `summaries`: {variant: {"D": text, "schemes": {scheme:
    {"sustainable": text, "tau": text, "repro 100", "batteries 100", "batteries 150": (mean, se)}}}}, as main()
    computes them; the rule's test uses the unrounded means and standard errors."""
    if base_name not in summaries:
        sys.exit(f"screen_table.py: --compact {base_name}: no variant of that name")

    def at100(schemes):
        return {(scheme, quantity): numbers[f"{quantity} 100"] for scheme, numbers in schemes.items()
                for quantity in ("repro", "batteries") if None not in numbers[f"{quantity} 100"]}

    base = at100(summaries[base_name]["schemes"])
    table = []
    for name, summary in summaries.items():
        schemes = summary["schemes"]
        if set(schemes) != {"embodied", "centralized"}:
            continue
        candidate, moves = rule_moves(base, at100(schemes))
        ee, c = schemes["embodied"], schemes["centralized"]

        def pair(key, digits=2):
            if key in ("sustainable", "tau"):
                return f"{ee[key]} / {c[key]}"
            return f"{fmt(*ee[key], digits=digits)} / {fmt(*c[key], digits=digits)}"
        moved = ", ".join(f"{SCHEME_LABELS[s]} {q} {z:+.1f}" for s, q, z in moves) or "-"
        d = summary["D"]
        table.append((float(d) if d != "-" else math.inf, name, [
            name, d, pair("sustainable"), pair("repro 100"), pair("batteries 100", 1), pair("batteries 150", 1),
            pair("tau"), moved, "yes" if candidate else "no"]))
    print("| variant | D | sustainable EE / C | repro. matings 100, EE / C | batteries 100, EE / C | "
          "batteries 150, EE / C | τ median, last G, EE / C | beyond 2 SE of " + base_name + " | candidate |")
    print("|" + "---|" * 9)
    for _, _, row in sorted(table, key=lambda t: (t[0], t[1])):
        print("| " + " | ".join(row) + " |")


def main(argv):
    generations = [50, 100, 150]
    markdown = False
    compact = None
    variants = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--generations":
            generations = [int(x) for x in argv[i + 1].split(",")]
            i += 2
            continue
        if a == "--markdown":
            markdown = True
            i += 1
            continue
        if a == "--compact":
            if i + 1 >= len(argv):
                sys.exit("screen_table.py: --compact needs the name of the base variant")
            compact = argv[i + 1]
            i += 2
            continue
        if "=" not in a:
            sys.exit(f"screen_table.py: expected NAME=DIR, got {a!r}")
        name, folder = a.split("=", 1)
        variants.append((name, folder))
        i += 1
    if not variants:
        sys.exit(__doc__)

    header = ["variant", "selection", "runs", "sustainable", "sustained"]
    for g in generations:
        header += [f"repro {g}", f"matings {g}", f"batteries {g}"]
    header += [f"tau median {generations[-1]}", "D", "oracle captures", "oracle matings"]
    if compact is not None and not {100, 150} <= set(generations):
        sys.exit("screen_table.py: --compact needs generations 100 and 150 among --generations")
    targets = {"embodied": 5.0, "centralized": 10.0}
    lines = []
    summaries = {}
    for name, folder in variants:
        try:
            rows = read_rows(f"{folder}/generations.csv")
        except OSError as e:
            sys.exit(f"screen_table.py: {folder}/generations.csv: {e.strerror}")
        terms = []
        variant_lines = []
        schemes = {}
        for selection in sorted({r["selection"] for r in rows}):
            repro = per_run_series(rows, selection, "reproductive_matings_mean")
            matings = per_run_series(rows, selection, "matings_mean")
            batteries = per_run_series(rows, selection, "batteries_mean")
            tau = per_run_series(rows, selection, "tau_median")
            curve = mean_over_runs(repro)
            line = [name, selection, str(len(repro)), str(first_at_least(curve, 0.5) or "-"),
                    str(sustained_from(curve, 0.5) or "-")]
            for g in generations:
                line += [fmt(*window_stats(repro, g)), fmt(*window_stats(matings, g)),
                         fmt(*window_stats(batteries, g), digits=1)]
            t = tau_median(tau, generations[-1])
            line += ["-" if t is None else f"{t:.4f}"]
            variant_lines.append(line)
            schemes[selection] = {"sustainable": line[3], "tau": line[-1]}
            schemes[selection].update({f"{label} {g}": window_stats(series, g) for g in generations
                                       for label, series in (("repro", repro), ("batteries", batteries))})
            if selection in targets and 100 in generations and 150 in generations:
                sustainable = first_at_least(curve, 0.5) or max(curve)
                r100 = window_stats(repro, 100)[0]
                b100 = window_stats(batteries, 100)[0]
                b150 = window_stats(batteries, 150)[0]
                if None not in (r100, b100, b150):
                    target = targets[selection]
                    terms.append(abs(sustainable - target) / target + abs(r100 - 7.0) / 7.0 +
                                 abs(b100 - 42.0) / 42.0 + abs(b150 - 42.0) / 42.0)
        d = f"{sum(terms):.2f}" if len(terms) == 2 else "-"
        oracle = ["-", "-"]
        bounds_file = os.path.join(folder, "bounds", "bounds_summary.json")
        if os.path.exists(bounds_file):
            with open(bounds_file) as f:
                for c in json.load(f)["controllers"]:
                    if c["controller"] == "oracle_forager":
                        oracle[0] = f"{c['captures_per_lifetime']:.1f}"
                    if c["controller"] == "oracle_mater":
                        oracle[1] = f"{c['matings_per_lifetime']:.1f}"
        for line in variant_lines:
            lines.append(line + [d] + oracle)
        summaries[name] = {"D": d, "schemes": schemes}
    if compact is not None:
        compact_table(summaries, compact)
    elif markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for line in lines:
            print("| " + " | ".join(line) + " |")
    else:
        w = csv.writer(sys.stdout)
        w.writerow(header)
        w.writerows(lines)


if __name__ == "__main__":
    main(sys.argv[1:])
