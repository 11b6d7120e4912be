// Elementary functions: the C library's (std::exp, std::log, std::sin + std::cos, std::atan2) against embevo::math's
// portable ones (include/embevo/math/elementary.hpp), one call per item on 4096 precomputed arguments in the ranges
// the library meets (softmax and RBF exponents in [-8, 0], Marsaglia's log argument in (0, 1), headings in [-pi, pi],
// camera coordinates in [-3, 3]^2), and the batch forms (batch.hpp) on the softmax's 7 exponents and on 4096.
#include <embevo/math/batch.hpp>
#include <embevo/math/elementary.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace {

constexpr std::size_t kCount = 4096;

std::vector<double> uniform(double lo, double hi, std::uint64_t seed) {
  embevo::Rng rng(seed);
  std::vector<double> v(kCount);
  for (double& x : v) x = embevo::uniform_real(rng, lo, hi);
  return v;
}

template <class F>
void unary(benchmark::State& state, double lo, double hi, F f) {
  const auto x = uniform(lo, hi, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(x[i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void libm_exp(benchmark::State& s) { unary(s, -8.0, 0.0, [](double x) { return std::exp(x); }); }
void portable_exp(benchmark::State& s) { unary(s, -8.0, 0.0, [](double x) { return embevo::math::exp(x); }); }
void libm_log(benchmark::State& s) { unary(s, 1e-9, 1.0, [](double x) { return std::log(x); }); }
void portable_log(benchmark::State& s) { unary(s, 1e-9, 1.0, [](double x) { return embevo::math::log(x); }); }
void libm_sincos(benchmark::State& s) {
  unary(s, -std::numbers::pi, std::numbers::pi, [](double x) { return std::sin(x) + std::cos(x); });
}
void portable_sincos(benchmark::State& s) {
  unary(s, -std::numbers::pi, std::numbers::pi, [](double x) {
    const auto v = embevo::math::sincos(x);
    return v.sin + v.cos;
  });
}
BENCHMARK(libm_exp);
BENCHMARK(portable_exp);
BENCHMARK(libm_log);
BENCHMARK(portable_log);
BENCHMARK(libm_sincos);
BENCHMARK(portable_sincos);

template <class F>
void binary(benchmark::State& state, F f) {
  const auto y = uniform(-3.0, 3.0, 2);
  const auto x = uniform(-3.0, 3.0, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(y[i], x[i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
void libm_atan2(benchmark::State& s) { binary(s, [](double y, double x) { return std::atan2(y, x); }); }
void portable_atan2(benchmark::State& s) { binary(s, [](double y, double x) { return embevo::math::atan2(y, x); }); }
BENCHMARK(libm_atan2);
BENCHMARK(portable_atan2);

// Batches: range(0) arguments per call, items = arguments.
void libm_exp_loop(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto x = uniform(-8.0, 0.0, 4);
  std::vector<double> out(n);
  std::size_t offset = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) out[i] = std::exp(x[offset + i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    offset = (offset + n) % (kCount - n);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
void portable_exp_batch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto x = uniform(-8.0, 0.0, 4);
  std::vector<double> out(n);
  std::size_t offset = 0;
  for (auto _ : state) {
    embevo::math::exp(std::span<const double>(x.data() + offset, n), out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    offset = (offset + n) % (kCount - n);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(libm_exp_loop)->Arg(7)->Arg(1024);
BENCHMARK(portable_exp_batch)->Arg(7)->Arg(1024);

void libm_atan2_loop(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto y = uniform(-3.0, 3.0, 5);
  const auto x = uniform(-3.0, 3.0, 6);
  std::vector<double> out(n);
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) out[i] = std::atan2(y[i], x[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
void portable_atan2_batch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto y = uniform(-3.0, 3.0, 5);
  const auto x = uniform(-3.0, 3.0, 6);
  std::vector<double> out(n);
  for (auto _ : state) {
    embevo::math::atan2(std::span<const double>(y.data(), n), std::span<const double>(x.data(), n), out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(libm_atan2_loop)->Arg(32);
BENCHMARK(portable_atan2_batch)->Arg(32);

}  // namespace

BENCHMARK_MAIN();
