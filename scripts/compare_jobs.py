#!/usr/bin/python3
"""Are two survival jobs the same model? Compares their headline quantities, generation by generation, against
the noise over runs: the check that a change of the numbers (another math backend, another compiler, a faster
sampler) left the model alone (docs/PERFORMANCE.md, docs/math.md).

Usage: compare_jobs.py [--generations 50,100,150] [--markdown] A_DIR B_DIR

For each selection scheme in both DIR/generations.csv, each quantity (reproductive matings, matings, batteries,
alpha, gamma, lambda, tau: the per-agent means of the CSV) and each G: per run the mean over generations G-9..G,
then the mean over runs and its standard error (std over runs / sqrt(runs)), as in screen_table.py. The two jobs'
runs diverge after a few generations whatever their seeds, so they are treated as independent samples:
z = (B - A) / sqrt(SE_A^2 + SE_B^2). Prints one row per comparison and a last line with how many lie within 1 and
2 standard errors; about 68 % and 95 % of them should, if the two jobs are the same model.
Standard library only (Debian's /usr/bin/python3).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screen_table  # noqa: E402  (read_rows, per_run_series, window_stats)
from one_line_parser import OneLineParser  # noqa: E402

QUANTITIES = [
    ("reproductive_matings_mean", "reproductive matings"),
    ("matings_mean", "matings"),
    ("batteries_mean", "batteries"),
    ("alpha_mean", "alpha"),
    ("gamma_mean", "gamma"),
    ("lambda_mean", "lambda"),
    ("tau_mean", "tau"),
]


def compare(a_rows, b_rows, generations):
    """[(selection, label, G, (mean_a, se_a), (mean_b, se_b), z)] for the schemes in both jobs."""
    schemes = sorted({r["selection"] for r in a_rows} & {r["selection"] for r in b_rows})
    out = []
    for selection in schemes:
        for key, label in QUANTITIES:
            a = screen_table.per_run_series(a_rows, selection, key)
            b = screen_table.per_run_series(b_rows, selection, key)
            for g in generations:
                ma, sa = screen_table.window_stats(a, g)
                mb, sb = screen_table.window_stats(b, g)
                if ma is None or mb is None:
                    continue
                spread = math.sqrt(sa * sa + sb * sb)
                z = (mb - ma) / spread if spread > 0 else (0.0 if mb == ma else math.inf)
                out.append((selection, label, g, (ma, sa), (mb, sb), z))
    return out


def summary(comparisons):
    """(count, within 1 SE, within 2 SE, the comparison with the largest |z|)"""
    within1 = sum(1 for c in comparisons if abs(c[5]) <= 1)
    within2 = sum(1 for c in comparisons if abs(c[5]) <= 2)
    largest = max(comparisons, key=lambda c: abs(c[5])) if comparisons else None
    return len(comparisons), within1, within2, largest


def main(argv):
    parser = OneLineParser(prog="compare_jobs.py", description="Are two survival jobs the same model?")
    parser.add_argument("--generations", default="50,100,150", help="the generations G to compare at")
    parser.add_argument("--markdown", action="store_true", help="a markdown table")
    parser.add_argument("dirs", nargs=2, metavar="DIR", help="two survival output folders")
    args = parser.parse_args(argv)
    try:
        generations = [int(g) for g in args.generations.split(",")]
    except ValueError:
        parser.error("--generations: expected comma-separated integers, got %r" % args.generations)
    markdown = args.markdown
    dirs = args.dirs
    rows = []
    for d in dirs:
        path = os.path.join(d, "generations.csv")
        if not os.path.isfile(path):
            print("compare_jobs.py: %s: no such file (expected a survival output folder)" % path, file=sys.stderr)
            return 2
        rows.append(screen_table.read_rows(path))
    comparisons = compare(rows[0], rows[1], generations)
    if not comparisons:
        print("compare_jobs.py: the two jobs share no selection scheme with those generations", file=sys.stderr)
        return 2
    a_name, b_name = (os.path.basename(os.path.normpath(d)) for d in dirs)
    if markdown:
        print("| scheme | quantity | G | %s | %s | z |" % (a_name, b_name))
        print("|---|---|---|---|---|---|")
    for selection, label, g, (ma, sa), (mb, sb), z in comparisons:
        if markdown:
            print("| %s | %s | %d | %.4g ± %.2g | %.4g ± %.2g | %+.2f |" % (selection, label, g, ma, sa, mb, sb, z))
        else:
            print("%-12s %-21s %4d  %10.4g ± %-8.2g %10.4g ± %-8.2g z %+.2f"
                  % (selection, label, g, ma, sa, mb, sb, z))
    n, within1, within2, largest = summary(comparisons)
    print("%d comparisons: %d within 1 standard error, %d within 2; the largest |z| %.2f (%s %s at %d)"
          % (n, within1, within2, abs(largest[5]), largest[0], largest[1], largest[2]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
