#!/usr/bin/env bash
# The main job at a size that finishes in about a minute: installs what is missing, builds, runs `survival` with
# both selection schemes and draws the figures into out/quickstart/figures. The paper's full protocol is
# scripts/reproduce.sh.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh" --figures
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j "$jobs" --target survival analyze transfer
out="$root/out/quickstart"
"$root/build/examples/survival" --selection both --runs 4 --generations 100 --threads "$jobs" --out "$out" --force
"$root/scripts/figures.sh" "$out" "$root/build"
echo "quickstart: outputs in $out, figures in $out/figures"
