#!/usr/bin/env bash
# Installs, from Debian's packages, whatever the build needs and is missing. Usage: install-deps.sh [--figures]
# [--viewer] [--fuzz] [--portable] [--profile]. The base set includes Debian's python3 (the analysis scripts'
# tests) and Open MPI (survival_mpi and its ctest).
# --figures adds matplotlib for the figure script; --viewer adds what the browser tests of the replay viewer need
# (tests/viewer): Debian's chromium, Node.js and npm when `node` or `npm` is missing, then the npm packages of
# tests/viewer/package-lock.json (puppeteer-core, which downloads no browser) with `npm ci`, skipped when
# node_modules already holds that lock file's packages; --fuzz adds clang-14 and its libFuzzer runtime for
# tests/fuzz/run.sh; --portable adds clang-14 for tests/portable/run.sh; --profile adds valgrind (callgrind's
# instruction counts) for scripts/scaling.sh. Uses sudo when not root; does nothing when all is there.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
packages=(cmake make g++ libeigen3-dev nlohmann-json3-dev catch2 libcli11-dev python3 openmpi-bin libopenmpi-dev)
viewer=0
for option in "$@"; do
  case "$option" in
    --figures) packages+=(python3 python3-matplotlib python3-numpy) ;;
    --viewer) viewer=1 ;;
    --fuzz) packages+=(clang-14 libclang-rt-14-dev) ;;
    --portable) packages+=(clang-14) ;;
    --profile) packages+=(valgrind) ;;
    *) echo "install-deps.sh: unknown option \"$option\"" \
         "(expected --figures, --viewer, --fuzz, --portable or --profile)" >&2
       exit 2 ;;
  esac
done
if [[ $viewer -eq 1 ]]; then
  packages+=(chromium)
  # A Node.js from elsewhere (e.g. a newer one with its own npm) is kept: Debian's would conflict with it.
  command -v node >/dev/null 2>&1 || packages+=(nodejs)
  command -v npm >/dev/null 2>&1 || packages+=(npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "installing: ${missing[*]}" >&2
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [[ $viewer -eq 1 ]]; then
  # npm ci reinstalls from scratch; a copy of the lock file it installed tells whether node_modules is current.
  dir="$root/tests/viewer"
  stamp="$dir/node_modules/.embevo-installed-lock.json"
  if ! cmp -s "$dir/package-lock.json" "$stamp" 2>/dev/null; then
    echo "installing: npm packages of tests/viewer (npm ci)" >&2
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
    cp "$dir/package-lock.json" "$stamp"
  fi
fi
