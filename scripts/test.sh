#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release, warnings as errors) and runs ctest.
# With --sanitize it does the same in build-asan/ with AddressSanitizer and UndefinedBehaviorSanitizer.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"

build="$root/build"
options=(-DCMAKE_BUILD_TYPE=Release)
if [[ "${1:-}" == "--sanitize" ]]; then
  build="$root/build-asan"
  options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DEMBEVO_SANITIZE=ON)
fi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$build" "${options[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
cd "$build" && ctest --output-on-failure -j "$jobs"
