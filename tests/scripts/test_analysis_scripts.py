#!/usr/bin/python3
"""Tests of the analysis scripts (scripts/screen_table.py, compare_with_paper.py, curves_table.py, compare_jobs.py,
time_budget.py, deaths.py, edit_population.py, gene_probe.py) on hand-made inputs with hand-computed answers. Run by ctest (tests/CMakeLists.txt) with Debian's /usr/bin/python3."""
import csv
import gzip
import json
import importlib.util
import io
import math
import os
import struct
import sys
import tempfile
from contextlib import redirect_stderr, redirect_stdout

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def load(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(root, "scripts", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


def close(a, b, tol=1e-9):
    return abs(a - b) <= tol


def rejected(main, args):
    """Whether main(args) ends with exit status 2 and one line on stderr (the rule for bad input); stdout is
    discarded."""
    err = io.StringIO()
    code = None
    with redirect_stderr(err), redirect_stdout(io.StringIO()):
        try:
            code = main(args)
        except SystemExit as e:
            code = e.code
    return code == 2 and len(err.getvalue().strip().splitlines()) == 1


screen = load("screen_table")
compare = load("compare_with_paper")
curves = load("curves_table")
jobs = load("compare_jobs")
budget = load("time_budget")
deaths = load("deaths")
edit_population = load("edit_population")
probe = load("gene_probe")

# Two runs of 12 generations: run 0 has reproductive matings 0.1 g, run 1 0.1 g + 0.2; batteries 2 g and 2 g + 4.
# The mean over runs of reproductive matings is 0.1 g + 0.1: first >= 0.5 at g = 4. Window 3..12 at G = 12:
# run 0 mean 0.1 * 7.5 = 0.75, run 1 0.95: mean 0.85, SE = stdev(0.75, 0.95) / sqrt(2) = 0.1.
header = ["run", "selection", "generation", "reproductive_matings_mean", "matings_mean", "batteries_mean", "tau_median"]
with tempfile.TemporaryDirectory() as d:
    with open(os.path.join(d, "generations.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for run in (0, 1):
            for g in range(1, 13):
                w.writerow([run, "embodied", g, 0.1 * g + 0.2 * run, 0.1 * g + 0.2 * run + 1, 2 * g + 4 * run,
                            0.01 * run])
    rows = screen.read_rows(os.path.join(d, "generations.csv"))
    repro = screen.per_run_series(rows, "embodied", "reproductive_matings_mean")
    curve = screen.mean_over_runs(repro)
    check(screen.first_at_least(curve, 0.5) == 4, "sustainable generation")
    m, se = screen.window_stats(repro, 12)
    check(close(m, 0.85) and close(se, 0.1), "window mean and standard error: %r %r" % (m, se))
    batteries = screen.per_run_series(rows, "embodied", "batteries_mean")
    m, se = screen.window_stats(batteries, 12)
    check(close(m, 2 * 7.5 + 2) and close(se, 2.0), "batteries window: %r %r" % (m, se))
    tau = screen.per_run_series(rows, "embodied", "tau_median")
    check(close(screen.tau_median(tau, 12), 0.005), "tau median over runs")
    out = io.StringIO()
    with redirect_stdout(out):
        screen.main(["--generations", "12", "--markdown", "x=" + d])
    check("| x | embodied | 2 | 4 |" in out.getvalue(), "the table's row: " + out.getvalue())

# The calibration rule's candidate test (rule_moves): the difference's standard error is sqrt(se_a² + se_b²).
# EE repro 3.0 ± 0.3 -> 4.1 ± 0.4: z = 1.1 / 0.5 = 2.2 towards 7, a candidate. 4.0 ± 0.4 (z = 2.0) is not beyond 2.
# C batteries 30 ± 1 -> 26 ± 1 (z = 4 / sqrt 2 = 2.83, away from 42) vetoes it. Overshooting the target is away:
# 6.5 ± 0.1 -> 8.5 ± 0.1 is 1.5 from 7 instead of 0.5, z = 2 / 0.1414 = 14.1.
base = {("embodied", "repro"): (3.0, 0.3), ("centralized", "batteries"): (30.0, 1.0)}
ok, moves = screen.rule_moves(base, {("embodied", "repro"): (4.1, 0.4), ("centralized", "batteries"): (30.5, 1.0)})
check(ok and len(moves) == 1 and moves[0][:2] == ("embodied", "repro") and close(moves[0][2], 2.2, 1e-9),
      "a move towards the target by 2.2 SE: %r" % (moves,))
ok, moves = screen.rule_moves(base, {("embodied", "repro"): (4.0, 0.4), ("centralized", "batteries"): (30.0, 1.0)})
check(not ok and moves == [], "exactly 2 SE is not beyond 2: %r" % (moves,))
ok, moves = screen.rule_moves(base, {("embodied", "repro"): (4.1, 0.4), ("centralized", "batteries"): (26.0, 1.0)})
check(not ok and any(q == "batteries" and close(z, -4 / math.sqrt(2)) for _, q, z in moves), "a veto: %r" % (moves,))
ok, moves = screen.rule_moves({("embodied", "repro"): (6.5, 0.1)}, {("embodied", "repro"): (8.5, 0.1)})
check(not ok and close(moves[0][2], -2 / math.sqrt(0.02)), "an overshoot moves away: %r" % (moves,))

# --compact: two variants of 2 runs x 150 generations. "base": reproductive matings 1 and 2 (mean 1.5, SE 0.5),
# batteries 20 and 22 (21 ± 1) in both schemes; "better": repro 5 and 6 (5.5 ± 0.5, z = 4 / sqrt 0.5 = 5.7
# towards 7), batteries as the base. Sustainable (mean >= 0.5) at generation 1 in both. D of the base: per scheme
# |1 - target| / target + |1.5 - 7| / 7 + 2 * |21 - 42| / 42: embodied 0.8 + 0.7857 + 1 = 2.5857, centralized
# 0.9 + 0.7857 + 1 = 2.6857, D = 5.27.
def variant_folder(d, name, repro):
    os.makedirs(os.path.join(d, name))
    with open(os.path.join(d, name, "generations.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for selection in ("centralized", "embodied"):
            for run in (0, 1):
                for g in range(1, 151):
                    w.writerow([run, selection, g, repro[run], repro[run] + 1, 20 + 2 * run, 0.0])
    return name + "=" + os.path.join(d, name)


with tempfile.TemporaryDirectory() as d:
    args = [variant_folder(d, "base", [1, 2]), variant_folder(d, "better", [5, 6])]
    out = io.StringIO()
    with redirect_stdout(out):
        screen.main(["--compact", "base"] + args)
    lines = out.getvalue().splitlines()
    check(len(lines) == 4 and lines[2].startswith("| better |") and lines[3].startswith("| base | 5.27 |"),
          "compact rows sorted by D: %r" % lines)
    check(lines[2].endswith("| yes |") and "EE repro +5.7" in lines[2] and "C repro +5.7" in lines[2],
          "the candidate and its moves: %r" % lines[2])
    check(lines[3].endswith("| - | no |") and "| 1 / 1 |" in lines[3] and "21.0 ± 1.0 / 21.0 ± 1.0" in lines[3],
          "the base row: %r" % lines[3])

# Figure 8's τ median over all agents of all runs, from saved populations: generation 10 saved by both runs
# (τ 0, 0.2, 0.1 and 0.4, 0.3, 0: sorted 0, 0, 0.1, 0.2, 0.3, 0.4, median (0.1 + 0.2) / 2 = 0.15), generation 20
# by one run only (left out: not a median over all runs); another scheme's file is not read.
def population(path, selection, run, generation, taus):
    with open(path, "w") as f:
        json.dump({"run": run, "selection": selection, "generation": generation,
                   "segments": [{"name": "alpha", "offset": 0, "size": 1}, {"name": "tau", "offset": 1, "size": 1}],
                   "agents": [{"genotype": [0.2, t]} for t in taus]}, f)


with tempfile.TemporaryDirectory() as d:
    os.makedirs(os.path.join(d, "populations"))
    population(os.path.join(d, "populations", "embodied_run000_gen0010.json"), "embodied", 0, 10, [0.0, 0.2, 0.1])
    population(os.path.join(d, "populations", "embodied_run001_gen0010.json"), "embodied", 1, 10, [0.4, 0.3, 0.0])
    population(os.path.join(d, "populations", "embodied_run000_gen0020.json"), "embodied", 0, 20, [0.0, 0.0, 0.0])
    population(os.path.join(d, "populations", "centralized_run000_gen0010.json"), "centralized", 0, 10, [9.0])
    medians = compare.all_agent_tau_medians(d, "embodied")
    check(set(medians) == {10} and close(medians[10], 0.15), "all-agent tau medians: %r" % medians)
    check(compare.all_agent_tau_medians(d, "centralized") == {10: 9.0}, "another scheme's populations")
    check(compare.all_agent_tau_medians(os.path.join(d, "none"), "embodied") == {}, "no populations folder")

# Pearson: r of a perfect line is 1; the p-value of r = -0.68 over 20 points is 0.00097 (the paper: 0.0009).
check(close(compare.pearson([1, 2, 3], [2, 4, 6]), 1.0), "pearson of a line")
check(close(compare.pearson_p_value(-0.68, 20), 0.000971, 2e-6), "p of r = -0.68, n = 20")
check(close(compare.pearson_p_value(0.0, 12), 1.0), "p of r = 0")
# I_x(1, 1) = x; I_x(a, 1) = x^a.
check(close(compare.incomplete_beta(1, 1, 0.3), 0.3), "I_0.3(1, 1)")
check(close(compare.incomplete_beta(3, 1, 0.5), 0.125), "I_0.5(3, 1)")

# Figure 9's correlation over runs, from generations.csv rows. Three runs, generations 1-3: λ is 0.1 and 0.2 in
# runs 0 and 1; run 2's is 0.3, 0.1, 0.5 (mean 0.3). Matings: (3, 2, 1) in generation 1, so r = -1 there;
# (1, 2, 3) in generation 2, so generations 1-2 average to (2, 2, 2), whose r is undefined; (2, 2, 5) in
# generation 3, so generations 1-3 average to (2, 2, 3) against λ (0.1, 0.2, 0.3): r = 0.1 / sqrt(0.02 · 2/3)
# = sqrt(3)/2, and with one degree of freedom t = r / sqrt(1 - r²) = sqrt(3), p = 1 - (2/π) atan(sqrt(3)) = 1/3.
# (Run 2's last λ alone, 0.5, would give r = 0.97.) The centralized row must not count.
fig9_rows = [{"selection": "embodied", "run": str(k), "generation": str(g), "lambda_mean": str(lam),
              "matings_mean": str(m)}
             for g, lams, mats in ((1, (0.1, 0.2, 0.3), (3, 2, 1)), (2, (0.1, 0.2, 0.1), (1, 2, 3)),
                                   (3, (0.1, 0.2, 0.5), (2, 2, 5)))
             for k, (lam, m) in enumerate(zip(lams, mats))]
fig9_rows.append({"selection": "centralized", "run": "0", "generation": "3", "lambda_mean": "9", "matings_mean": "-9"})
r, p, n = compare.lambda_matings_correlation(fig9_rows, "embodied", {1})
check(close(r, -1.0) and n == 3, "Figure 9 correlation, generation 1: %r" % ((r, p, n),))
r, p, n = compare.lambda_matings_correlation(fig9_rows, "embodied", {1, 2})
check(math.isnan(r), "Figure 9 correlation with no spread in matings: %r" % r)
points = compare.lambda_matings_points(fig9_rows, "embodied", {1, 2, 3})
check(len(points) == 3 and all(close(a, b) for point, want in zip(points, [(0.1, 2), (0.2, 2), (0.3, 3)])
                               for a, b in zip(point, want)), "Figure 9's points: %r" % points)
r, p, n = compare.lambda_matings_correlation(fig9_rows, "embodied", {1, 2, 3})
check(close(r, math.sqrt(3) / 2) and close(p, 1 / 3, 1e-9) and n == 3,
      "Figure 9 correlation over generations 1-3: %r" % ((r, p, n),))
# Each of generations 1-3 alone: r = -1 (p = 0, meets r <= -0.4 with p < 0.05); generation 2's λ 0.1, 0.2, 0.1
# against 1, 2, 3 has deviations (-1, 2, -1) / 30 and (-1, 0, 1), sxy = 0, so r = 0; generation 3's 0.97 (above):
# min -1, median 0, max 0.97, one meeting the target.
low, median, high, meeting = compare.single_generation_correlations(fig9_rows, "embodied", 3)
check(close(low, -1.0) and close(median, 0.0, 1e-12) and close(high, 0.9707253433941508, 1e-12) and meeting == 1,
      "Figure 9 single generations: %r" % ((low, median, high, meeting),))

# Three bins of 100, 100 and 50 steps: capture rates 1, 2, 3 per robot and bin, alive 1, 0.5, 0.5. Per lifetime:
# 1 + 2 * 0.5 + 3 * 0.5 = 3.5 captures; per 100 steps 1 in the first bin and 3 / 50 * 100 = 6 in the last, which
# is also the "fourth" when there are only three.
with tempfile.TemporaryDirectory() as d:
    os.makedirs(os.path.join(d, "curves"))
    with open(os.path.join(d, "curves", "learning_curve.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["bin_start", "bin_end", "captures_per_bin", "captures_se", "matings_per_bin", "matings_se",
                    "alive_fraction"])
        w.writerow([0, 100, 1, 0.1, 0.5, 0.1, 1])
        w.writerow([100, 200, 2, 0.1, 1, 0.1, 0.5])
        w.writerow([200, 250, 3, 0.1, 2, 0.1, 0.5])
    c, m, first, fourth, last, alive = curves.summarize(os.path.join(d, "curves", "learning_curve.csv"))
    check(close(c, 3.5) and close(m, 0.5 + 0.5 + 1.0), "captures and matings per lifetime: %r %r" % (c, m))
    check(close(first, 1.0) and close(fourth, 6.0) and close(last, 6.0) and close(alive, 0.5),
          "per-100-step rates: %r %r %r %r" % (first, fourth, last, alive))

# compare_jobs: job A has two runs with batteries 10 and 12 at every generation (mean 11, SE stdev / sqrt 2 = 1),
# job B 13 and 15 (mean 14, SE 1): z = 3 / sqrt(2) = 2.1213 at G = 10; alpha equal in both (z = 0). A scheme in
# only one job is left out.
def job_rows(batteries, alpha, extra_scheme=False):
    rows = []
    for run, value in enumerate(batteries):
        for g in range(1, 11):
            rows.append({"run": str(run), "selection": "embodied", "generation": str(g), "batteries_mean": str(value),
                         "alpha_mean": str(alpha), "reproductive_matings_mean": "1", "matings_mean": "2",
                         "gamma_mean": "0.9", "lambda_mean": "0.5", "tau_mean": "0.1"})
            if extra_scheme:
                rows.append(dict(rows[-1], selection="centralized"))
    return rows


found = jobs.compare(job_rows([10, 12], 0.2, extra_scheme=True), job_rows([13, 15], 0.2), [10])
by_label = {c[1]: c for c in found}
check(len(found) == 7 and {c[0] for c in found} == {"embodied"}, "one scheme, seven quantities: %r" % len(found))
check(close(by_label["batteries"][3][0], 11) and close(by_label["batteries"][3][1], 1)
      and close(by_label["batteries"][4][0], 14) and close(by_label["batteries"][5], 3 / math.sqrt(2)),
      "batteries comparison: %r" % (by_label["batteries"],))
check(by_label["alpha"][5] == 0.0, "equal quantities, z = 0")
n, within1, within2, largest = jobs.summary(found)
check((n, within1, within2) == (7, 6, 6) and largest[1] == "batteries", "summary: %r" % ((n, within1, within2),))

# Bad arguments end with one line on stderr and exit status 2.
for bad in (["only_one"], ["--generations", "x", "a", "b"], ["--bogus", "a", "b"]):
    check(rejected(jobs.main, bad), "compare_jobs.py, bad arguments %r" % bad)

# time_budget: a replay of 2 frames, 2 robots, 1 battery, written by hand in the layout of docs/OUTPUTS.md.
# Frame 0: robot 0 controlled, mating module, a tail LED and a battery in view, E 460; robot 1 controlled, foraging,
# captures, mates with robot 0 reproductively, E 300. Frame 1: robot 0 idle (left out); robot 1 foraging, E NaN.
# So 3 controlled steps, 1 in the mating module (share 1/3); 1 capture: 1/3 * 1200 = 400 per 1200, 1/2 * 1000 = 500
# per 1000 foraging steps; 1 mating and 1 reproductive: 400 per 1200; the mating step saw a tail LED only and a
# battery: shares 1; energies 460 and 300 (the NaN skipped): mean 380, 1/2 at E >= 450.
def robot_record(flags, energy, partner, sightings):
    record = bytearray(64)
    struct.pack_into("<fff f I BBBb B", record, 0, 1.0, 1.0, 0.0, energy, 0, flags, 0, 1, partner, sightings)
    return bytes(record)


def write_replay(path, frames, compress=False, steps=None, config=None, lifetimes=None):
    header = json.dumps({"format": "embevo-replay", "version": 1, "frames": len(frames), "robots": 2,
                         "batteries": 1, "frame_bytes": 4 + 8 + 2 * 64, "robot_bytes": 64,
                         "config": config or {"robot": {"ir_port": [0.1, -0.02]},
                                              "infrared": {"range": 1.0, "half_angle_deg": 30.0}},
                         "lifetimes": lifetimes or []}).encode()
    header += b" " * ((-(len(b"embevo-replay\n") + len(header) + 1)) % 4)
    steps = steps if steps is not None else range(len(frames))
    body = b"".join(struct.pack("<I", i) + struct.pack("<ff", 0.5, 0.5) + b"".join(f) for i, f in zip(steps, frames))
    data = b"embevo-replay\n" + header + b"\n" + body + bytes(1215 * 4)
    with open(path, "wb") as f:
        f.write(gzip.compress(data) if compress else data)


frames = [[robot_record(1 | 8, 460.0, -1, 2 | 1), robot_record(1 | 32 | 64, 300.0, 0, 1)],
          [robot_record(0, 0.0, -1, 0), robot_record(1, float("nan"), -1, 0)]]
with tempfile.TemporaryDirectory() as d:
    write_replay(os.path.join(d, "a.replay"), frames)
    write_replay(os.path.join(d, "a.replay.gz"), frames, compress=True)
    expected = {"controlled steps": 3, "mating share": 1 / 3, "captures / 1200": 400, "captures / 1000 foraging": 500,
                "matings / 1200": 400, "reproductive / 1200": 400, "tail only (mating)": 1.0,
                "battery in view (mating)": 1.0, "mean energy": 380.0, "E >= 450": 0.5}
    for name in ("a.replay", "a.replay.gz"):
        got = budget.budget(os.path.join(d, name))
        check(all(close(got[k], v, 1e-9) for k, v in expected.items()), "time budget of %s: %r" % (name, got))
    with open(os.path.join(d, "a.replay"), "rb") as f:
        whole = f.read()
    with open(os.path.join(d, "short.replay"), "wb") as f:
        f.write(whole[:len(whole) - 1215 * 4 - 10])
    with open(os.path.join(d, "other.txt"), "w") as f:
        f.write("hello\n")
    for bad in ("short.replay", "other.txt", "missing.replay"):
        check(rejected(budget.main, [os.path.join(d, bad)]), "bad replay %s" % bad)
    out = io.StringIO()
    with redirect_stdout(out):
        budget.main([os.path.join(d, "a.replay"), os.path.join(d, "a.replay.gz")])
    check("| mean of 2 | 6 | 0.333 ± 0.000 | 400.0 ± 0.0 |" in out.getvalue(), "the mean row: " + out.getvalue())

# time_budget --episodes: 5 frames of 2 robots (fields: lifetime, flags, partner, sightings). Robot 0 forages
# seeing a tail LED and a battery (frame 0), runs the mating module with an invitation (1) and mates with robot 1
# (2): an episode "tail LED only + battery" of 2 steps, 1 with the mating action, ended by a mating. It runs the
# mating module again (3; the camera saw nothing in frame 2) and forages (4): "no robot", 1 step, no mating.
# Robot 1 forages seeing a face (0) and mates in the mating module (1-2): "face", 2 steps, no mating action. A
# new agent (lifetime 2) then runs the mating module (3-4) up to the replay's end: left out. A sixth frame that
# jumps 10 steps holds a mating-module step of robot 0 that started before it: left out, though it ends in a
# mating (frame 6).
# Infrared (the header's config: port (0.1, -0.02), 1 m, 30 degrees): every robot stands at (1, 1) heading 0 except
# robot 1 in frame 3, at (1.5, 1) facing robot 0 (heading pi): the ports (1.1, 0.98) and (1.4, 1.02) are 0.30 m
# apart, 7.6 degrees off each heading: in mutual range, so the failed "no robot" episode counts as ever in range.
# With robot 1 heading 0 there instead (facing away: 180 degrees off its heading) it does not.
def record_of(lifetime, flags, partner, sightings, pose=(1.0, 1.0, 0.0)):
    record = bytearray(64)
    struct.pack_into("<fff f I BBBb B", record, 0, *pose, 400.0, lifetime, flags, 0, 1, partner, sightings)
    return bytes(record)


episode_frames = [
    [record_of(0, 1, -1, 2 | 1), record_of(1, 1, -1, 4)],
    [record_of(0, 1 | 8 | 16, -1, 2), record_of(1, 1 | 8, -1, 4)],
    [record_of(0, 1 | 8, 1, 0), record_of(1, 1 | 8, 0, 4)],
    [record_of(0, 1 | 8, -1, 0), record_of(2, 1 | 8, -1, 0, (1.5, 1.0, math.pi))],
    [record_of(0, 1, -1, 0), record_of(2, 1 | 8, -1, 0)],
    [record_of(0, 1 | 8, 1, 4), record_of(2, 1 | 8, 0, 4)],
]
with tempfile.TemporaryDirectory() as d:
    write_replay(os.path.join(d, "e.replay"), episode_frames, steps=[0, 1, 2, 3, 4, 14])
    got = budget.episodes(os.path.join(d, "e.replay"))
    want = {t: [0, 0, 0, 0, 0] for t in budget.START_TYPES}
    want["tail LED only + battery"] = [1, 1, 2, 1, 0]
    want["face"] = [1, 1, 2, 0, 0]
    want["no robot"] = [1, 0, 1, 0, 1]
    check(got == want, "episodes: %r" % got)
    away = [list(f) for f in episode_frames]
    away[3][1] = record_of(2, 1 | 8, -1, 0, (1.5, 1.0, 0.0))
    write_replay(os.path.join(d, "away.replay"), away, steps=[0, 1, 2, 3, 4, 14])
    want["no robot"] = [1, 0, 1, 0, 0]
    got = budget.episodes(os.path.join(d, "away.replay"))
    check(got == want, "episodes, robot 1 facing away: %r" % got)
    out = io.StringIO()
    with redirect_stdout(out):
        code = budget.main(["--episodes", os.path.join(d, "e.replay")])
    check(code == 0 and "| tail LED only + battery | 1 | 1.000 | 2.0 | 2.0 | 0.500 | - |" in out.getvalue()
          and "| no robot | 1 | 0.000 | 1.0 | - | 0.000 | 1.000 |" in out.getvalue(),
          "the episodes table: " + out.getvalue())
    check(rejected(budget.main, ["--episodes"]) and rejected(budget.main, ["--deaths", "--episodes"]),
          "--episodes or --deaths without a replay")

# time_budget --deaths: 4 frames of 2 robots, a 2.5 m arena, body radius 0.11 m (a wall within 0.12 m), greedy
# below 0.001. Robot 0 (lifetime 0, tau 0: greedy) forages at (0.115, 1) against the left wall, never moves, sees
# nothing in the not-seen state 0x82 driving straight (action 2, (250, 250)), and dies in frame 3: 4 steps, no
# capture, 4 foraging, 4 with no battery, 4 not seen, all 4 straight, none turning in place, 4 against the wall, 3
# blocked (frames 1-3; frame 0 has no previous pose). Robot 1 (lifetime 1, tau 0.5) forages at (1, 1) and
# captures seeing a battery (frame 0), waits with the mating action (1: not blocked), runs mating action 3 without
# moving (2: blocked), forages 5 cm further on in the not-seen state turning in place (action 4, (-167, 167))
# and seeing nothing (3): 4 steps, 1 capture (25 per 100), 2 foraging, 1 with no battery, 1 not seen, turning in
# place, none at a wall, 1 blocked.
def fate_record(lifetime, flags, pose, action=0, sightings=0, state=0):
    record = bytearray(64)
    struct.pack_into("<fff f I BBBb BB", record, 0, *pose, 300.0, lifetime, flags, action, 1, -1, sightings, state)
    return bytes(record)


wall, middle = (0.115, 1.0, 0.0), (1.0, 1.0, 0.0)
fate_frames = [
    [fate_record(0, 1, wall, 2, 0, 0x82), fate_record(1, 1 | 32, middle, 2, 1, 0)],
    [fate_record(0, 1, wall, 2, 0, 0x82), fate_record(1, 1 | 8, middle, 0, 0, 1)],
    [fate_record(0, 1, wall, 2, 0, 0x82), fate_record(1, 1 | 8, middle, 3, 0, 1)],
    [fate_record(0, 1 | 128, wall, 2, 0, 0x82), fate_record(1, 1, (1.05, 1.0, 0.0), 4, 0, 0x82)],
]
fate_config = {"arena": {"width": 2.5, "height": 2.5}, "robot": {"body_radius": 0.11},
               "learning": {"greedy_threshold": 0.001},
               "task": {"foraging_action_%d" % k: a for k, a in enumerate([[167, -167], [250, 167], [250, 250],
                                                                            [167, 250], [-167, 167]])}}
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "f.replay")
    write_replay(path, fate_frames, config=fate_config, lifetimes=[{"tau": 0.0}, {"tau": 0.5}])
    got = budget.fates(path)
    check(got == {"died": [1, 1, 4, 0, 4, 4, 4, 4, 0, 4, 3], "did not die": [1, 0, 4, 1, 2, 1, 1, 0, 1, 0, 1]},
          "fates: %r" % got)
    out = io.StringIO()
    with redirect_stdout(out):
        code = budget.main(["--deaths", path])
    check(code == 0
          and "| died | 1 | 1.000 | 4 | 0.00 | 1.000 | 1.000 | 1.000 | 1.000 | 0.000 | 1.000 | 0.750 |" in out.getvalue()
          and "| did not die | 1 | 0.000 | 4 | 25.00 | 0.500 | 0.500 | 0.500 | 0.000 | 1.000 | 0.000 | 0.250 |"
          in out.getvalue(),
          "the deaths table: " + out.getvalue())

# deaths.py: generation 100 of two runs. Run 0: a greedy survivor (tau 0, 30 batteries, 4 reproductive matings)
# and an agent that died without a capture (tau 0.02, 0, 1). Run 1: a greedy agent that died (tau 0, 3 batteries,
# 0), survivors with tau 0.05 (40, 6) and tau 0.005 (20, 2). Died 2 of 5 = 0.4; per run 1/2 and 1/3, SE
# stdev(0.5, 0.3333) / sqrt 2 = 0.0833; without a capture 1/5; batteries 93 / 5 = 18.6, survivors 90 / 3 = 30,
# dead 1.5. The foraging potential's not-seen gene (v_foraging's last): survivors -0.1, -0.2, 0 (mean -0.1), the
# dead -0.6, -0.2 (-0.4). Greedy: 2 of 5, half died, batteries 16.5, reproductive matings 2. Generation 150, saved
# by run 0 only, is left out.
def agent(tau, survived, batteries, repro, not_seen=0.0):
    return {"genotype": [0.3, 0.1, not_seen, tau], "survived": survived, "batteries": batteries,
            "reproductive_matings": repro}


def saved(folder, run, generation, agents):
    with open(os.path.join(folder, "populations", "embodied_run%03d_gen%04d.json" % (run, generation)), "w") as f:
        json.dump({"run": run, "selection": "embodied", "generation": generation, "agents": agents,
                   "segments": [{"name": "alpha", "offset": 0, "size": 1}, {"name": "v_foraging", "offset": 1, "size": 2},
                                {"name": "tau", "offset": 3, "size": 1}]}, f)


with tempfile.TemporaryDirectory() as d:
    os.makedirs(os.path.join(d, "populations"))
    saved(d, 0, 100, [agent(0.0, True, 30, 4, -0.1), agent(0.02, False, 0, 1, -0.6)])
    saved(d, 1, 100, [agent(0.0, False, 3, 0, -0.2), agent(0.05, True, 40, 6, -0.2), agent(0.005, True, 20, 2, 0.0)])
    saved(d, 0, 150, [agent(0.0, True, 1, 1)])
    found = deaths.saved_populations(d)
    check(set(found) == {("embodied", 100)}, "generations saved by every run: %r" % set(found))
    s = deaths.summarize(found[("embodied", 100)])
    check(s["agents"] == 5 and close(s["died"], 0.4) and close(s["died_se"], 0.0833333333, 1e-9)
          and close(s["died_no_capture"], 0.2) and close(s["batteries"], 18.6) and close(s["batteries_alive"], 30)
          and close(s["batteries_dead"], 1.5) and close(s["not_seen_alive"], -0.1) and close(s["not_seen_dead"], -0.4),
          "deaths summary: %r" % s)
    classes = deaths.by_tau(found[("embodied", 100)], 0.001)
    check(classes["greedy"] == (0.4, 0.5, 16.5, 2.0) and classes["[threshold, 0.01)"] == (0.2, 0.0, 20.0, 2.0)
          and classes["[0.01, 0.03)"] == (0.2, 1.0, 0.0, 1.0) and classes[">= 0.03"] == (0.2, 0.0, 40.0, 6.0),
          "deaths by tau: %r" % classes)
    out = io.StringIO()
    with redirect_stdout(out):
        code = deaths.main([d])
    check(code == 0 and "| embodied | 100 | 2 × 2 | 0.400 ± 0.083 | 0.200 | 18.6 | 30.0 | 1.5 | -0.100 | -0.400 |" in out.getvalue(),
          "the deaths table: " + out.getvalue())
    for bad in ([os.path.join(d, "none")], ["--generations", "7", d], ["--generations", "x", d]):
        check(rejected(deaths.main, bad), "deaths.py %r" % bad)

# edit_population.py: --set tau=0 and --shift v=0.5 on a layout (v: 2 genes, tau: 1); the sets come first, so
# --set v=1 --shift v=0.5 gives 1.5. Unknown segment, a malformed edit and an existing OUT end with one line.
with tempfile.TemporaryDirectory() as d:
    source = os.path.join(d, "in.json")
    with open(source, "w") as f:
        json.dump({"run": 0, "segments": [{"name": "v", "offset": 0, "size": 2}, {"name": "tau", "offset": 2, "size": 1}],
                   "agents": [{"genotype": [0.1, -0.2, 0.3], "batteries": 5}, {"genotype": [0.0, 0.0, 0.7]}]}, f)
    target = os.path.join(d, "out.json")
    check(edit_population.main([source, target, "--set", "tau=0", "--shift", "v=0.5"]) == 0, "edit runs")
    with open(target) as f:
        edited = json.load(f)
    check([a["genotype"] for a in edited["agents"]] == [[0.6, 0.3, 0.0], [0.5, 0.5, 0.0]]
          and edited["agents"][0]["batteries"] == 5 and edited["run"] == 0, "edited genotypes: %r" % edited)
    check(edit_population.main([source, os.path.join(d, "o2.json"), "--set", "v=1", "--shift", "v=0.5"]) == 0
          and json.load(open(os.path.join(d, "o2.json")))["agents"][1]["genotype"] == [1.5, 1.5, 0.7],
          "sets before shifts")
    # v[1] is v's second gene alone, tau[0] tau's only one.
    check(edit_population.main([source, os.path.join(d, "o6.json"), "--set", "v[1]=2", "--shift", "tau[0]=0.1"]) == 0
          and all(close(a, b) for got, want in zip([x["genotype"] for x in json.load(open(os.path.join(d, "o6.json")))["agents"]],
                                                 [[0.1, 2, 0.4], [0.0, 2, 0.8]]) for a, b in zip(got, want)),
          "one gene by index")
    for bad in ([source, os.path.join(d, "o3.json"), "--set", "taux=0"], [source, target, "--set", "tau=0"],
                [source, os.path.join(d, "o3.json"), "--set", "v[2]=0"], [source, os.path.join(d, "o3.json"), "--set", "w[0]=0"],
                [source, os.path.join(d, "o4.json"), "--shift", "tau"],
                [os.path.join(d, "missing.json"), os.path.join(d, "o5.json")]):
        check(rejected(edit_population.main, bad)
              and not any(os.path.exists(os.path.join(d, "o%d.json" % k)) for k in (3, 4, 5)),
              "edit_population.py %r" % bad)

# gene_probe.py with a stand-in for learning_curves that writes a learning_curve.csv from the mean τ t of the
# population it is given: bins 0-100 and 100-200 with 1 + t and 2 captures, alive 1 and 0.5 + t / 2, so that
# curves_table.summarize gives captures 1 + t + 2 (0.5 + t / 2) = 2 + 2t, first bin 1 + t, last bin 2 per 100
# steps, alive 0.5 + t / 2, and 10 (a - 0.2) matings in the first bin for the mean α a; it fails for t > 0.9.
# Populations with τ 0.2, 0.4 (t = 0.3) and 0, 0.2 (t = 0.1), α 0.2: as evolved, captures 2.6 and 2.2, mean
# 2.4 ± stdev / sqrt 2 = 0.2, first bin 1.3 and 1.1, 1.2 ± 0.1, no matings; with --set tau=0.5 both 3.0 (± 0).
stand_in = """#!/usr/bin/python3
import json, os, sys
a = dict(zip(sys.argv[1::2], sys.argv[2::2]))
p = json.load(open(a["--population"]))
t = sum(g["genotype"][1] for g in p["agents"]) / len(p["agents"])
m = 10 * (sum(g["genotype"][0] for g in p["agents"]) / len(p["agents"]) - 0.2)
if t > 0.9:
    sys.exit("learning_curves: error: a test failure")
os.makedirs(a["--out"])
with open(os.path.join(a["--out"], "threads.txt"), "w") as f:
    f.write(a["--threads"])
with open(os.path.join(a["--out"], "learning_curve.csv"), "w") as f:
    f.write("bin_start,bin_end,captures_per_bin,captures_se,matings_per_bin,matings_se,alive_fraction\\n")
    f.write("0,100,%r,0,%r,0,1\\n100,200,2,0,0,0,%r\\n" % (1 + t, m, 0.5 + t / 2))
"""
with tempfile.TemporaryDirectory() as d:
    program = os.path.join(d, "learning_curves")
    with open(program, "w") as f:
        f.write(stand_in)
    os.chmod(program, 0o755)
    sources = []
    for k, taus in enumerate(([0.2, 0.4], [0.0, 0.2])):
        sources.append(os.path.join(d, "p%d.json" % k))
        with open(sources[-1], "w") as f:
            json.dump({"segments": [{"name": "alpha", "offset": 0, "size": 1}, {"name": "tau", "offset": 1, "size": 1}],
                       "agents": [{"genotype": [0.2, t]} for t in taus]}, f)
    out = io.StringIO()
    with redirect_stdout(out):
        code = probe.main(["--out", os.path.join(d, "o"), "--learning-curves", program, "--variant",
                           "half=--set tau=0.5"] + sources)
    table = out.getvalue()
    check(code == 0 and "| as evolved | 2.4 ± 0.2 | 0.00 ± 0.00 | 1.20 ± 0.10 | 2.00 ± 0.00 | 0.600 ± 0.050 |" in table
          and "| half | 3.0 ± 0.0 | 0.00 ± 0.00 | 1.50 ± 0.00 | 2.00 ± 0.00 | 0.750 ± 0.000 |" in table,
          "gene_probe table: " + table)
    with open(os.path.join(d, "o", "half", "pop1", "population.json")) as f:
        check([a["genotype"] for a in json.load(f)["agents"]] == [[0.2, 0.5], [0.2, 0.5]], "the edited population")
    check(rejected(probe.main, ["--out", os.path.join(d, "o"), "--learning-curves", program] + sources),
          "gene_probe.py: a folder that is not empty")
    for bad in (["--variant", "x=--set"], ["--variant", "x=--keep tau=0"], ["--variant", "x=--set taux=0"],
                ["--variant", "as evolved=--set tau=0"], ["--variant", "x=--set tau=0", "--variant", "x=--set tau=1"],
                [os.path.join(d, "missing.json")]):
        check(rejected(probe.main, ["--out", os.path.join(d, "o2"), "--learning-curves", program] + bad + sources)
              and not os.path.exists(os.path.join(d, "o2")), "gene_probe.py %r" % bad)
    err = io.StringIO()
    with redirect_stderr(err), redirect_stdout(io.StringIO()):
        code = probe.main(["--out", os.path.join(d, "o3"), "--learning-curves", program, "--variant",
                           "one=--set tau=1"] + sources)
    check(code == 1 and "a test failure" in err.getvalue(), "gene_probe.py, learning_curves fails: %r" % err.getvalue())
    # --correlate tau: three populations with mean τ 0.1, 0.2, 0.3 and mean α 0.3, 0.3, 0.5, so 1, 1, 3 matings:
    # r = sqrt(3)/2 with p = 1/3 (as in the Figure 9 check above), from the τ as evolved also under --set tau=0.5
    # (the edited τ, all 0.5, would leave r undefined); with --set alpha=0.2 no population mates: no r.
    sources = []
    for k, (alphas, tau) in enumerate((([0.3, 0.3], 0.1), ([0.4, 0.2], 0.2), ([0.5, 0.5], 0.3))):
        sources.append(os.path.join(d, "c%d.json" % k))
        with open(sources[-1], "w") as f:
            json.dump({"segments": [{"name": "alpha", "offset": 0, "size": 1}, {"name": "tau", "offset": 1, "size": 1},
                                    {"name": "v", "offset": 2, "size": 2}],
                       "agents": [{"genotype": [a, tau, 0, 0]} for a in alphas]}, f)
    out = io.StringIO()
    with redirect_stdout(out):
        code = probe.main(["--out", os.path.join(d, "o4"), "--learning-curves", program, "--correlate", "tau",
                           "--threads", "3", "--variant", "half=--set tau=0.5", "--variant", "flat=--set alpha=0.2"]
                          + sources)
    lines = out.getvalue().splitlines()
    check(code == 0 and lines[0].endswith("| alive at the end | r(mean tau as evolved, matings) |")
          and lines[2].startswith("| as evolved | 2.4 ± 0.1 | 1.67 ± 0.67 |") and lines[2].endswith("| 0.87 (p = 0.33) |")
          and lines[3].endswith("| 0.87 (p = 0.33) |")
          and lines[4].endswith("| 0.00 ± 0.00 | 1.20 ± 0.06 | 2.00 ± 0.00 | 0.600 ± 0.029 | — |"),
          "gene_probe --correlate: %r" % lines)
    with open(os.path.join(d, "o4", "flat", "pop2", "curves", "threads.txt")) as f:
        check(f.read() == "3", "gene_probe passes --threads on")
    with open(os.path.join(d, "o", "half", "pop0", "curves", "threads.txt")) as f:
        check(f.read() == "1", "gene_probe's default: one thread")
    for bad in ("v", "beta"):
        check(rejected(probe.main, ["--out", os.path.join(d, "o5"), "--learning-curves", program, "--correlate", bad]
                       + sources) and not os.path.exists(os.path.join(d, "o5")), "gene_probe.py --correlate %s" % bad)

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("all analysis-script checks passed")
