#!/usr/bin/env bash
# The portable build (EMBEVO_PORTABLE_MATH, docs/math.md) with another compiler than the one that wrote its golden
# files: clang-14 here, g++ there (tests/survival/golden/portable/). Builds only what the golden-output tests need
# (test_survival_golden_output, transfer) and runs them: the survival task's outputs must be byte for byte the
# stored ones, which shows that they depend neither on the C library nor on the compiler. About a minute on 2 cores.
# Usage: tests/portable/run.sh [CXX] (default clang++-14, installed when missing).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
compiler=${1:-clang++-14}
[[ $compiler == clang++-14 ]] && "$root/scripts/install-deps.sh" --portable
build="$root/build-portable-check"
cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_BUILD_TYPE=Release -DEMBEVO_PORTABLE_MATH=ON \
  -DEMBEVO_VIEWER_TESTS=OFF -DEMBEVO_BUILD_CHECKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target test_survival_golden_output transfer
cd "$build" && ctest --output-on-failure -R "golden"
