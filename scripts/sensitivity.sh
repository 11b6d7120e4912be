#!/usr/bin/env bash
# The screening study of the reproduction (docs/RESULTS.md, "Screening"): every open reading of the paper and
# every unspecified physical parameter, each alone against a base model, then combinations; one table.
#
# Usage: scripts/sensitivity.sh [--base PRESET] [--runs N] [--generations G] [--seed S] [--stage singles|combos|all]
#                               [--out DIR] [--only NAME[,NAME...]] [--curves POPULATION]
#   --base      the model every variant changes: a preset of examples/survival/presets/ by name, or a JSON file
#               (default: paper, the chosen defaults; second_model the defaults before stage 5; first_model the
#               first model). Variants are JSON overrides merged over it.
#   --runs, --generations, --seed   per variant and scheme (default 8 x 150, seed 7)
#   --stage     singles: each reading alone; combos: the combinations below; all (default): both
#   --only      run just these variants (names as in the lists below)
#   --out       output root (default out/sensitivity): one survival folder per variant, table.md, table.csv, and
#               table_rule.md (when "base" is among the variants at 150 generations or more: one row per variant,
#               sorted by the distance D to Figure 4, with the calibration rule's candidate test against base)
#   --sweep FILE  instead of running: write the variants (of --stage, --only) as a sweep file for survival --sweep
#               (docs/CLUSTER.md), so that the screen runs as one job (resumable, shardable, over MPI), and print
#               its command; each point's folder is then the folder this script writes for that variant
#   --curves    instead of evolving: the within-lifetime learning curves of the fixed genotypes of POPULATION (a
#               survival run's populations/*.json) under each variant (learning_curves, 100 lifetimes), into
#               DIR/VARIANT/curves/, and one table DIR/curves.md (scripts/curves_table.py)
# Both selection schemes run for every variant, and the bounds program (hand-written controllers: what the
# variant's arena allows at all) into DIR/VARIANT/bounds/. Runs already present (DIR/VARIANT/summary.json) are
# kept, so an interrupted screen continues where it stopped. The table is written by scripts/screen_table.py,
# with the oracle forager's captures and the oracle mater's matings per lifetime.
# Takes about 1 core-minute per variant and scheme at 8 x 150 (2.0 M agent-steps/s).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
base=paper
runs=8
generations=150
seed=7
stage=all
out="$root/out/sensitivity"
only=""
curves=""
sweep=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --base) base=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --generations) generations=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --stage) stage=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --curves) curves=$2; shift 2 ;;
    --sweep) sweep=$2; shift 2 ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "sensitivity.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
preset="$root/examples/survival/presets/$base.json"
[[ -f $base ]] && preset=$base
[[ -f $preset ]] || { echo "sensitivity.sh: no preset $preset" >&2; exit 2; }

build="$root/build"
if [[ ! -x $build/examples/survival ]]; then
  "$root/scripts/install-deps.sh"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target survival bounds learning_curves -j "$(nproc)"
fi
survival="$build/examples/survival"
bounds="$build/examples/bounds"
learning_curves="$build/examples/learning_curves"

# name|JSON override (merged over the base preset). "base" is the base model itself.
singles=(
  'base|{}'
  'slide|{"arena":{"contacts":"slide"}}'
  'stop|{"arena":{"contacts":"stop"}}'
  'blocked_turns|{"arena":{"blocked_step_turns":true}}'
  'cooldown_answers|{"task":{"cooldown_answers":true}}'
  'cooldown_silent|{"task":{"cooldown_answers":false}}'
  'cooldown_mating_module|{"task":{"cooldown_mating":"mating_without_mating_action"}}'
  'cooldown_world_clock|{"task":{"cooldown_clock":"world"}}'
  'cooldown_ends_with_turn|{"task":{"cooldown_carries_over":false}}'
  'alpha_unit|{"genotype":{"alpha_bound":"unit_interval"}}'
  'capture_0.05|{"arena":{"capture_distance":0.05}}'
  'capture_0.08|{"arena":{"capture_distance":0.08}}'
  'capture_0.11|{"arena":{"capture_distance":0.11}}'
  'capture_window_45|{"arena":{"capture_half_angle_deg":45}}'
  'relocate_away_0.3|{"arena":{"relocation_clearance":0.3}}'
  'occlusion|{"vision":{"occlusion":true}}'
  'falloff_geometric|{"vision":{"falloff":"geometric"}}'
  'face_visible_60|{"vision":{"face_visible_half_angle_deg":60}}'
  'tail_led_behind|{"vision":{"tail_led_visible_half_angle_deg":90}}'
  'tail_led_135|{"vision":{"tail_led_visible_half_angle_deg":135}}'
  'tail_led_all_round|{"vision":{"tail_led_visible_half_angle_deg":180}}'
  'mating_target_nearest|{"encoder":{"mating_target":"nearest"}}'
  'selector_beyond_range|{"encoder":{"selector_beyond_range_not_visible":true}}'
  'selector_distance_proportional|{"encoder":{"selector_distance":"proportional"}}'
  'step_divisor_active|{"learning":{"step_divisor":"active_features"}}'
  'special_per_tiling|{"learning":{"special_tiles":"per_tiling"}}'
  'wheel_base_0.09|{"robot":{"wheel_base":0.09}}'
  'wheel_base_0.15|{"robot":{"wheel_base":0.15}}'
  'radius_0.09|{"robot":{"body_radius":0.09,"jaw":[0.09,0],"face":[0.09,0],"tail_led":[-0.08,0],"camera":[0.07,0],"ir_port":[0.08,-0.02]}}'
  'camera_at_nose|{"robot":{"camera":[0.11,0]}}'
  'ir_port_centre|{"robot":{"ir_port":[0.10,0]}}'
  'shaping_init_0.3|{"genotype":{"shaping_init_stddev":0.3}}'
)
combos=(
  # The calibration rule's greedy path (docs/RESULTS.md): from the best candidate (slide), the other candidates
  # (blocked_turns, wheel_base_0.09, occlusion) added in the order of their single D, kept when D falls > 0.1.
  'slide+wheel_base_0.09|{"arena":{"contacts":"slide"},"robot":{"wheel_base":0.09}}'
  'slide+wheel_base_0.09+occlusion|{"arena":{"contacts":"slide"},"robot":{"wheel_base":0.09},"vision":{"occlusion":true}}'
  # Stage 5 (the rule widened): from the tail LED seen only from behind, the one candidate over it added.
  'tail_led_behind+capture_0.11|{"vision":{"tail_led_visible_half_angle_deg":90},"arena":{"capture_distance":0.11}}'
  # Earlier guesses (before the rule), kept for comparison.
  'slide+answers|{"arena":{"contacts":"slide"},"task":{"cooldown_answers":true}}'
  'slide+answers+step_active|{"arena":{"contacts":"slide"},"task":{"cooldown_answers":true},"learning":{"step_divisor":"active_features"}}'
)
case "$stage" in
  singles) variants=("${singles[@]}") ;;
  combos) variants=("${combos[@]}") ;;
  all) variants=("${singles[@]}" "${combos[@]}") ;;
  *) echo "sensitivity.sh: --stage must be singles, combos or all" >&2; exit 2 ;;
esac

if [[ -n $sweep ]]; then
  entries=()
  for entry in "${variants[@]}"; do
    name=${entry%%|*}
    if [[ -n $only && ",$only," != *",$name,"* ]]; then continue; fi
    entries+=("$entry")
  done
  /usr/bin/python3 - "$sweep" "${entries[@]}" <<'EOF'
import json, sys
points = []
for entry in sys.argv[2:]:
    name, override = entry.split("|", 1)
    points.append({"name": name, "config": json.loads(override)})
with open(sys.argv[1], "w") as f:
    json.dump({"points": points}, f, indent=1)
    f.write("\n")
EOF
  echo "sensitivity.sh: wrote ${#entries[@]} point(s) to $sweep; run them with:" >&2
  echo "  $survival --config $preset --selection both --runs $runs --generations $generations --seed $seed" \
    "--threads $(nproc) --save-every 0 --sweep $sweep --out $out" >&2
  exit 0
fi

# write_config OVERRIDE FILE: the base preset with the override merged over it (Debian's python3, standard
# library only).
write_config() {
  /usr/bin/python3 - "$preset" "$1" "$2" <<'EOF'
import json, sys
def merge(a, b):
    for k, v in b.items():
        a[k] = merge(a.get(k, {}), v) if isinstance(v, dict) else v
    return a
base = json.load(open(sys.argv[1]))
json.dump(merge(base, json.loads(sys.argv[2])), open(sys.argv[3], "w"), indent=1)
EOF
}

mkdir -p "$out"
table_args=()
for entry in "${variants[@]}"; do
  name=${entry%%|*}
  override=${entry#*|}
  if [[ -n $only && ",$only," != *",$name,"* ]]; then continue; fi
  dir="$out/$name"
  table_args+=("$name=$dir")
  config="$out/$name.json"
  if [[ -n $curves ]]; then
    write_config "$override" "$config"
    [[ -f $dir/curves/learning_curve.csv ]] ||
      "$learning_curves" --population "$curves" --config "$config" --trials 100 --seed "$seed" \
        --threads "$(nproc)" --quiet --out "$dir/curves"
    continue
  fi
  if [[ -f $dir/summary.json ]]; then
    [[ -f $dir/bounds/bounds_summary.json || ! -f $config ]] ||
      "$bounds" --config "$config" --lifetimes 200 --seed "$seed" --threads "$(nproc)" --quiet --out "$dir/bounds"
    continue
  fi
  rm -rf "$dir"
  write_config "$override" "$config"
  echo "== $name" >&2
  "$survival" --config "$config" --selection both --runs "$runs" --generations "$generations" --seed "$seed" \
    --threads "$(nproc)" --save-every 0 --quiet --out "$dir"
  "$bounds" --config "$config" --lifetimes 200 --seed "$seed" --threads "$(nproc)" --quiet --out "$dir/bounds"
done
if [[ -n $curves ]]; then
  /usr/bin/python3 "$root/scripts/curves_table.py" "${table_args[@]}" | tee "$out/curves.md"
  exit 0
fi
gens="50,100,$generations"
[[ $generations -le 100 ]] && gens="50,$generations"
/usr/bin/python3 "$root/scripts/screen_table.py" --generations "$gens" --markdown "${table_args[@]}" | tee "$out/table.md"
/usr/bin/python3 "$root/scripts/screen_table.py" --generations "$gens" "${table_args[@]}" >"$out/table.csv"
# The calibration rule's view (docs/RESULTS.md): one row per variant, sorted by D, each tested against "base".
if [[ " ${table_args[*]}" == *" base="* && $gens == *100*150* ]]; then
  /usr/bin/python3 "$root/scripts/screen_table.py" --generations "$gens" --compact base "${table_args[@]}" \
    >"$out/table_rule.md"
fi
