#!/usr/bin/env bash
# Times another commit's survival program against this work tree's, side by side: the measurement behind
# docs/PERFORMANCE.md's comparisons with ea971ea (issue 14). Both are built here with the same compiler and flags
# (Release, tests off), run pinned to one vCPU in alternating rounds, and timed by their user CPU time; the
# agent-steps come from each run's summary.json, so two models with different agent-steps compare fairly.
# With --programs it times two survival programs built already (another compiler, other flags, a profile-guided
# build) the same way.
#
# Usage: scripts/side_by_side.sh [--rounds N] [--cpu C] [--this-config FILE] [--cmake ARGS] REV [survival options...]
#        scripts/side_by_side.sh [--rounds N] [--cpu C] [--this-config FILE] --programs BASE THIS [survival options...]
#   REV                the commit to compare with (e.g. ea971ea)
#   --programs B T     no build: B is the base program, T the one measured against it (the "work tree" side)
#   --rounds N         alternating rounds (default 3): odd rounds run the base first, even rounds the other first
#   --cpu C            the vCPU both run on (default 1, or 0 on a one-CPU machine)
#   --this-config F    `--config F` for this side's program only: run REV's model when REV's defaults are an
#                      earlier one (examples/survival/presets/first_model.json for ea971ea)
#   --cmake ARGS       more CMake arguments for both builds, e.g. --cmake -DEMBEVO_PORTABLE_MATH=ON (the portable
#                      build; its build directories are kept apart from the default ones); not with --programs
#   survival options   default `--runs 2 --generations 60 --seed 1`; `--threads 1 --save-every 0 --quiet` and a
#                      fresh `--out` are always added
# Prints a line per run (user seconds, agent-steps, M agent-steps/s) and each round's ratio (this side over the
# base), then the ratio of the mean rates, the median and range of the rounds' ratios, and whether the two wrote
# the same generations.csv, as they do when they run the same model. A round's two runs follow each other, so its
# ratio is the one least moved by a host whose speed drifts over minutes; on such a host read the median. Sources
# and builds of REV are kept in build-side/ for the next call.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
fail() { echo "side_by_side.sh: $*" >&2; exit 2; }
absolute() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }

rounds=3
cpu=$([[ $(nproc 2>/dev/null || echo 1) -gt 1 ]] && echo 1 || echo 0)
this_config=""
cmake_args=()
programs=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) [[ ${2:-} =~ ^[1-9][0-9]*$ ]] || fail "--rounds: expected a positive integer, got '${2:-}'"
              rounds=$2; shift 2 ;;
    --cpu) [[ ${2:-} =~ ^[0-9]+$ ]] || fail "--cpu: expected a CPU number, got '${2:-}'"; cpu=$2; shift 2 ;;
    --this-config) [[ -f ${2:-} ]] || fail "--this-config: no such file '${2:-}'"
                   this_config=$(absolute "$2"); shift 2 ;;
    --cmake) [[ -n ${2:-} ]] || fail "--cmake: expected CMake arguments"
             read -r -a more <<<"$2"; cmake_args+=("${more[@]}"); shift 2 ;;
    --programs) for program in "${2:-}" "${3:-}"; do
                  [[ -f $program && -x $program ]] || fail "--programs: expected two executable files, got '$program'"
                done
                programs=("$(absolute "$2")" "$(absolute "$3")")
                shift 3; break ;;  # the survival options follow, as after REV
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) fail "unknown option '$1' before REV or --programs (see --help)" ;;
    *) break ;;
  esac
done
taskset -c "$cpu" true 2>/dev/null || fail "--cpu: this machine has no CPU $cpu"
if ((${#programs[@]} == 0)); then
  [[ $# -gt 0 ]] || fail "expected REV, the commit to compare with, or --programs BASE THIS (see --help)"
  rev=$1
  shift
  sha=$(git -C "$root" rev-parse --verify --quiet "$rev^{commit}") ||
    fail "REV: '$rev' is not a commit of this repository"
  command -v cmake >/dev/null || fail "cmake is missing (scripts/install-deps.sh installs it)"

  side="$root/build-side"
  short=${sha:0:12}
  src="$side/src-$short"
  if [[ ! -d $src ]]; then  # REV's sources, unpacked whole or not at all
    rm -rf "$src.partial"
    mkdir -p "$src.partial"
    git -C "$root" archive "$sha" | tar -x -C "$src.partial"
    mv "$src.partial" "$src"
  fi
  jobs=$(nproc 2>/dev/null || echo 2)
  build() {  # build SOURCE BUILD_DIR: the survival program, Release
    cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DEMBEVO_BUILD_TESTS=OFF "${cmake_args[@]}" >/dev/null
    cmake --build "$2" --target survival -j "$jobs" >/dev/null
  }
  # One pair of build directories per set of CMake arguments, so that a cached option never carries over.
  flavour=""
  ((${#cmake_args[@]} == 0)) || flavour=-$(printf '%s\n' "${cmake_args[@]}" | cksum | cut -d' ' -f1)
  echo "building $short and this work tree (Release${cmake_args[*]:+, ${cmake_args[*]}}, target survival)"
  build "$src" "$side/build-$short$flavour"
  build "$root" "$side/build-this$flavour"
  base_bin="$side/build-$short$flavour/examples/survival"
  this_bin="$side/build-this$flavour/examples/survival"
  [[ -x $base_bin && -x $this_bin ]] || fail "a build did not produce examples/survival"
  base_name=$short
  this_name="work tree"
  columns=("$base_name" "$this_name")  # the name column of each run's line
else
  ((${#cmake_args[@]} == 0)) || fail "--cmake: --programs builds nothing"
  base_bin=${programs[0]}
  this_bin=${programs[1]}
  base_name=base
  this_name=this
  columns=("" "")  # the label says it
  echo "base: $base_bin"
  echo "this: $this_bin"
fi
[[ $# -gt 0 ]] || set -- --runs 2 --generations 60 --seed 1

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
declare -A rate_sum=([base]=0 [this]=0)
declare -A last_rate=()
ratios=()
run_one() {  # run_one LABEL ROUND: one timed run; its generations.csv kept as $scratch/LABEL.csv
  local label=$1 round=$2 bin extra=()
  shift 2
  if [[ $label == base ]]; then
    bin=$base_bin
  else
    bin=$this_bin
    [[ -z $this_config ]] || extra=(--config "$this_config")
  fi
  local out="$scratch/$label-$round"
  local seconds
  seconds=$( { TIMEFORMAT=%U; time taskset -c "$cpu" "$bin" "${extra[@]}" "$@" --threads 1 --save-every 0 --quiet \
              --out "$out" >/dev/null 2>"$scratch/err"; } 2>&1 ) ||
    fail "the $label program failed: $(tail -n 1 "$scratch/err")"
  local steps
  steps=$(grep -m 1 -E '^  "agent_steps": ' "$out/summary.json" | tr -dc '0-9')
  [[ -n $steps ]] || fail "$out/summary.json holds no agent_steps"
  local rate
  rate=$(awk -v n="$steps" -v t="$seconds" 'BEGIN { printf "%.3f", (t > 0 ? n / t / 1e6 : 0) }')
  rate_sum[$label]=$(awk -v a="${rate_sum[$label]}" -v b="$rate" 'BEGIN { print a + b }')
  last_rate[$label]=$rate
  printf 'round %d  %-4s %-12s %8s s user  %12s agent-steps  %s M agent-steps/s\n' "$round" "$label" \
    "${columns[$([[ $label == base ]] && echo 0 || echo 1)]}" "$seconds" "$steps" "$rate"
  cp "$out/generations.csv" "$scratch/$label.csv"
  rm -rf "$out"
}
ratio() { awk -v t="$1" -v b="$2" 'BEGIN { printf "%.3f", (b > 0 ? t / b : 0) }'; }
args=("$@")
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); pinned to CPU $cpu; survival ${args[*]}"
for ((round = 1; round <= rounds; ++round)); do
  if ((round % 2 == 1)); then order=(base this); else order=(this base); fi
  for label in "${order[@]}"; do run_one "$label" "$round" "${args[@]}"; done
  ratios+=("$(ratio "${last_rate[this]}" "${last_rate[base]}")")
  echo "round $round  $this_name / $base_name = ${ratios[-1]}"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
awk -v b="${rate_sum[base]}" -v t="${rate_sum[this]}" -v n="$rounds" -v bn="$base_name" -v tn="$this_name" 'BEGIN {
  printf "mean: %s %.3f, %s %.3f M agent-steps/s; %s / %s = %.3f\n", bn, b / n, tn, t / n, tn, bn,
         (b > 0 ? t / b : 0) }'
# The median of the rounds' ratios (of an even count, the mean of the middle two), and their range.
printf '%s\n' "${ratios[@]}" | sort -g | awk -v tn="$this_name" -v bn="$base_name" '{ r[NR] = $1 } END {
  m = (NR % 2 == 1) ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2
  printf "rounds: %s / %s median %.3f, range %.3f-%.3f over %d rounds\n", tn, bn, m, r[1], r[NR], NR }'
if cmp -s "$scratch/base.csv" "$scratch/this.csv"; then
  echo "generations.csv: identical (the same model)"
else
  echo "generations.csv: different (another model, or changed numbers)"
fi
