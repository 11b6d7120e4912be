#!/usr/bin/env bash
# Makes docs/images/viewer.png, the README's picture of the replay viewer: records the last 1200 steps of a
# survival run of GENERATIONS (default 100) generations, seed 1, and screenshots the viewer at 1280 x 800 in
# headless Chromium (tests/viewer/screenshot.mjs; FRAME picks the frame, default: just after a mating).
# Installs what it needs (scripts/install-deps.sh --viewer) and builds survival in build/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh" --viewer
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target survival -j "$(nproc 2>/dev/null || echo 2)"
out="$root/out/viewer_screenshot"
mkdir -p "$out"
"$root/build/examples/survival" --generations "${GENERATIONS:-100}" --seed 1 --quiet --out "$out" --force \
  --record "$out/run.replay"
node "$root/tests/viewer/screenshot.mjs" "$out/run.replay" "$root/docs/images/viewer.png" ${FRAME:+"$FRAME"}
