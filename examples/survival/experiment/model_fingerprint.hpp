// A fingerprint of the model a build computes: a hash of what one tiny, fixed run writes (its generations.csv
// rows and saved populations). Two builds with the same fingerprint ran the same model with the same
// arithmetic on that run; a changed model, another libm or compiler flags that change a result give another.
// job.json records it, so that --resume and --merge refuse to mix runs of two builds, and survival_mpi refuses a
// rank whose build differs from rank 0's (a cluster with different nodes) — each would otherwise end in files
// that no single build writes. The run takes a few milliseconds.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/task/genotype_layout.hpp"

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

// 16 hex digits: the hash of `config`'s run 0 (its rows and its populations, as the job's files hold them).
[[nodiscard]] inline std::string fingerprint_of(const SurvivalConfig& config) {
  const RunResult r = run_evolution(config, 0);
  std::string text;
  append_generation_rows(text, r);
  const auto layout = paper_genotype_layout(config.genotype);
  for (const auto& p : r.populations) text += population_json(p, r, layout);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return hex;
}

// This build's fingerprint (of fingerprint_config()).
[[nodiscard]] inline std::string model_fingerprint() { return fingerprint_of(fingerprint_config()); }

}  // namespace survival
