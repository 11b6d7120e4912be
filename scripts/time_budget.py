#!/usr/bin/python3
"""Where a lifetime goes: the time budget of the controlling agents in survival replays (docs/RESULTS.md, "What
differs, and why").

Usage: time_budget.py REPLAY [REPLAY ...]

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
Standard library only (Debian's /usr/bin/python3).
"""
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


def budget(path):
    """The counts of one replay: a dict of COLUMNS."""
    header, data, body = read_replay(path)
    frame_bytes, robots, batteries = header["frame_bytes"], header["robots"], header["batteries"]
    robot_bytes = header["robot_bytes"]
    n = {"controlled": 0, "mating": 0, "captures": 0, "matings": 0, "reproductive": 0, "tail_only": 0,
         "battery_in_view": 0, "energy_sum": 0.0, "energy_n": 0, "high_energy": 0}
    for frame in range(header["frames"]):
        first = body + frame * frame_bytes + 4 + 8 * batteries
        for r in range(robots):
            o = first + robot_bytes * r
            flags, partner, sightings = data[o + 20], struct.unpack_from("<b", data, o + 23)[0], data[o + 24]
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
            energy = struct.unpack_from("<f", data, o + 12)[0]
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
    results = []
    for path in argv:
        try:
            results.append((path, budget(path)))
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
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
