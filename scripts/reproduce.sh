#!/usr/bin/env bash
# The paper's full protocol (docs/RESULTS.md): 20 runs x 400 generations of both selection schemes
# (Sections 4.1-4.4), the Section 5 transfer test (100 + 100 generations, 100 test lifetimes with and without
# shaping; 20 independent repetitions), then every figure. Outputs in out/paper/ and out/paper-transfer/.
# Usage: scripts/reproduce.sh [THREADS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
threads=${1:-$(nproc 2>/dev/null || echo 2)}
"$root/scripts/install-deps.sh" --figures
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j "$threads" --target survival transfer analyze
# --save-every 10: the populations every 10 generations (136 MB), for Figure 8's median of τ over all agents
# (compare_with_paper.py); the rows do not depend on it.
"$root/build/examples/survival" --selection both --runs 20 --generations 400 --threads "$threads" --seed 1 \
  --save-every 10 --out "$root/out/paper" --force
"$root/build/examples/transfer" --runs 20 --trials 100 --phase1 100 --phase2 100 --threads "$threads" --seed 1 \
  --out "$root/out/paper-transfer" --force
cp "$root/out/paper-transfer/transfer.csv" "$root/out/paper/transfer.csv"
"$root/scripts/figures.sh" "$root/out/paper" "$root/build"
