#!/usr/bin/env bash
# Installs, from Debian's packages, whatever the build needs and is missing. Usage: install-deps.sh [--figures]
# [--fuzz] (--figures adds matplotlib for the figure script; --fuzz clang-14 and its libFuzzer runtime for
# tests/fuzz/run.sh). Uses sudo when not root; does nothing when all is there.
set -euo pipefail
packages=(cmake make g++ libeigen3-dev nlohmann-json3-dev catch2 libcli11-dev)
for option in "$@"; do
  case "$option" in
    --figures) packages+=(python3 python3-matplotlib python3-numpy) ;;
    --fuzz) packages+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "install-deps.sh: unknown option $option" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "installing: ${missing[*]}" >&2
sudo=""
[[ $(id -u) -ne 0 ]] && sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
