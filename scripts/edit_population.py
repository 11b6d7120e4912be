#!/usr/bin/python3
"""A saved population with some genes changed in every agent, for asking how the same genotypes would learn
otherwise: `learning_curves --population OUT` then runs them (docs/RESULTS.md, "Who dies, and what it costs").

Usage: edit_population.py IN OUT [--set SEGMENT=VALUE ...] [--shift SEGMENT=DELTA ...]

IN is a survival output's populations/*.json. SEGMENT is a name of the file's genotype layout ("segments": w,
v_foraging, v_mating, alpha, gamma, lambda, tau with the paper's layout, docs/genotype.md): --set gives every gene
of the segment VALUE, --shift adds DELTA to every gene of it (adding the same DELTA to all of a module's shaping
parameters v adds DELTA to its potential Φ everywhere, the normalized basis functions summing to 1: Eq. 9-10).
SEGMENT[i] names the segment's gene i alone (from 0): v_foraging[14] is the foraging potential of the paper's
not-visible state (3), "not visible for more than three time steps" (the RBF weights come first, then the
not-visible states (1), (2), (3): docs/rbf_potential.md).
The sets are applied before the shifts. Everything else of the file is kept; the agents' recorded figures
(batteries, matings, ...) still describe the unchanged genotypes. OUT must not exist; it is written whole or
not at all (a temporary beside it, renamed). Standard library only (Debian's /usr/bin/python3).
"""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from one_line_parser import OneLineParser  # noqa: E402


def parse_edits(parser, items, flag):
    """[(segment, number)] from SEGMENT=NUMBER items."""
    edits = []
    for item in items:
        name, sep, value = item.partition("=")
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if not sep or not name or not math.isfinite(number):
            parser.error("%s: expected SEGMENT=NUMBER (a finite number), got %r" % (flag, item))
        edits.append((name, number))
    return edits


def genes_named(segments, name):
    """(offset, size) of SEGMENT or of SEGMENT[i], from {segment: (offset, size)}; KeyError naming what is
    wrong."""
    match = re.fullmatch(r"(.+)\[([0-9]+)\]", name)
    segment, index = (match.group(1), int(match.group(2))) if match else (name, None)
    if segment not in segments:
        raise KeyError("no segment %r in the population's layout (it has: %s)" % (segment, ", ".join(segments)))
    offset, size = segments[segment]
    if index is None:
        return offset, size
    if index >= size:
        raise KeyError("%s: segment %r has genes 0 to %d" % (name, segment, size - 1))
    return offset + index, 1


def edit(population, sets, shifts):
    """The population with the edits applied to every agent's genotype; KeyError naming an unknown segment or
    gene."""
    segments = {s["name"]: (s["offset"], s["size"]) for s in population["segments"]}
    where = {name: genes_named(segments, name) for name, _ in sets + shifts}
    for agent in population["agents"]:
        genes = agent["genotype"]
        for name, value in sets:
            offset, size = where[name]
            genes[offset:offset + size] = [value] * size
        for name, delta in shifts:
            offset, size = where[name]
            genes[offset:offset + size] = [g + delta for g in genes[offset:offset + size]]
    return population


def one_line(error):
    """The message of a failed read or edit, in one line: a KeyError's own text, else the first line."""
    return error.args[0] if isinstance(error, KeyError) else str(error).splitlines()[0]


def write_whole(path, text):
    temporary = "%s.tmp.%d" % (path, os.getpid())
    try:
        with open(temporary, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def main(argv):
    parser = OneLineParser(prog="edit_population.py", description="Change genes of every agent of a population.")
    parser.add_argument("input", metavar="IN", help="a saved population (populations/*.json)")
    parser.add_argument("output", metavar="OUT", help="the edited population, a new file")
    parser.add_argument("--set", action="append", default=[], metavar="SEGMENT=VALUE")
    parser.add_argument("--shift", action="append", default=[], metavar="SEGMENT=DELTA")
    args = parser.parse_args(argv)
    sets = parse_edits(parser, args.set, "--set")
    shifts = parse_edits(parser, args.shift, "--shift")
    if os.path.exists(args.output):
        print("edit_population.py: %s: exists (expected a new file)" % args.output, file=sys.stderr)
        return 2
    try:
        with open(args.input) as f:
            population = json.load(f)
        edited = edit(population, sets, shifts)
    except OSError as e:
        print("edit_population.py: %s: %s" % (args.input, e.strerror), file=sys.stderr)
        return 2
    except (ValueError, KeyError, TypeError) as e:
        print("edit_population.py: %s: %s" % (args.input, one_line(e)), file=sys.stderr)
        return 2
    write_whole(args.output, json.dumps(edited))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
