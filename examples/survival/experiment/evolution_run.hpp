// One evolutionary run of the survival task (Sections 3-4): the library's scheduler (Algorithm 1) over the
// survival world, observed into the per-generation statistics of Figures 4 and 8 and the saved populations
// behind Figures 5-7 and 9.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/replay/evolution_replay.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/observer.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace survival {

// Per-agent figures of one generation (Section 4: matings, reproductive matings, battery captures, lifetime)
// and the metaparameter genes of its genotype.
struct AgentSummary {
  int robot = 0;
  int index = 0;
  int matings = 0;
  int reproductive_matings = 0;
  int batteries = 0;
  int steps_lived = 0;
  bool survived = false;
  double alpha = 0.0;
  double gamma = 0.0;
  double lambda = 0.0;
  double tau = 0.0;
};

// Mean and (population) standard deviation over the agents of a generation.
struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
};

template <class F>
MeanStd mean_std(const std::vector<AgentSummary>& agents, F&& value) {
  MeanStd r;
  if (agents.empty()) return r;
  double sum = 0.0;
  for (const auto& a : agents) sum += value(a);
  r.mean = sum / static_cast<double>(agents.size());
  double sq = 0.0;
  for (const auto& a : agents) sq += (value(a) - r.mean) * (value(a) - r.mean);
  r.std = std::sqrt(sq / static_cast<double>(agents.size()));
  return r;
}

template <class F>
double median(const std::vector<AgentSummary>& agents, F&& value) {
  if (agents.empty()) return 0.0;
  std::vector<double> v;
  v.reserve(agents.size());
  for (const auto& a : agents) v.push_back(value(a));
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One row of generations.csv: the generation's statistics over all agents of all subpopulations.
struct GenerationRow {
  int generation = 0;  // 1-based: generation 1 is the initial random population
  int agents = 0;
  MeanStd reproductive_matings;
  MeanStd matings;
  MeanStd batteries;
  double alive_fraction = 0.0;
  double steps_lived_mean = 0.0;
  MeanStd alpha;
  MeanStd gamma;
  MeanStd lambda;
  MeanStd tau;
  double tau_median = 0.0;
  std::int64_t agent_steps = 0;  // the run's total agent-steps when every robot had finished this generation
};

inline GenerationRow summarize(int generation, const std::vector<AgentSummary>& agents, std::int64_t agent_steps) {
  GenerationRow row;
  row.generation = generation;
  row.agents = static_cast<int>(agents.size());
  row.reproductive_matings = mean_std(agents, [](const AgentSummary& a) { return a.reproductive_matings; });
  row.matings = mean_std(agents, [](const AgentSummary& a) { return a.matings; });
  row.batteries = mean_std(agents, [](const AgentSummary& a) { return a.batteries; });
  row.alive_fraction = mean_std(agents, [](const AgentSummary& a) { return a.survived ? 1.0 : 0.0; }).mean;
  row.steps_lived_mean = mean_std(agents, [](const AgentSummary& a) { return a.steps_lived; }).mean;
  row.alpha = mean_std(agents, [](const AgentSummary& a) { return a.alpha; });
  row.gamma = mean_std(agents, [](const AgentSummary& a) { return a.gamma; });
  row.lambda = mean_std(agents, [](const AgentSummary& a) { return a.lambda; });
  row.tau = mean_std(agents, [](const AgentSummary& a) { return a.tau; });
  row.tau_median = median(agents, [](const AgentSummary& a) { return a.tau; });
  row.agent_steps = agent_steps;
  return row;
}

// A saved population: every genotype of one generation with its per-agent figures.
struct SavedPopulation {
  int generation = 0;  // 1-based
  std::vector<AgentSummary> agents;
  std::vector<embevo::Genotype> genotypes;  // in the order of agents
};

struct RunResult {
  int run = 0;
  std::string selection;
  std::uint64_t seed = 0;
  std::vector<GenerationRow> rows;
  std::vector<SavedPopulation> populations;
  std::int64_t agent_steps = 0;
  double wall_seconds = 0.0;
};

// Live figures of a run in progress, read by the progress line of another thread.
struct RunProgress {
  std::atomic<int> generation{0};
  std::atomic<double> reproductive_matings{0.0};
  std::atomic<std::int64_t> agent_steps{0};
};

// The generations whose populations are saved: every save_every-th, the ones Figures 5-7 show, and the last.
inline bool is_saved_generation(int generation, const SurvivalConfig& c) {
  static constexpr int figure_generations[] = {1, 10, 40, 50, 100, 200, 400};
  if (generation == c.evolution.generations) return true;
  if (c.run.save_every > 0 && generation % c.run.save_every == 0) return true;
  return std::find(std::begin(figure_generations), std::end(figure_generations), generation) !=
         std::end(figure_generations);
}

// Collects the scheduler's records into rows and saved populations.
class RunRecorder {
 public:
  // `replay`: a replay recording the run, told of each ending lifetime (replay/evolution_replay.hpp), or nullptr.
  RunRecorder(const SurvivalConfig& config, const embevo::GenotypeLayout& layout, RunResult& result,
              RunProgress* progress, EvolutionReplay* replay = nullptr)
      : config_(&config), result_(&result), progress_(progress), replay_(replay),
        alpha_(layout.segment(embevo::paper_segment::alpha).offset),
        gamma_(layout.segment(embevo::paper_segment::gamma).offset),
        lambda_(layout.segment(embevo::paper_segment::lambda).offset),
        tau_(layout.segment(embevo::paper_segment::tau).offset) {}

  void on_agent_record(const embevo::AgentRecord& r) {
    if (replay_ != nullptr) replay_->on_agent_record(r);
    const int generation = r.generation + 1;
    if (generation > config_->evolution.generations) return;  // robots that run on while others finish
    Pending& p = pending_[generation];
    const auto& g = r.genotype;
    p.agents.push_back(AgentSummary{r.robot, r.index, r.matings, r.reproductive_matings, r.task_events,
                                    r.steps_lived, r.survived, g[gene(alpha_)], g[gene(gamma_)],
                                    g[gene(lambda_)], g[gene(tau_)]});
    if (is_saved_generation(generation, *config_)) p.genotypes.push_back(g);
  }

  void on_generation_complete(const embevo::GenerationSummary& s) {
    const int generation = s.generation + 1;
    if (generation > config_->evolution.generations) return;
    auto it = pending_.find(generation);
    if (it == pending_.end()) return;
    Pending& p = it->second;
    // Records arrive robot by robot; sort so the saved order is (robot, index) whatever the timing.
    std::vector<std::size_t> order(p.agents.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::pair(p.agents[a].robot, p.agents[a].index) < std::pair(p.agents[b].robot, p.agents[b].index);
    });
    std::vector<AgentSummary> agents;
    agents.reserve(order.size());
    for (const std::size_t i : order) agents.push_back(p.agents[i]);
    result_->rows.push_back(summarize(generation, agents, s.agent_steps));
    if (!p.genotypes.empty()) {
      SavedPopulation saved{generation, agents, {}};
      for (const std::size_t i : order) saved.genotypes.push_back(std::move(p.genotypes[i]));
      result_->populations.push_back(std::move(saved));
    }
    if (progress_ != nullptr) {
      progress_->generation.store(generation, std::memory_order_relaxed);
      progress_->reproductive_matings.store(result_->rows.back().reproductive_matings.mean, std::memory_order_relaxed);
      progress_->agent_steps.store(s.agent_steps, std::memory_order_relaxed);
    }
    pending_.erase(it);
  }

 private:
  struct Pending {
    std::vector<AgentSummary> agents;
    std::vector<embevo::Genotype> genotypes;
  };
  static std::size_t gene(int offset) { return static_cast<std::size_t>(offset); }

  const SurvivalConfig* config_;
  RunResult* result_;
  RunProgress* progress_;
  EvolutionReplay* replay_;
  int alpha_;
  int gamma_;
  int lambda_;
  int tau_;
  std::map<int, Pending> pending_;
};

// The seeds of run k: the run's own seed from the master seed, then one stream for the world and one for
// the scheduler, so that a run depends on (seed, k) only.
inline std::uint64_t run_seed(std::uint64_t master, int run) {
  return embevo::derive_seed(master, static_cast<std::uint64_t>(run));
}
inline std::uint64_t world_seed(std::uint64_t run_seed_value) { return embevo::derive_seed(run_seed_value, 0); }
inline std::uint64_t evolution_seed(std::uint64_t run_seed_value) { return embevo::derive_seed(run_seed_value, 1); }

// Runs one evolutionary run to its last generation. The first generation is random (Algorithm 1 line 1) unless
// `initial_population` gives its N_sub x N_va genotypes (robot by robot), e.g. a population saved by another run.
// With a `replay`, the run is stepped one world step at a time and the replay records its stretch
// (replay/evolution_replay.hpp); the run itself, and so its results, are the same.
inline RunResult run_evolution(const SurvivalConfig& config, int run, RunProgress* progress = nullptr,
                               std::span<const embevo::Genotype> initial_population = {},
                               EvolutionReplay* replay = nullptr) {
  RunResult result;
  result.run = run;
  result.selection = config.evolution.selection == embevo::SelectionScheme::embodied ? "embodied" : "centralized";
  result.seed = run_seed(config.run.seed, run);
  const embevo::GenotypeLayout layout = embevo::paper_genotype_layout(config.genotype);
  SurvivalWorld world(config, layout, world_seed(result.seed));
  RunRecorder recorder(config, layout, result, progress, replay);
  const auto start = std::chrono::steady_clock::now();
  embevo::EmbodiedEvolution<SurvivalWorld, embevo::EnergyProportionalReproduction, RunRecorder> evolution(
      world, layout, config.evolution, evolution_seed(result.seed), {}, recorder);
  if (!initial_population.empty()) evolution.set_population(initial_population);
  if (replay == nullptr) {
    evolution.run();
  } else {
    while (!evolution.finished()) {
      replay->before_step(evolution);
      evolution.run_step();
      replay->after_step(evolution, world);
    }
  }
  result.agent_steps = evolution.agent_steps();
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace survival
