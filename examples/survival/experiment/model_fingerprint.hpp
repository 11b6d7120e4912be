// A fingerprint of the model a build computes: a hash of what one tiny, fixed run writes (its generations.csv
// rows and saved populations) and of the bits of the elementary functions the model calls, over 4096 arguments
// each (the tiny run's outputs alone were the same with the C library's functions and with embevo::math: it
// meets too few arguments, and prints 10 digits). Two builds with the same fingerprint ran the same model with
// the same arithmetic; a changed model, another libm (or glibc's variant for another CPU), the portable build
// (docs/math.md) or compiler flags that change a result give another.
// job.json records it, so that --resume and --merge refuse to mix runs of two builds, and survival_mpi refuses a
// rank whose build differs from rank 0's (a cluster with different nodes) — each would otherwise end in files
// that no single build writes. The run takes a few milliseconds.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/task/genotype_layout.hpp"

#include <embevo/math/backend.hpp>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace survival {

// 64-bit FNV-1a.
[[nodiscard]] inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = 0xcbf29ce484222325ULL) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// FNV-1a of the bits of M's exp, log, sin and cos, atan2 and pow at 4096 arguments each, spread over the ranges
// the model uses.
template <class M>
[[nodiscard]] std::uint64_t math_probe() {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  const auto mix = [&hash](double v) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xffU;
      hash *= 0x100000001b3ULL;
    }
  };
  constexpr int kArguments = 4096;
  for (int k = 0; k < kArguments; ++k) {
    const double u = (k + 0.3819660112501051) / kArguments;  // in (0, 1), no argument exactly representable
    const double x = -10.0 + 20.0 * u;
    mix(M::exp(-12.0 * u));
    mix(M::log(1e-3 + 4.0 * u));
    const auto sc = M::sincos(x);
    mix(sc.sin);
    mix(sc.cos);
    mix(M::atan2(x, 3.0 - 7.0 * u));
    mix(M::pow(0.3 + u, u));
  }
  return hash;
}

// The tiny run: the paper's model on 2 robots of 2 agents, one generation of 2 time-sharings of 200 steps.
[[nodiscard]] inline SurvivalConfig fingerprint_config() {
  SurvivalConfig c;
  c.robots = 2;
  c.evolution.num_virtual_agents = 2;
  c.evolution.generations = 2;
  c.evolution.num_time_sharings = 2;
  c.evolution.time_sharing_steps = 200;
  c.run.runs = 1;
  c.run.seed = 20111205;
  return c;
}

// 16 hex digits: the hash of `config`'s run 0 (its rows and its populations, as the job's files hold them),
// started from the hash of this build's elementary functions (math_probe of DefaultMath).
[[nodiscard]] inline std::string fingerprint_of(const SurvivalConfig& config) {
  const RunResult r = run_evolution(config, 0);
  std::string text;
  append_generation_rows(text, r);
  const auto layout = paper_genotype_layout(config.genotype);
  for (const auto& p : r.populations) text += population_json(p, r, layout);
  char hex[17];
  const std::uint64_t hash = fnv1a64(text, math_probe<embevo::DefaultMath>());
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

// This build's fingerprint (of fingerprint_config()).
[[nodiscard]] inline std::string model_fingerprint() { return fingerprint_of(fingerprint_config()); }

}  // namespace survival
