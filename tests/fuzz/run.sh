#!/usr/bin/env bash
# Builds the config fuzzer with clang-14's libFuzzer (Debian's clang-14 and libclang-rt-14-dev, installed when
# missing) and runs it for a bounded time on a copy of the seed corpus. Usage: tests/fuzz/run.sh [SECONDS]
# (default 60). Exits non-zero when the fuzzer finds an input that breaks the config oracle; the input is saved
# in build-fuzz/ (crash-*), to be committed to tests/fuzz/corpus/config/ once fixed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
seconds=${1:-60}
"$root/scripts/install-deps.sh" --fuzz
build="$root/build-fuzz"
cmake -S "$root/tests/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)"
work="$build/corpus"
rm -rf "$work" && mkdir -p "$work"
cp "$root"/tests/fuzz/corpus/config/* "$work"/
# A dictionary of every key of the seed config (the paper's full config.json) and JSON's tokens.
dict="$build/config.dict"
{
  grep -o '"[a-z_0-9]*":' "$root/tests/fuzz/corpus/config/paper_config.json" | sort -u |
    while read -r key; do printf '"%s"\n' "${key//\"/\\\"}"; done
  printf '%s\n' '"{"' '"}"' '"["' '"]"' '","' '":"' '"true"' '"false"' '"null"' '"1e400"' '"-0"' '"5e-324"' '"\\u0000"'
} >"$dict"
cd "$build"
# A fixed seed (EMBEVO_FUZZ_SEED) makes a run repeatable on one machine: what CI finds, the same command finds
# again. On failure the oracle's own line ("config oracle violated: ...") and the saved input are printed first,
# since the sanitizer's stack trace below them says only where the fuzz target aborted.
rm -f crash-* timeout-* oom-* fuzz.log
status=0
./config_fuzzer -seed="${EMBEVO_FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -dict="$dict" "$work" >fuzz.log 2>&1 || status=$?
if [[ $status -ne 0 ]]; then
  grep -a -A1 "config oracle violated" fuzz.log | cut -c1-2000 || true
  for input in crash-* timeout-* oom-*; do
    [[ -e $input ]] || continue
    echo "input $build/$input ($(wc -c <"$input") bytes), base64:"
    base64 -w0 "$input" | cut -c1-12000
    echo
  done
fi
tail -n 25 fuzz.log
exit "$status"
