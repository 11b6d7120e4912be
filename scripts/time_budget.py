#!/usr/bin/python3
"""Where a lifetime goes: the time budget of the controlling agents in survival replays (docs/RESULTS.md, "What
differs, and why").

Usage: time_budget.py [--episodes] [--deaths] REPLAY [REPLAY ...]

Reads replays written by `survival --record FILE` (the layout of docs/OUTPUTS.md, "Replays"; gzipped files too)
and counts, over every robot record of every frame whose robot was controlled (flags bit 0; idle robots of
centralized selection are left out):
  mating share         the share of controlled steps in which the mating module ran (flags bit 3), the rest foraging;
  captures             per 1200 controlled steps (one lifetime's worth), and per 1000 foraging steps;
  matings              successful matings (a partner in the record) and reproductive matings (flags bit 6) per 1200
                       controlled steps;
  tail only, battery   of the mating module's steps, the share with a tail LED but no face in view, and with a
                       battery in view (the camera's report after the step: sightings bits 1, 2 and 0);
  energy               the mean energy after the step, and the share of steps at E >= 450 (NaN energies skipped).
One markdown row per file, then the mean over the files +- its standard error when there are several.

With --episodes, a second table over all the files: the mating module's episodes (a robot's consecutive
controlled steps in the mating module under one agent, ended by a mating, a switch to foraging or the agent's
time-sharing), by what the camera reported before the episode's first step (what the selector saw: a face, else
a tail LED only, else no robot; with or without a battery): their number, the share that end in a mating, their
mean length, mating-module steps per mating, the share of their steps spent in the mating action (0, 0), i.e.
waiting for the partner, and of the episodes that end without a mating, the share in which the robot was ever in
mutual infrared range of another robot (after some step of the episode; the port, range and half angle of the
replay's config, as the simulator's in_infrared_range: port-to-port distance <= range, direction within the
half angle of the heading, both ways). An episode whose start or end the replay does not show (at its first or
last frame, or where its steps jump) is left out.

With --deaths, a table over all the files of the controlled steps by the fate of their lifetime: the lifetimes
whose agent dies in the replay (flags bit 7) and the others ("did not die": in the replay). Per fate: lifetimes; the share of them greedy (tau
below the config's learning.greedy_threshold, Section 3.5); their controlled steps; captures per 100 of them; the
share in foraging; of the foraging steps, the share with no battery in view and the share in the not-seen state
(state 0x82: no battery for more than three steps); of those not-seen steps, the share driving straight ahead and
the share turning in place (the foraging actions of the config with equal positive and with opposite wheel
speeds); the share of steps with the robot's centre within body_radius + 1 cm of a wall; and the share blocked: the pose unchanged from the robot's previous step (to 1 mm
and 0.1 degree) under any action but the mating action (0, 0), which stands still by design.
Standard library only (Debian's /usr/bin/python3).
"""
import collections
import gzip
import json
import math
import statistics
import struct
import sys

MAGIC = b"embevo-replay\n"
FLAG_CONTROLLED, FLAG_MATING_MODULE, FLAG_CAPTURE, FLAG_REPRODUCTIVE = 1, 8, 32, 64
SIGHT_BATTERY, SIGHT_TAIL, SIGHT_FACE = 1, 2, 4
COLUMNS = ["controlled steps", "mating share", "captures / 1200", "captures / 1000 foraging", "matings / 1200",
           "reproductive / 1200", "tail only (mating)", "battery in view (mating)", "mean energy", "E >= 450"]


def read_replay(path):
    """(header, bytes, offset of the first frame)"""
    with open(path, "rb") as f:
        data = f.read()
    if data[:2] == b"\x1f\x8b":
        data = gzip.decompress(data)
    if not data.startswith(MAGIC):
        raise ValueError(f"{path}: not an embevo replay (its first line is not 'embevo-replay')")
    end = data.index(b"\n", len(MAGIC))
    header = json.loads(data[len(MAGIC):end])
    body = end + 1
    needed = body + header["frames"] * header["frame_bytes"]
    if len(data) < needed:
        raise ValueError(f"{path}: truncated ({len(data)} bytes, the frames need {needed})")
    return header, data, body


# One robot's record of a frame: the fields of docs/OUTPUTS.md that the tables use.
Record = collections.namedtuple("Record", "pose energy lifetime flags action partner sightings state")


def frames(header, data, body):
    """(step, [Record of robot 0, 1, ...]) for every frame of a replay read by read_replay, oldest first."""
    frame_bytes, robots, batteries = header["frame_bytes"], header["robots"], header["batteries"]
    robot_bytes = header["robot_bytes"]
    for frame in range(header["frames"]):
        start = body + frame * frame_bytes
        records = []
        for r in range(robots):
            o = start + 4 + 8 * batteries + robot_bytes * r
            x, y, heading, energy, lifetime = struct.unpack_from("<ffffI", data, o)
            records.append(Record((x, y, heading), energy, lifetime, data[o + 20], data[o + 21],
                                  struct.unpack_from("<b", data, o + 23)[0], data[o + 24], data[o + 25]))
        yield struct.unpack_from("<I", data, start)[0], records


def budget(path):
    """The counts of one replay: a dict of COLUMNS."""
    header, data, body = read_replay(path)
    n = {"controlled": 0, "mating": 0, "captures": 0, "matings": 0, "reproductive": 0, "tail_only": 0,
         "battery_in_view": 0, "energy_sum": 0.0, "energy_n": 0, "high_energy": 0}
    for _, records in frames(header, data, body):
        for record in records:
            flags, partner, sightings = record.flags, record.partner, record.sightings
            if not flags & FLAG_CONTROLLED:
                continue
            n["controlled"] += 1
            n["captures"] += bool(flags & FLAG_CAPTURE)
            n["reproductive"] += bool(flags & FLAG_REPRODUCTIVE)
            n["matings"] += partner >= 0
            if flags & FLAG_MATING_MODULE:
                n["mating"] += 1
                n["tail_only"] += bool(sightings & SIGHT_TAIL and not sightings & SIGHT_FACE)
                n["battery_in_view"] += bool(sightings & SIGHT_BATTERY)
            energy = record.energy
            if not math.isnan(energy):
                n["energy_sum"] += energy
                n["energy_n"] += 1
                n["high_energy"] += energy >= 450
    c = n["controlled"]
    if c == 0:
        raise ValueError(f"{path}: no controlled robot in any frame")
    foraging = c - n["mating"]

    def share(k, of):
        return n[k] / of if of else float("nan")
    return {
        "controlled steps": c,
        "mating share": n["mating"] / c,
        "captures / 1200": n["captures"] / c * 1200,
        "captures / 1000 foraging": n["captures"] / foraging * 1000 if foraging else float("nan"),
        "matings / 1200": n["matings"] / c * 1200,
        "reproductive / 1200": n["reproductive"] / c * 1200,
        "tail only (mating)": share("tail_only", n["mating"]),
        "battery in view (mating)": share("battery_in_view", n["mating"]),
        "mean energy": n["energy_sum"] / n["energy_n"] if n["energy_n"] else float("nan"),
        "E >= 450": share("high_energy", n["energy_n"]),
    }


START_TYPES = ["face", "face + battery", "tail LED only", "tail LED only + battery", "no robot",
               "no robot + battery"]
FLAG_INVITATION = 16


def start_type(sightings):
    kind = "face" if sightings & SIGHT_FACE else "tail LED only" if sightings & SIGHT_TAIL else "no robot"
    return kind + (" + battery" if sightings & SIGHT_BATTERY else "")


def infrared_port(pose, port):
    x, y, heading = pose
    c, s = math.cos(heading), math.sin(heading)
    return x + c * port[0] - s * port[1], y + s * port[0] + c * port[1]


def in_infrared_range(a, b, port, reach, half_angle):
    """Whether robot pose b's port lies in robot pose a's infrared cone (the simulator's in_infrared_range)."""
    ax, ay = infrared_port(a, port)
    bx, by = infrared_port(b, port)
    dx, dy = bx - ax, by - ay
    if dx * dx + dy * dy > reach * reach:
        return False
    off = math.atan2(dy, dx) - a[2]
    return abs(math.remainder(off, 2 * math.pi)) <= half_angle


def episodes(path):
    """The mating module's episodes of one replay by start type: {type: [episodes, ended in a mating, steps,
    steps with the mating action, failed episodes ever in mutual infrared range]}."""
    header, data, body = read_replay(path)
    robots = header["robots"]
    config = header["config"]
    port, reach = config["robot"]["ir_port"], config["infrared"]["range"]
    half_angle = math.radians(config["infrared"]["half_angle_deg"])
    counts = {t: [0, 0, 0, 0, 0] for t in START_TYPES}
    previous = [None] * robots  # (step, sightings) of the robot's record in the previous frame
    # per robot: [start type or None (start not shown), steps, invitations, lifetime, ever in mutual range]
    open_episode = [None] * robots

    def close(r, mated):
        e = open_episode[r]
        open_episode[r] = None
        if e is None or e[0] is None:
            return
        c = counts[e[0]]
        c[0] += 1
        c[1] += mated
        c[2] += e[1]
        c[3] += e[2]
        c[4] += e[4] and not mated

    for step, records in frames(header, data, body):
        poses = [record.pose for record in records]
        for r, record in enumerate(records):
            lifetime, flags, partner, sightings = record.lifetime, record.flags, record.partner, record.sightings
            in_mating = bool(flags & FLAG_CONTROLLED and flags & FLAG_MATING_MODULE)
            if open_episode[r] is not None and previous[r][0] + 1 != step:
                open_episode[r] = None  # the replay jumps: this episode's end is not shown
            e = open_episode[r]
            if e is not None and (not in_mating or e[3] != lifetime):
                close(r, False)
            if in_mating:
                if open_episode[r] is None:
                    # The camera's report of the step before, whoever controlled the robot then (the selector of
                    # an agent starting its time-sharing sees it too); unknown where the replay jumps.
                    seen = previous[r][1] if previous[r] is not None and previous[r][0] + 1 == step else None
                    open_episode[r] = [None if seen is None else start_type(seen), 0, 0, lifetime, False]
                e = open_episode[r]
                e[1] += 1
                e[2] += bool(flags & FLAG_INVITATION)
                e[4] = e[4] or any(q != r and in_infrared_range(poses[r], poses[q], port, reach, half_angle) and
                                   in_infrared_range(poses[q], poses[r], port, reach, half_angle)
                                   for q in range(robots))
                if partner >= 0:
                    close(r, True)
            previous[r] = (step, sightings)
    return counts


FLAG_DEATH = 128
STATE_NOT_SEEN = 0x82  # the running module's not-visible state 3: no target for more than three steps (Section 3.3)
FATES = ["died", "did not die"]
FATE_COLUMNS = ["lifetimes", "greedy", "controlled steps", "captures / 100", "foraging share",
                "foraging, no battery in view", "foraging, not seen > 3 steps", "not seen: straight",
                "not seen: turning in place", "against a wall", "blocked"]


def foraging_action_kinds(task):
    """(the foraging actions that drive straight ahead, those that turn in place), by their wheel speeds
    (task.foraging_action_K of the config: equal and positive; opposite)."""
    straight, in_place = set(), set()
    k = 0
    while "foraging_action_%d" % k in task:
        left, right = task["foraging_action_%d" % k]
        if left == right and left > 0:
            straight.add(k)
        elif left == -right and left != 0:
            in_place.add(k)
        k += 1
    return straight, in_place


def fates(path):
    """The controlled steps of one replay by the fate of their lifetime, the agents that die in the replay (flags
    bit 7) against the others: {fate: [lifetimes, greedy lifetimes (tau below learning.greedy_threshold), steps,
    captures, foraging steps, foraging steps with no battery in view, foraging steps in the not-seen state, of
    those the steps driving straight ahead and turning in place, steps with the robot's centre within
    body_radius + 1 cm of a wall, blocked steps (pose unchanged from the previous step, to 1 mm and 0.1 degree,
    under any action but the mating action (0, 0), which stands still)]}."""
    header, data, body = read_replay(path)
    config = header["config"]
    width, height = config["arena"]["width"], config["arena"]["height"]
    near = config["robot"]["body_radius"] + 0.01
    threshold = config["learning"]["greedy_threshold"]
    straight, in_place = foraging_action_kinds(config["task"])
    per_lifetime = collections.defaultdict(lambda: [0] * (len(FATE_COLUMNS) - 2))  # all but the first two
    died = set()
    previous = [None] * header["robots"]  # (step, pose) of the robot's previous record
    for step, records in frames(header, data, body):
        for r, record in enumerate(records):
            moved_from = previous[r][1] if previous[r] is not None and previous[r][0] + 1 == step else None
            previous[r] = (step, record.pose)
            if not record.flags & FLAG_CONTROLLED:
                continue
            c = per_lifetime[record.lifetime]
            x, y, heading = record.pose
            c[0] += 1
            c[1] += bool(record.flags & FLAG_CAPTURE)
            if not record.flags & FLAG_MATING_MODULE:
                c[2] += 1
                c[3] += not record.sightings & SIGHT_BATTERY
                if record.state == STATE_NOT_SEEN:
                    c[4] += 1
                    c[5] += record.action in straight
                    c[6] += record.action in in_place
            c[7] += min(x, y, width - x, height - y) < near
            waiting = record.flags & FLAG_MATING_MODULE and record.action == 0
            if moved_from is not None and not waiting:
                turned = abs(math.remainder(heading - moved_from[2], 2 * math.pi))
                c[8] += math.hypot(x - moved_from[0], y - moved_from[1]) < 1e-3 and turned < math.radians(0.1)
            if record.flags & FLAG_DEATH:
                died.add(record.lifetime)
    counts = {f: [0] * len(FATE_COLUMNS) for f in FATES}
    for lifetime, c in per_lifetime.items():
        total = counts["died" if lifetime in died else "did not die"]
        total[0] += 1
        total[1] += header["lifetimes"][lifetime]["tau"] < threshold
        for i, v in enumerate(c):
            total[2 + i] += v
    return counts


def fate_row(c):
    """The table's cells of one fate's counts."""
    lifetimes, greedy, steps, captures, foraging, no_battery, not_seen, straight, in_place, wall, blocked = c

    def share(a, b):
        return f"{a / b:.3f}" if b else "-"
    return [str(lifetimes), share(greedy, lifetimes), str(steps), f"{100 * captures / steps:.2f}" if steps else "-",
            share(foraging, steps), share(no_battery, foraging), share(not_seen, foraging), share(straight, not_seen),
            share(in_place, not_seen), share(wall, steps), share(blocked, steps)]


def fmt(column, value):
    if column == "controlled steps":
        return str(value)
    if column in ("captures / 1200", "captures / 1000 foraging", "mean energy"):
        return f"{value:.1f}"
    if column in ("matings / 1200", "reproductive / 1200"):
        return f"{value:.2f}"
    return f"{value:.3f}"


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    options = set()
    while argv and argv[0] in ("--episodes", "--deaths"):
        options.add(argv[0])
        argv = argv[1:]
    with_episodes, with_deaths = "--episodes" in options, "--deaths" in options
    if not argv:
        print("time_budget.py: %s needs at least one replay" % " ".join(sorted(options)), file=sys.stderr)
        return 2
    results = []
    totals = {t: [0, 0, 0, 0, 0] for t in START_TYPES}
    fate_totals = {f: [0] * len(FATE_COLUMNS) for f in FATES}
    for path in argv:
        try:
            results.append((path, budget(path)))
            if with_episodes:
                for t, c in episodes(path).items():
                    totals[t] = [a + b for a, b in zip(totals[t], c)]
            if with_deaths:
                for f, c in fates(path).items():
                    fate_totals[f] = [a + b for a, b in zip(fate_totals[f], c)]
        except OSError as e:
            print(f"time_budget.py: {path}: {e.strerror}", file=sys.stderr)
            return 2
        except (ValueError, KeyError, struct.error) as e:
            print(f"time_budget.py: {e}" if isinstance(e, ValueError) else
                  f"time_budget.py: {path}: not a readable replay ({e!r})", file=sys.stderr)
            return 2
    print("| replay | " + " | ".join(COLUMNS) + " |")
    print("|---|" + "---|" * len(COLUMNS))
    for path, b in results:
        print(f"| {path} | " + " | ".join(fmt(c, b[c]) for c in COLUMNS) + " |")
    if len(results) > 1:
        cells = []
        for c in COLUMNS:
            values = [b[c] for _, b in results]
            m = statistics.fmean(values)
            se = statistics.stdev(values) / math.sqrt(len(values))
            cells.append(f"{fmt(c, m)} ± {fmt(c, se)}" if c != "controlled steps" else str(sum(values)))
        print(f"| mean of {len(results)} | " + " | ".join(cells) + " |")
    if with_episodes:
        print()
        print("| mating episodes starting with | episodes | ending in a mating | mean length | steps per mating "
              "| mating action | failed, ever in infrared range |")
        print("|---|---|---|---|---|---|---|")
        for t in START_TYPES:
            n, mated, steps, waits, in_range = totals[t]
            if n == 0:
                continue
            per = f"{steps / mated:.1f}" if mated else "-"
            failed = f"{in_range / (n - mated):.3f}" if n > mated else "-"
            print(f"| {t} | {n} | {mated / n:.3f} | {steps / n:.1f} | {per} | {waits / steps:.3f} | {failed} |")
    if with_deaths:
        print()
        print("| lifetimes that | " + " | ".join(FATE_COLUMNS) + " |")
        print("|---|" + "---|" * len(FATE_COLUMNS))
        for f in FATES:
            print(f"| {f} | " + " | ".join(fate_row(fate_totals[f])) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
