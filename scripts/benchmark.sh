#!/usr/bin/env bash
# Builds and runs the Google Benchmark harness (benchmarks/): embevo's components (tile coding, RBF potential, one
# Sarsa(lambda) step, the softmax and RBF on the portable math), the elementary functions (the C library's against
# embevo::math's), Sarsa(lambda) on Mountain Car (exact and with trace cutoffs), and the survival task (one arena
# step, whole runs, runs over threads).
#
# Usage: scripts/benchmark.sh [benchmark options...]     e.g. scripts/benchmark.sh --benchmark_filter=sarsa
#   Configures build-bench/ (Release, benchmarks on, tests and examples off), builds bench_components, bench_math,
#   bench_mountain_car and bench_survival, runs them and prints the console table; the full results (every
#   repetition, the machine context) go to out/benchmarks/<name>.json, and nproc, the CPU model and the load average
#   before and after to out/benchmarks/machine.txt. Takes about 2-3 minutes. BENCH_ONLY="components math" runs
#   only the named harnesses (default: all four).
# Environment: BENCH_MIN_TIME (seconds per benchmark and repetition, default 0.3), BENCH_REPETITIONS (default 3;
#   the table shows their mean, median, stddev and cv), JOBS (build parallelism, default nproc), BENCH_CPU (a CPU
#   number: the single-thread benchmarks run pinned to it with taskset, the thread-scaling ones unpinned; on a
#   virtual machine whose vCPUs differ in speed this makes the single-thread figures repeatable).
# Installs what the build needs and is missing (scripts/install-deps.sh, then libbenchmark-dev), through sudo when
# not root. Google Benchmark's "Library was built as DEBUG" warning refers to Debian's build of the benchmark
# library itself, not to embevo's code, which is compiled -O3 -DNDEBUG.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build-bench"
out="$root/out/benchmarks"
min_time="${BENCH_MIN_TIME:-0.3}"
repetitions="${BENCH_REPETITIONS:-3}"
jobs="${JOBS:-$(nproc 2>/dev/null || echo 2)}"

"$root/scripts/install-deps.sh"
if ! dpkg-query -W -f='${Status}' libbenchmark-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "installing: libbenchmark-dev" >&2
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends libbenchmark-dev >/dev/null
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DEMBEVO_BUILD_BENCHMARKS=ON -DEMBEVO_BUILD_TESTS=OFF \
  -DEMBEVO_BUILD_EXAMPLES=OFF >/dev/null
only="${BENCH_ONLY:-components math mountain_car survival}"
targets=()
for name in $only; do targets+=("bench_$name"); done
cmake --build "$build" --target "${targets[@]}" -j "$jobs"

mkdir -p "$out"
rm -f "$out"/*.json  # only this run's results
machine() {
  echo "nproc: $(nproc)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "load average $1: $(cut -d' ' -f1-3 /proc/loadavg)"
}
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
  machine before
} >"$out/machine.txt"
cat "$out/machine.txt"

run() {  # run NAME OUTPUT [PREFIX...] -- [OPTIONS...]
  local name=$1 output=$2
  shift 2
  local prefix=()
  while [[ $1 != -- ]]; do prefix+=("$1"); shift; done
  shift
  echo
  "${prefix[@]}" "$build/benchmarks/bench_$name" \
    --benchmark_min_time="$min_time" \
    --benchmark_repetitions="$repetitions" \
    --benchmark_display_aggregates_only=true \
    --benchmark_out="$out/$output.json" \
    --benchmark_out_format=json \
    "$@"
}
pin=()
if [[ -n ${BENCH_CPU:-} ]]; then
  echo "single-thread benchmarks pinned to CPU $BENCH_CPU" | tee -a "$out/machine.txt"
  pin=(taskset -c "$BENCH_CPU")
fi
for name in $only; do
  if [[ $name == survival && -n ${BENCH_CPU:-} ]]; then
    run survival survival "${pin[@]}" -- --benchmark_filter=-run_jobs "$@"
    run survival survival_threads -- --benchmark_filter=run_jobs "$@"
  else
    run "$name" "$name" "${pin[@]}" -- "$@"
  fi
done

echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt"
echo "results: $(ls "$out"/*.json | tr '\n' ' ')$out/machine.txt"
