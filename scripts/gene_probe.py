#!/usr/bin/python3
"""How would these genotypes learn if some of their genes were otherwise? Runs learning_curves on saved
populations as they are and with genes changed in every agent, and prints one markdown table of the means over the
populations (docs/RESULTS.md, "Who dies, and what it costs").

Usage: gene_probe.py --out DIR [--trials N] [--seed S] [--threads T] [--learning-curves BIN] [--config FILE]
                     [--correlate SEGMENT] [--variant 'NAME=EDITS' ...] POPULATION [POPULATION ...]

EDITS are edit_population.py's --set SEGMENT=VALUE and --shift SEGMENT=DELTA, e.g. --variant 'greedy=--set tau=0'
or --variant 'lifted=--set tau=0 --shift v_foraging=0.3 --shift v_mating=0.3'. The variant "as evolved" (no edit)
always comes first. For each variant and population: the edited population is written to
DIR/NAME/popK/population.json and `learning_curves --population it --trials N --seed S --threads T --out
DIR/NAME/popK/curves` runs it (BIN: default build/examples/learning_curves; --config: the reading to test under,
passed on; the outputs do not depend on T). Per variant the table gives the mean over the populations ± its
standard error (std / sqrt(populations)) of what curves_table.py reports for one: captures and matings per
lifetime, the capture rate per 100 steps in the first and the last bin, and the share of test lifetimes alive at
the end. With --correlate SEGMENT (a one-gene segment: alpha, gamma, lambda or tau), one more column: Pearson's r
over the populations, with its two-sided p, of each population's mean of that gene as evolved (before any edit)
against its matings per lifetime under the variant (Figure 9's statistic on fixed genotypes). DIR must be new or
empty.
Standard library only (Debian's /usr/bin/python3).
"""
import json
import math
import os
import shlex
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_with_paper  # noqa: E402  (pearson, pearson_p_value)
import curves_table  # noqa: E402  (summarize)
import edit_population  # noqa: E402  (edit, parse_edits, one_line, write_whole)
from one_line_parser import OneLineParser  # noqa: E402

AS_EVOLVED = "as evolved"


def parse_variant(parser, text):
    """(name, sets, shifts) from 'NAME=--set SEG=V --shift SEG=D ...'."""
    name, sep, rest = text.partition("=")
    tokens = shlex.split(rest)
    if not sep or not name or name == AS_EVOLVED or "/" in name or len(tokens) % 2:
        parser.error("--variant: expected 'NAME=--set SEGMENT=VALUE ...' with a new name, got %r" % text)
    sets, shifts = [], []
    for flag, item in zip(tokens[::2], tokens[1::2]):
        if flag not in ("--set", "--shift"):
            parser.error("--variant %s: expected --set or --shift, got %r" % (name, flag))
        (sets if flag == "--set" else shifts).extend(edit_population.parse_edits(parser, [item], flag))
    return name, sets, shifts


def gene_mean(population, segment):
    """The mean over a population's agents of a one-gene segment; KeyError naming a missing or longer one."""
    layout = {s["name"]: (s["offset"], s["size"]) for s in population["segments"]}
    if segment not in layout or layout[segment][1] != 1:
        raise KeyError("--correlate: expected a one-gene segment of the population's layout (%s), got %r"
                       % (", ".join(n for n, (_, size) in layout.items() if size == 1), segment))
    offset = layout[segment][0]
    return statistics.fmean(a["genotype"][offset] for a in population["agents"])


def mean_se(values):
    m = statistics.fmean(values)
    return m, statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")


def main(argv):
    parser = OneLineParser(prog="gene_probe.py", description="learning_curves on populations with genes changed.")
    parser.add_argument("--out", required=True, help="a new or empty folder")
    parser.add_argument("--trials", type=int, default=100, help="test lifetimes per population and variant")
    parser.add_argument("--seed", type=int, default=1, help="learning_curves' master seed")
    parser.add_argument("--threads", type=int, default=1, help="learning_curves' threads")
    parser.add_argument("--learning-curves", default="build/examples/learning_curves", help="the program")
    parser.add_argument("--config", help="a config file passed on to learning_curves")
    parser.add_argument("--variant", action="append", default=[], help="NAME=EDITS")
    parser.add_argument("--correlate", metavar="SEGMENT", help="a one-gene segment: r of its mean against matings")
    parser.add_argument("populations", nargs="+", metavar="POPULATION")
    args = parser.parse_args(argv)
    variants = [(AS_EVOLVED, [], [])] + [parse_variant(parser, v) for v in args.variant]
    if len({v[0] for v in variants}) != len(variants):
        parser.error("--variant: the names must differ")
    if os.path.isdir(args.out) and os.listdir(args.out):
        print("gene_probe.py: %s: not empty (expected a new or empty folder)" % args.out, file=sys.stderr)
        return 2
    path = None
    try:
        texts = []
        for path in args.populations:
            with open(path) as f:
                texts.append(f.read())
        # Every edit is made before any work, so a bad one stops the probe before it starts.
        edited = {(name, k): json.dumps(edit_population.edit(json.loads(text), sets, shifts))
                  for name, sets, shifts in variants for k, text in enumerate(texts)}
        genes = [gene_mean(json.loads(text), args.correlate) for text in texts] if args.correlate else None
    except OSError as e:
        print("gene_probe.py: %s: %s" % (path, e.strerror), file=sys.stderr)
        return 2
    except (ValueError, KeyError, TypeError) as e:
        print("gene_probe.py: %s" % edit_population.one_line(e), file=sys.stderr)
        return 2
    rows = []
    for name, _, _ in variants:
        results = []
        for k in range(len(texts)):
            folder = os.path.join(args.out, name.replace(" ", "_"), "pop%d" % k)
            os.makedirs(folder)
            population = os.path.join(folder, "population.json")
            edit_population.write_whole(population, edited[(name, k)])
            command = [args.learning_curves, "--population", population, "--trials", str(args.trials), "--seed",
                       str(args.seed), "--threads", str(args.threads), "--out", os.path.join(folder, "curves"),
                       "--quiet"]
            if args.config:
                command += ["--config", args.config]
            done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if done.returncode != 0:
                lines = done.stderr.strip().splitlines()
                print("gene_probe.py: %s failed: %s" % (args.learning_curves, lines[-1] if lines else done.returncode),
                      file=sys.stderr)
                return 1
            results.append(curves_table.summarize(os.path.join(folder, "curves", "learning_curve.csv")))
        cells = ["%.1f ± %.1f", "%.2f ± %.2f", "%.2f ± %.2f", "%.2f ± %.2f", "%.3f ± %.3f"]
        cells = [f % mean_se([r[i] for r in results]) for f, i in zip(cells, (0, 1, 2, 4, 5))]
        if genes:
            r = compare_with_paper.pearson(genes, [result[1] for result in results])
            p = compare_with_paper.pearson_p_value(r, len(genes))
            cells.append("%.2f (p = %.2g)" % (r, p) if math.isfinite(r) and math.isfinite(p) else "—")
        rows.append((name, cells))
    print("| genotypes (%d populations × %d lifetimes) | captures per lifetime | matings per lifetime "
          "| captures per 100 steps: first bin | last bin | alive at the end |" % (len(texts), args.trials)
          + (" r(mean %s as evolved, matings) |" % args.correlate if genes else ""))
    print("|---|---|---|---|---|---|" + ("---|" if genes else ""))
    for name, cells in rows:
        print("| %s | " % name + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
