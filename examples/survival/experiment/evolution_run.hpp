// One evolutionary run of the survival task (Sections 3-4): the library's scheduler (Algorithm 1) over the
// survival world, observed into the per-generation statistics of Figures 4 and 8 and the saved populations
// behind Figures 5-7 and 9.
#pragma once

#include "survival/arena/random_streams.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/replay/evolution_replay.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/checkpoint/state_stream.hpp>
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
#include <utility>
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
  std::vector<embevo::Genotype> final_population;  // the evolved N_sub x N_va genotypes, robot-major
  std::int64_t agent_steps = 0;
  std::int64_t resumed_agent_steps = 0;  // of agent_steps, those done before the checkpoint the run resumed from
  double wall_seconds = 0.0;
  // The agent-steps this process computed (the rates of the progress line and summary.json count only those).
  [[nodiscard]] std::int64_t computed_agent_steps() const noexcept { return agent_steps - resumed_agent_steps; }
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
        alpha_(layout.segment(paper_segment::alpha).offset),
        gamma_(layout.segment(paper_segment::gamma).offset),
        lambda_(layout.segment(paper_segment::lambda).offset),
        tau_(layout.segment(paper_segment::tau).offset) {}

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

  // The rows and populations the run has so far and the generations still pending, for checkpoints
  // (embevo::CheckpointableObserver); load_state restores them into the result this recorder fills.
  void save_state(embevo::StateWriter& out) const {
    out.put_span(std::span<const GenerationRow>(result_->rows));
    out.put<std::uint64_t>(result_->populations.size());
    for (const SavedPopulation& p : result_->populations) {
      out.put(p.generation);
      save_agents(out, p.agents, p.genotypes);
    }
    out.put<std::uint64_t>(pending_.size());
    for (const auto& [generation, p] : pending_) {
      out.put(generation);
      save_agents(out, p.agents, p.genotypes);
    }
  }
  void load_state(embevo::StateReader& in) {
    const auto generations = static_cast<std::size_t>(config_->evolution.generations);
    in.get_vector(result_->rows, generations, "RunRecorder rows");
    result_->populations.resize(in.get_count(generations, "RunRecorder populations"));
    for (SavedPopulation& p : result_->populations) {
      in.get_into(p.generation, "RunRecorder populations");
      load_agents(in, p.agents, p.genotypes);
    }
    pending_.clear();
    const std::size_t pending = in.get_count(generations, "RunRecorder pending");
    for (std::size_t k = 0; k < pending; ++k) {
      const int generation = in.get<int>("RunRecorder pending");
      Pending& p = pending_[generation];
      load_agents(in, p.agents, p.genotypes);
    }
  }

 private:
  static void save_agents(embevo::StateWriter& out, const std::vector<AgentSummary>& agents,
                          const std::vector<embevo::Genotype>& genotypes) {
    out.put<std::uint64_t>(agents.size());
    for (const AgentSummary& a : agents) {  // field by field: no padding bytes written
      for (const int v : {a.robot, a.index, a.matings, a.reproductive_matings, a.batteries, a.steps_lived}) out.put(v);
      out.put(a.survived);
      for (const double v : {a.alpha, a.gamma, a.lambda, a.tau}) out.put(v);
    }
    out.put<std::uint64_t>(genotypes.size());
    for (const auto& g : genotypes) out.put_span(std::span<const double>(g));
  }
  static void load_agents(embevo::StateReader& in, std::vector<AgentSummary>& agents,
                          std::vector<embevo::Genotype>& genotypes) {
    constexpr std::size_t limit = std::size_t{1} << 24;
    agents.resize(in.get_count(limit, "RunRecorder agents"));
    for (AgentSummary& a : agents) {
      for (int* v : {&a.robot, &a.index, &a.matings, &a.reproductive_matings, &a.batteries, &a.steps_lived}) {
        in.get_into(*v, "RunRecorder agents");
      }
      in.get_into(a.survived, "RunRecorder agents");
      for (double* v : {&a.alpha, &a.gamma, &a.lambda, &a.tau}) in.get_into(*v, "RunRecorder agents");
    }
    genotypes.resize(in.get_count(limit, "RunRecorder genotypes"));
    for (auto& g : genotypes) in.get_vector(g, limit, "RunRecorder genotype");
  }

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

// Checkpoints of one run (experiment/run_checkpoint.hpp keeps them in files): every `every` completed
// generations (before the last), `save(generation, state)` receives the run's whole state between two steps; a
// run given `resume` (such a state) continues from it instead of from its start, with the same results.
struct RunCheckpoints {
  int every = 0;  // 0: no checkpoints
  std::function<void(int generation, const std::string& state)> save;
  std::string resume;  // "": from the start
};

// The seeds of run k (run_seed, then world_seed and evolution_seed) are in arena/random_streams.hpp.

// Runs one evolutionary run to its last generation from the run's own seed `seed` (the world's and the scheduler's
// seeds are derived from it). The first generation is random (Algorithm 1 line 1) unless `initial_population`
// gives its N_sub x N_va genotypes (robot by robot), e.g. a population saved by another run. With a `replay`, the
// run is stepped one world step at a time and the replay records its stretch (replay/evolution_replay.hpp); the
// run itself, and so its results, are the same.
inline RunResult run_evolution_from_seed(const SurvivalConfig& config, int run, std::uint64_t seed,
                                         RunProgress* progress = nullptr,
                                         std::span<const embevo::Genotype> initial_population = {},
                                         EvolutionReplay* replay = nullptr,
                                         const RunCheckpoints* checkpoints = nullptr) {
  RunResult result;
  result.run = run;
  result.selection = std::string(embevo::selection_scheme_name(config.evolution.selection));
  result.seed = seed;
  const embevo::GenotypeLayout layout = paper_genotype_layout(config.genotype);
  SurvivalWorld world(config, layout, world_seed(result.seed));
  RunRecorder recorder(config, layout, result, progress, replay);
  const auto start = std::chrono::steady_clock::now();
  embevo::EmbodiedEvolution<SurvivalWorld, embevo::EnergyProportionalReproduction, RunRecorder> evolution(
      world, layout, config.evolution, evolution_seed(result.seed), {}, recorder);
  if (!initial_population.empty()) evolution.set_population(initial_population);
  double earlier_seconds = 0.0;  // a resumed run's wall time before its checkpoint
  const auto elapsed = [&] {
    return earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (checkpoints != nullptr && !checkpoints->resume.empty()) {
    embevo::StateReader in(checkpoints->resume);
    in.get_into(earlier_seconds, "run state");
    evolution.load_state(in);
    in.expect_end("run state");
    result.resumed_agent_steps = evolution.agent_steps();
  }
  if (replay == nullptr && checkpoints != nullptr && checkpoints->every > 0) {
    const int every = checkpoints->every;
    embevo::EvolutionResult evolved = evolution.run([&](int generation, std::int64_t /*agent_steps*/) {
      if (generation % every != 0 || generation >= config.evolution.generations) return;
      embevo::StateWriter out;
      out.put(elapsed());
      evolution.save_state(out);
      checkpoints->save(generation, out.bytes());
    });
    result.final_population = std::move(evolved.final_population);
  } else if (replay == nullptr) {
    embevo::EvolutionResult evolved = evolution.run();
    result.final_population = std::move(evolved.final_population);
  } else {
    while (!evolution.finished()) {
      replay->before_step(evolution);
      evolution.run_step();
      replay->after_step(evolution, world);
    }
    const auto evolved = evolution.final_population();
    result.final_population.assign(evolved.begin(), evolved.end());
  }
  result.agent_steps = evolution.agent_steps();
  result.wall_seconds = elapsed();
  return result;
}

// Run k of the master seed config.run.seed: run_evolution_from_seed with run_seed(config.run.seed, k).
inline RunResult run_evolution(const SurvivalConfig& config, int run, RunProgress* progress = nullptr,
                               std::span<const embevo::Genotype> initial_population = {},
                               EvolutionReplay* replay = nullptr, const RunCheckpoints* checkpoints = nullptr) {
  return run_evolution_from_seed(config, run, run_seed(config.run.seed, run), progress, initial_population, replay,
                                 checkpoints);
}

}  // namespace survival
