#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release, warnings as errors) and runs ctest.
# Usage: scripts/test.sh [--sanitize] [--viewer]
#   --sanitize  the same in build-asan/ with AddressSanitizer and UndefinedBehaviorSanitizer (at -O0), without the
#               replay viewer's browser tests (ctest label viewer: they test the page, not the C++) unless --viewer
#               is given too, and without the build-only checks (headers alone, packaging)
#   --viewer    also installs what the viewer's browser tests need (scripts/install-deps.sh --viewer: Chromium,
#               Node.js, puppeteer-core) and requires them to run (EMBEVO_VIEWER_TESTS=ON). Without it they run
#               when Chromium, Node.js and tests/viewer/node_modules are there, and are reported skipped otherwise.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sanitize=0
viewer=0
for option in "$@"; do
  case "$option" in
    --sanitize) sanitize=1 ;;
    --viewer) viewer=1 ;;
    *) echo "test.sh: unknown option \"$option\" (expected --sanitize or --viewer)" >&2; exit 2 ;;
  esac
done
if [[ $viewer -eq 1 ]]; then "$root/scripts/install-deps.sh" --viewer; else "$root/scripts/install-deps.sh"; fi

build="$root/build"
options=(-DCMAKE_BUILD_TYPE=Release)
ctest_options=()
if [[ $sanitize -eq 1 ]]; then
  build="$root/build-asan"
  # -O0 and line tables only (-g1): the sanitizers' stack traces keep their files and lines, and CI's budget
  # holds. Measured on 2 cores: build and tests 542 + 278 s at -O0 -g1, 845 + 121 s at -O1 -g1; the build alone
  # took about 21 min at -O2 -g with the build-only checks. Those checks (EMBEVO_BUILD_CHECKS=OFF: headers
  # alone, packaging) test how the code builds, which the Release stage has just checked.
  options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O0 -g1 -DNDEBUG" -DEMBEVO_SANITIZE=ON
    -DEMBEVO_BUILD_CHECKS=OFF)
  [[ $viewer -eq 1 ]] || ctest_options=(-LE viewer)
fi
if [[ $viewer -eq 1 ]]; then options+=(-DEMBEVO_VIEWER_TESTS=ON); else options+=(-DEMBEVO_VIEWER_TESTS=AUTO); fi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$build" "${options[@]}" >/dev/null
cmake --build "$build" -j "$jobs"
cd "$build" && ctest --output-on-failure -j "$jobs" "${ctest_options[@]}"
