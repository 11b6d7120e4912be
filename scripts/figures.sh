#!/usr/bin/env bash
# Draws every figure of an output folder: analyze (the C++ analysis of the saved populations), then matplotlib.
# Usage: scripts/figures.sh OUT_DIR [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:?usage: figures.sh OUT_DIR [BUILD_DIR]}
build=${2:-$root/build}
"$root/scripts/install-deps.sh" --figures
"$build/examples/analyze" "$out"
/usr/bin/python3 "$root/scripts/plot_figures.py" "$out"
