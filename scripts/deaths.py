#!/usr/bin/python3
"""Who dies: the agents that run out of energy before the end of their lifetime, from a survival output folder's
saved populations (docs/RESULTS.md, "Who dies, and what it costs").

Usage: deaths.py [--generations 100,150,400] DIR

For each selection scheme and each generation G saved by every run (populations/SEL_runRRR_genGGGG.json; a
generation saved by only some runs is left out), over all agents of all runs:
  died                 the share of agents that did not survive their lifetime (Algorithm 1 lines 16-17), and its
                       standard error over runs (std of the per-run shares / sqrt(runs));
  died without a capture   the share that died having captured no battery at all;
  batteries            the mean captures per agent: all agents (Figure 4b's statistic), the survivors, the dead;
  Φ(not seen)          the mean of the foraging potential's not-seen parameter (the last gene of the segment
                       v_foraging: the state "not visible for more than three time steps", Section 3.3) of the
                       survivors and of the dead.
Then the same agents by their evolved temperature τ: greedy (τ below learning.greedy_threshold of DIR/config.json,
0.001 when absent; Section 3.5), [threshold, 0.01), [0.01, 0.03), >= 0.03: each class's share of the agents, the
share of it that died, its batteries and reproductive matings per agent.
Standard library only (Debian's /usr/bin/python3).
"""
import collections
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from one_line_parser import OneLineParser  # noqa: E402

TAU_CLASSES = ["greedy", "[threshold, 0.01)", "[0.01, 0.03)", ">= 0.03"]


def tau_class(tau, threshold):
    if tau < threshold:
        return TAU_CLASSES[0]
    if tau < 0.01:
        return TAU_CLASSES[1]
    return TAU_CLASSES[2] if tau < 0.03 else TAU_CLASSES[3]


def greedy_threshold(folder):
    """learning.greedy_threshold of the folder's config.json, or the paper's 0.001 when it has none."""
    path = os.path.join(folder, "config.json")
    if not os.path.isfile(path):
        return 0.001
    with open(path) as f:
        return float(json.load(f).get("learning", {}).get("greedy_threshold", 0.001))


def saved_populations(folder):
    """{(selection, generation): {run: [agent, ...]}} for the generations that every run of the scheme saved."""
    pops = os.path.join(folder, "populations")
    found = collections.defaultdict(dict)
    runs = collections.defaultdict(set)
    for name in sorted(os.listdir(pops)):
        if not name.endswith(".json") or "_run" not in name or "_gen" not in name:
            continue
        with open(os.path.join(pops, name)) as f:
            population = json.load(f)
        selection, run, generation = population["selection"], int(population["run"]), int(population["generation"])
        segments = {s["name"]: s for s in population["segments"]}
        tau = segments["tau"]["offset"]
        v = segments.get("v_foraging")
        not_seen = v["offset"] + v["size"] - 1 if v else None
        agents = [dict(a, tau=a["genotype"][tau], not_seen=a["genotype"][not_seen] if v else math.nan)
                  for a in population["agents"]]
        found[(selection, generation)][run] = agents
        runs[selection].add(run)
    return {k: v for k, v in found.items() if set(v) == runs[k[0]]}


def mean(values):
    return sum(values) / len(values) if values else float("nan")


def died_share(agents):
    return mean([0.0 if a["survived"] else 1.0 for a in agents])


def summarize(by_run):
    """The first table's numbers for one scheme and generation: a dict."""
    agents = [a for run in by_run.values() for a in run]
    dead = [a for a in agents if not a["survived"]]
    alive = [a for a in agents if a["survived"]]
    shares = [died_share(run) for run in by_run.values()]
    se = statistics.stdev(shares) / math.sqrt(len(shares)) if len(shares) > 1 else float("nan")
    return {"runs": len(by_run), "agents": len(agents), "died": len(dead) / len(agents), "died_se": se,
            "died_no_capture": sum(1 for a in dead if a["batteries"] == 0) / len(agents),
            "batteries": mean([a["batteries"] for a in agents]), "batteries_alive": mean([a["batteries"] for a in alive]),
            "batteries_dead": mean([a["batteries"] for a in dead]),
            "not_seen_alive": mean([a["not_seen"] for a in alive]), "not_seen_dead": mean([a["not_seen"] for a in dead])}


def by_tau(by_run, threshold):
    """{class: (share of agents, died, batteries, reproductive matings)} for one scheme and generation."""
    agents = [a for run in by_run.values() for a in run]
    groups = collections.defaultdict(list)
    for a in agents:
        groups[tau_class(a["tau"], threshold)].append(a)
    return {c: (len(g) / len(agents), died_share(g),
                mean([a["batteries"] for a in g]), mean([a["reproductive_matings"] for a in g]))
            for c, g in groups.items()}


def main(argv):
    parser = OneLineParser(prog="deaths.py", description="Who dies, from a survival output folder's populations.")
    parser.add_argument("--generations", default="100,150,400", help="the saved generations to report")
    parser.add_argument("dir", metavar="DIR", help="a survival output folder")
    args = parser.parse_args(argv)
    try:
        wanted = [int(g) for g in args.generations.split(",")]
    except ValueError:
        parser.error("--generations: expected comma-separated integers, got %r" % args.generations)
    if not os.path.isdir(os.path.join(args.dir, "populations")):
        print("deaths.py: %s: no populations folder (expected a survival output folder)" % args.dir, file=sys.stderr)
        return 2
    saved = saved_populations(args.dir)
    keys = sorted(k for k in saved if k[1] in wanted)
    if not keys:
        print("deaths.py: %s: no generation of %s saved by every run" % (args.dir, args.generations), file=sys.stderr)
        return 2
    threshold = greedy_threshold(args.dir)
    print("| scheme | generation | runs × agents | died | died without a capture | batteries: all | survivors | dead "
          "| Φ(not seen): survivors | dead |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for selection, g in keys:
        s = summarize(saved[(selection, g)])
        print("| %s | %d | %d × %d | %.3f ± %.3f | %.3f | %.1f | %.1f | %.1f | %.3f | %.3f |" % (
            selection, g, s["runs"], s["agents"] // s["runs"], s["died"], s["died_se"], s["died_no_capture"],
            s["batteries"], s["batteries_alive"], s["batteries_dead"], s["not_seen_alive"], s["not_seen_dead"]))
    print()
    print("| scheme | generation | τ (greedy: below %g) | share of agents | died | batteries | reproductive matings |"
          % threshold)
    print("|---|---|---|---|---|---|---|")
    for selection, g in keys:
        classes = by_tau(saved[(selection, g)], threshold)
        for c in TAU_CLASSES:
            if c in classes:
                share, died, batteries, repro = classes[c]
                print("| %s | %d | %s | %.2f | %.3f | %.1f | %.2f |" % (selection, g, c, share, died, batteries, repro))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
