#!/usr/bin/env python3
"""The learning curves of scripts/sensitivity.sh --curves as one markdown table.

Usage: curves_table.py NAME=DIR [NAME=DIR ...]
  DIR/curves/learning_curve.csv is a learning_curves output (captures and matings per robot and per bin of steps
  of control, and the fraction of test lifetimes still alive). Per variant: captures and matings per lifetime
  (the bins' rates weighted by the alive fraction), the capture rate per 100 steps in the first, the fourth and
  the last bin, and the alive fraction at the end.
Standard library only (Debian's python3).
"""
import csv
import sys


def summarize(path):
    rows = list(csv.DictReader(open(path, newline="")))
    if not rows:
        raise SystemExit(f"curves_table.py: {path}: expected a learning_curve.csv with rows")
    per_100 = lambda r: float(r["captures_per_bin"]) * 100.0 / (float(r["bin_end"]) - float(r["bin_start"]))
    captures = sum(float(r["captures_per_bin"]) * float(r["alive_fraction"]) for r in rows)
    matings = sum(float(r["matings_per_bin"]) * float(r["alive_fraction"]) for r in rows)
    fourth = rows[min(3, len(rows) - 1)]
    return captures, matings, per_100(rows[0]), per_100(fourth), per_100(rows[-1]), float(rows[-1]["alive_fraction"])


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    print("| variant | captures per lifetime | matings per lifetime | captures per 100 steps: first bin | fourth bin "
          "| last bin | alive at the end |")
    print("|---|---|---|---|---|---|---|")
    for arg in argv:
        if "=" not in arg:
            raise SystemExit(f"curves_table.py: expected NAME=DIR, got '{arg}'")
        name, folder = arg.split("=", 1)
        c, m, first, fourth, last, alive = summarize(f"{folder}/curves/learning_curve.csv")
        print(f"| {name} | {c:.1f} | {m:.1f} | {first:.2f} | {fourth:.2f} | {last:.2f} | {alive:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
