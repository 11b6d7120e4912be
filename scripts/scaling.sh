#!/usr/bin/env bash
# The scaling table of docs/PERFORMANCE.md: instructions per agent-step of the survival task as the world grows
# (robots, battery packs, virtual agents per robot, tilings), counted by valgrind's callgrind, which repeats
# exactly whatever the host's load; optionally ns per agent-step from native runs, which do not.
#
# Usage: scripts/scaling.sh [--axis A]... [--generations N] [--wall] [--no-patched]
#   --axis A         robots, packs, agents, tilings, beyond or occlusion (default: all six); may be repeated
#   --generations N  generations per measured run (default 2)
#   --wall           also time each configuration natively: 10 generations, 3 runs, the fastest kept, pinned to
#                    vCPU 1 (wall time from summary.json, startup included; it moves with the host's load)
#   --no-patched     skip the points that need a patched copy of the sources (tilings != 3, beyond the limits)
# Each point is two runs of `survival --runs 1 --threads 1 --save-every 0 --quiet` under callgrind with the same
# config: the measured one, and a baseline of as many generations, each of one 1-step time-sharing (startup,
# allocation, every lifetime's start, selection, the end-of-run output; the breakdown shows the lifetimes' share).
# Instructions per agent-step = (Ir(run) - Ir(baseline)) / (steps(run) - steps(baseline)), the agent-steps taken
# from each run's summary.json. One valgrind runs at a time, under nice -n 10 (the script
# nices its builds and valgrind runs itself: run it without an outer nice, which would add up to 19; the --wall
# timings run at the caller's priority).
#
# Axes (the default world is the paper's: 4 robots, 8 packs, a 2.5 m x 2.5 m arena, 20 agents, 3 tilings):
#   robots   2, 4, 8, 16 (kMaxRobots = 16), arena area and pack count grown with the robots (2 packs per robot,
#            0.64 robots and 1.28 packs per m^2 at every point)
#   packs    8, 16, 32 (kMaxBatteries = 32) at 4 robots in the default arena (pack density grows)
#   agents   5, 10, 20, 40, 80 virtual agents per robot
#   tilings  3 (the build/ program), 8, 16: kTilings is a compile-time constant of the program, so these are
#            built from a copy of the sources with only that constant changed (build-scaling/tilings-N/)
#   beyond   robots 32 (64 packs, arena grown as above) and packs 64, 96: a copy with kMaxRobots,
#            kMaxMatingRobots = 32 and kMaxBatteries = 128 (build-scaling/limits/). 128 packs no longer pass
#            arena.batteries' check in the 2.5 m arena (every relocated pack must find room: the discs that the
#            robots and the other packs exclude may cover at most half of the area, and 128 packs cover 3.0 of
#            5.9 m^2); 96 do
#   occlusion  robots 4 and 16 as on the robots axis, with vision.occlusion on (off in the paper's preset)
# The repository's code is never modified; the copies live under build-scaling/. Results: out/scaling/table.md
# (the markdown table), out/scaling/breakdown.md (the step's phases for the largest points), out/scaling/points.csv
# (raw counts), the callgrind files in out/scaling/callgrind/ (for callgrind_annotate).
# Needs valgrind and Debian's python3: scripts/install-deps.sh --profile installs them.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out="$root/out/scaling"
patched_root="$root/build-scaling"
python=/usr/bin/python3
axes=()
generations=2
wall=0
patched=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --axis) axes+=("${2:?--axis needs robots, packs, agents, tilings, beyond or occlusion}"); shift 2 ;;
    --generations) generations="${2:?--generations needs a number}"; shift 2 ;;
    --wall) wall=1; shift ;;
    --no-patched) patched=0; shift ;;
    *) echo "scaling.sh: unknown option \"$1\" (expected --axis A, --generations N, --wall or --no-patched)" >&2
       exit 2 ;;
  esac
done
[[ ${#axes[@]} -eq 0 ]] && axes=(robots packs agents tilings beyond occlusion)
for a in "${axes[@]}"; do
  case "$a" in robots|packs|agents|tilings|beyond|occlusion) ;;
    *) echo "scaling.sh: --axis: expected robots, packs, agents, tilings, beyond or occlusion, got \"$a\"" >&2
       exit 2 ;;
  esac
done

"$root/scripts/install-deps.sh" --profile
mkdir -p "$out/callgrind" "$out/configs" "$out/runs"

# The Release build of the program, as docs/PERFORMANCE.md measures it.
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
nice -n 10 cmake --build "$root/build" --target survival -j2 >/dev/null
default_program="$root/build/examples/survival"

# A copy of the sources with some constants replaced (file, old text, new text triples), built Release into
# build-scaling/NAME.
patched_program() {
  local name="$1"; shift
  local src="$patched_root/$name/src" bin="$patched_root/$name/build"
  mkdir -p "$src"
  for d in CMakeLists.txt cmake include examples; do
    rm -rf "${src:?}/$d"; cp -a "$root/$d" "$src/$d"  # -a keeps the times: an unchanged copy is not rebuilt
  done
  local file from to
  while [[ $# -gt 0 ]]; do
    file="$1" from="$2" to="$3"; shift 3
    grep -q -F "$from" "$src/$file" || { echo "scaling.sh: \"$from\" not found in $file" >&2; exit 1; }
    sed -i "s/$from/$to/" "$src/$file"
    touch -r "$root/$file" "$src/$file"
  done
  cmake -S "$src" -B "$bin" -DCMAKE_BUILD_TYPE=Release -DEMBEVO_BUILD_TESTS=OFF -DEMBEVO_INSTALL=OFF >/dev/null
  nice -n 10 cmake --build "$bin" --target survival -j2 >/dev/null
  echo "$bin/examples/survival"
}

# Writes a config JSON: robots, packs, arena side (m), agents per robot, occlusion (0/1), baseline (1) or not (0),
# the file.
write_config() {
  "$python" - "$@" <<'EOF'
import json, sys
robots, packs, side, agents, occlusion, baseline, path = sys.argv[1:8]
c = {"robots": int(robots), "arena": {"batteries": int(packs), "width": float(side), "height": float(side)},
     "evolution": {"agents_per_robot": int(agents)}}
if occlusion == "1":
    c["vision"] = {"occlusion": True}
if baseline == "1":
    c["evolution"].update({"time_sharings": 1, "time_sharing_steps": 1})
json.dump(c, open(path, "w"), indent=1)
EOF
}

# Total Ir of a callgrind output file.
total_ir() { awk '/^(summary|totals):/ {print $2; exit}' "$1"; }
agent_steps() {
  "$python" -c 'import json,sys; s=json.load(open(sys.argv[1])); print(s["agent_steps"])' "$1/summary.json"
}

# measure AXIS LABEL PROGRAM ROBOTS PACKS SIDE AGENTS TILINGS [OCCLUSION]
: >"$out/points.tmp"
measure() {
  local axis="$1" label="$2" program="$3" robots="$4" packs="$5" side="$6" agents="$7" tilings="$8"
  local occlusion="${9:-0}"
  local id="${axis}_${label}" kind ir=() steps=()
  for kind in run base; do
    local cfg="$out/configs/$id.$kind.json" dir="$out/runs/$id.$kind" cg="$out/callgrind/$id.$kind.out"
    write_config "$robots" "$packs" "$side" "$agents" "$occlusion" "$([[ $kind == base ]] && echo 1 || echo 0)" \
      "$cfg"
    rm -rf "$dir"
    nice -n 10 valgrind --tool=callgrind --collect-atstart=yes --callgrind-out-file="$cg" \
      "$program" --config "$cfg" --runs 1 --generations "$generations" --threads 1 --save-every 0 --quiet \
      --out "$dir" 2>"$out/runs/$id.$kind.valgrind.log" >/dev/null ||
      { echo "scaling.sh: $id ($kind) failed: $(grep -v '^==' "$out/runs/$id.$kind.valgrind.log" | tail -1)" >&2
        exit 1; }
    ir+=("$(total_ir "$cg")")
    steps+=("$(agent_steps "$dir")")
  done
  local ns=""
  if [[ $wall -eq 1 ]]; then
    local best="" t i cfg="$out/configs/$id.run.json" dir="$out/runs/$id.wall"
    for i in 1 2 3; do
      rm -rf "$dir"
      taskset -c 1 "$program" --config "$cfg" --runs 1 --generations 10 --threads 1 --save-every 0 \
        --quiet --out "$dir" >/dev/null 2>"$out/runs/$id.wall.log" ||
        { echo "scaling.sh: $id (timed run) failed: $(tail -1 "$out/runs/$id.wall.log")" >&2; exit 1; }
      t=$("$python" -c 'import json,sys; s=json.load(open(sys.argv[1])); print(1e9/s["agent_steps_per_second"])' \
        "$dir/summary.json")
      best=$("$python" -c "print(min(float('$t'), float('${best:-inf}')))")
    done
    ns="$best"
  fi
  echo "$axis,$label,$robots,$packs,$side,$agents,$tilings,$occlusion,${ir[0]},${steps[0]},${ir[1]},${steps[1]},$ns" \
    >>"$out/points.tmp"
  echo "scaling.sh: $id done" >&2
}

side_for() { "$python" -c "import math; print(round(2.5 * math.sqrt($1 / 4), 6))"; }

for axis in "${axes[@]}"; do
  case "$axis" in
    robots)
      for r in 2 4 8 16; do measure robots "$r" "$default_program" "$r" $((2 * r)) "$(side_for "$r")" 20 3; done ;;
    packs) for p in 8 16 32; do measure packs "$p" "$default_program" 4 "$p" 2.5 20 3; done ;;
    occlusion)
      for r in 4 16; do measure occlusion "$r" "$default_program" "$r" $((2 * r)) "$(side_for "$r")" 20 3 1; done ;;
    agents) for n in 5 10 20 40 80; do measure agents "$n" "$default_program" 4 8 2.5 "$n" 3; done ;;
    tilings)
      measure tilings 3 "$default_program" 4 8 2.5 20 3
      if [[ $patched -eq 1 ]]; then
        for t in 8 16; do
          program=$(patched_program "tilings-$t" examples/survival/task/survival_agent.hpp \
            "kTilings = 3;" "kTilings = $t;")
          measure tilings "$t" "$program" 4 8 2.5 20 "$t"
        done
      fi ;;
    beyond)
      if [[ $patched -eq 1 ]]; then
        program=$(patched_program limits \
          examples/survival/arena/motion.hpp "kMaxRobots = 16;" "kMaxRobots = 32;" \
          examples/survival/arena/mating.hpp "kMaxMatingRobots = 16;" "kMaxMatingRobots = 32;" \
          examples/survival/arena/batteries.hpp "kMaxBatteries = 32;" "kMaxBatteries = 128;")
        measure beyond robots32 "$program" 32 64 "$(side_for 32)" 20 3
        measure beyond packs64 "$program" 4 64 2.5 20 3
        measure beyond packs96 "$program" 4 96 2.5 20 3
        measure beyond default "$program" 4 8 2.5 20 3
      fi ;;
  esac
done

{
  echo -n "axis,label,robots,packs,arena_side_m,agents_per_robot,tilings,occlusion,"
  echo "ir_run,agent_steps_run,ir_base,agent_steps_base,ns_per_agent_step"
  cat "$out/points.tmp"
} >"$out/points.csv"
rm -f "$out/points.tmp"

# The table: instructions per agent-step, and the factor against the paper's world (4 robots, 8 packs, 20 agents,
# 3 tilings) measured by the same program (the patched copy's own default for the "beyond" points).
"$python" - "$out/points.csv" <<'EOF' | tee "$out/table.md"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def per_step(r):
    return (int(r["ir_run"]) - int(r["ir_base"])) / (int(r["agent_steps_run"]) - int(r["agent_steps_base"]))
def is_default(r):
    return (r["robots"], r["packs"], r["agents_per_robot"], r["tilings"], r["occlusion"]) == ("4", "8", "20", "3", "0")
ref = {}
for r in rows:
    if is_default(r):
        ref["beyond" if r["axis"] == "beyond" else "main"] = per_step(r)
wall = any(r["ns_per_agent_step"] for r in rows)
print("| axis | robots | packs | arena (m) | agents per robot | tilings | agent-steps | instructions per agent-step"
      " | × default |" + (" ns per agent-step |" if wall else ""))
print("|---|---|---|---|---|---|---|---|---|" + ("---|" if wall else ""))
for r in rows:
    x = per_step(r)
    base = ref.get("beyond" if r["axis"] == "beyond" else "main") or ref.get("main")
    side = float(r["arena_side_m"])
    line = (f"| {r['axis']} | {r['robots']} | {r['packs']} | {side:.2f} × {side:.2f} | {r['agents_per_robot']} | "
            f"{r['tilings']} | {int(r['agent_steps_run']):,} | {x:,.0f} | {x / base:.2f} |" if base else "")
    if wall:
        line += f" {float(r['ns_per_agent_step']):.0f} |" if r["ns_per_agent_step"] else " |"
    print(line)
EOF

# What grows: callgrind_annotate's inclusive counts of the step's phases, per agent-step (run minus baseline), for
# the default and the largest point of each axis.
"$python" - "$out/points.csv" "$out/callgrind" <<'EOF' | tee "$out/breakdown.md"
import csv, os, subprocess, sys
points, cgdir = sys.argv[1], sys.argv[2]
rows = {f"{r['axis']}_{r['label']}": r for r in csv.DictReader(open(points))}
parts = [("sense (camera)", "perceive_from<"), ("learn", "SurvivalWorld::learn("),
         ("decide", "SurvivalWorld::decide("), ("move", "move_robot("), ("whole world step", "::run_step()"),
         ("new lifetimes (Θ reset; not in the step, see below)", "SurvivalWorld::begin_lifetime(")]
def inclusive(path):
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", path],
                          capture_output=True, text=True, check=True).stdout
    out = {name: 0 for name, _ in parts}
    for line in text.splitlines():
        fields = line.split(None, 2)
        if len(fields) < 3 or not fields[0].replace(",", "").isdigit():
            continue
        for name, key in parts:
            if key in fields[2]:
                out[name] += int(fields[0].replace(",", ""))
    for name, key in parts:
        if out[name] == 0:  # inlined or renamed: say so rather than print a 0 the code did not measure
            sys.stderr.write(f"scaling.sh: breakdown: no function matches {key!r} in {path}\n")
    return out
chosen = [k for k in ["robots_4", "robots_16", "beyond_robots32", "packs_32", "beyond_packs96", "agents_80",
                      "tilings_16", "occlusion_4", "occlusion_16"] if k in rows]
table = {}
for k in chosen:
    r = rows[k]
    run = inclusive(os.path.join(cgdir, k + ".run.out"))
    base = inclusive(os.path.join(cgdir, k + ".base.out"))
    steps = int(r["agent_steps_run"]) - int(r["agent_steps_base"])
    table[k] = {name: (run[name] - base[name]) / steps for name, _ in parts}
    # The baseline has as many lifetimes as the run, so the differences leave their cost out: shown from the run
    # alone, spread over its agent-steps.
    lt = "new lifetimes (Θ reset; not in the step, see below)"
    table[k][lt] = run[lt] / int(r["agent_steps_run"])
print("| instructions per agent-step | " + " | ".join(chosen) + " |")
print("|---|" + "---|" * len(chosen))
for name, _ in parts[:-1]:
    print(f"| {name} | " + " | ".join(f"{table[k][name]:,.0f}" for k in chosen) + " |")
    if name == "move":
        # The events (captures, matings) are inlined into run_step with the scheduler: one row for both.
        print("| rest of the step (events: captures, matings; scheduler, Algorithm 1) | " + " | ".join(
            f"{table[k]['whole world step'] - sum(table[k][n] for n, _ in parts[:-2]):,.0f}" for k in chosen) + " |")
name = parts[-1][0]
print(f"| {name} | " + " | ".join(f"{table[k][name]:,.0f}" for k in chosen) + " |")
EOF
