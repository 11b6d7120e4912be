// transfer: Section 5 in simulation. Phase 1 evolves 4 robots for 100 generations in the 2.5 m arena; phase 2
// moves two of the subpopulations into the small arena (1.25 m x 1.75 m, 6 battery packs) and evolves them
// 100 more generations; phase 3 tests the best individual of each for one lifetime (1200 steps), 100 trials,
// with and without its evolved shaping rewards in the Q-value updates (Figure 11).
// Writes transfer.csv (one row per run, trial, robot and shaping condition) and transfer_summary.json.
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"
#include "survival/replay/replay_format.hpp"
#include "survival/replay/replay_recorder.hpp"
#include "survival/replay/replay_request.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/lifetime_evaluation.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <span>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace {

struct TrialResult {
  int matings = 0;
  int batteries = 0;
  int steps_lived = 0;
};

// The best individual of a subpopulation's last generation: most reproductive matings, then matings, then
// batteries (Section 5: "the best performing individuals").
int best_index(const std::vector<survival::AgentSummary>& agents, int robot) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(agents.size()); ++i) {
    const auto& a = agents[static_cast<std::size_t>(i)];
    if (a.robot != robot) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const auto& b = agents[static_cast<std::size_t>(best)];
    if (std::tie(a.reproductive_matings, a.matings, a.batteries) >
        std::tie(b.reproductive_matings, b.matings, b.batteries)) {
      best = i;
    }
  }
  return best;
}

// Records every step of a test lifetime: robot r is controlled by agent index[r] of phase 2's last generation
// until it dies; its energy after the step is UpdateEnergy's (Algorithm 2 line 13), as evaluate_lifetime has it.
struct TestRecording {
  survival::ReplayRecorder* recorder;
  const survival::SurvivalWorld* world;
  std::vector<int> index;
  int generation;
  double max_energy;

  void operator()(int t, std::span<const survival::SurvivalWorld::Slot> slots) const {
    std::vector<survival::ReplayController> controllers(slots.size());
    for (std::size_t r = 0; r < slots.size(); ++r) {
      const auto& s = slots[r];
      if (s.agent == nullptr) continue;  // dead: its robot stands idle
      auto& c = controllers[r];
      c.agent = s.agent;
      c.genotype = s.genotype;
      c.index = index[r];
      c.generation = generation;
      c.round = 1;
      c.time_sharing = 1;
      c.energy = embevo::updated_energy(s.energy, s.outcome.energy_delta, max_energy);
      c.died = embevo::energy_depleted(c.energy);  // Algorithm 1 lines 16-17
    }
    recorder->record(t, *world, controllers);
  }
};

// One test lifetime: each robot controlled by its own individual for N_ts x T_ts steps without time-sharing
// turns (one continuous control period), Theta = 0 at the start, energy as in evolution. With a `recorder`,
// every step goes into it, robot r's agent named by agent_index[r] of `generation`.
std::vector<TrialResult> test_lifetime(const survival::SurvivalConfig& config, const embevo::GenotypeLayout& layout,
                                       const std::vector<embevo::Genotype>& genotypes, bool shaping, std::uint64_t seed,
                                       survival::ReplayRecorder* recorder = nullptr,
                                       const std::vector<int>& agent_index = {}, int generation = 0) {
  survival::SurvivalConfig c = config;
  c.learning.shaping = shaping;
  survival::SurvivalWorld world(c, layout, seed);
  const embevo::LifetimeConfig lifetime{c.evolution.num_time_sharings * c.evolution.time_sharing_steps,
                                        c.evolution.initial_energy, c.evolution.max_energy};
  const std::span<const embevo::Genotype> g(genotypes);
  const auto records =
      recorder == nullptr
          ? embevo::evaluate_lifetime(world, g, lifetime)
          : embevo::evaluate_lifetime(world, g, lifetime,
                                      TestRecording{recorder, &world, agent_index, generation, lifetime.max_energy});
  std::vector<TrialResult> result;
  for (const auto& r : records) result.push_back({r.matings, r.task_events, r.steps_lived});
  return result;
}

struct TransferRun {
  int run = 0;
  std::uint64_t seed = 0;
  std::vector<embevo::Genotype> best;
  std::vector<std::vector<TrialResult>> with_shaping;     // [trial][robot]
  std::vector<std::vector<TrialResult>> without_shaping;  // [trial][robot]
  survival::RunResult phase1;
  survival::RunResult phase2;
  std::string replay;  // the recorded test lifetime's replay file (empty: none recorded in this run)
  std::size_t replay_frames = 0;
};

TransferRun run_transfer(const survival::SurvivalConfig& large, const survival::SurvivalConfig& small, int phase1,
                         int phase2, int trials, int run, const survival::ReplayRequest& record) {
  TransferRun t;
  t.run = run;
  t.seed = survival::run_seed(large.run.seed, run);
  const auto layout = survival::paper_genotype_layout(large.genotype);

  // Phase 1: the standard experiment, 4 robots.
  survival::SurvivalConfig c1 = large;
  c1.evolution.generations = phase1;
  t.phase1 = survival::run_evolution(c1, run);
  // The subpopulations of robots 0 and 1 as they stand after their last reported generation (robot-major).
  const auto n_carried =
      static_cast<std::size_t>(small.robots) * static_cast<std::size_t>(c1.evolution.num_virtual_agents);
  const std::vector<embevo::Genotype> carried(
      t.phase1.final_population.begin(), t.phase1.final_population.begin() + static_cast<std::ptrdiff_t>(n_carried));
  // Phase 2: two subpopulations in the small arena, from the run's second seed.
  survival::SurvivalConfig c2 = small;
  c2.evolution.generations = phase2;
  c2.run.save_every = 0;
  t.phase2 = survival::run_evolution_from_seed(c2, run, survival::transfer_phase2_seed(t.seed), nullptr, carried);
  // The best individual of each subpopulation in phase 2's last generation.
  const survival::SavedPopulation& last = t.phase2.populations.back();
  std::vector<int> best_agent;  // its index in the subpopulation
  for (int r = 0; r < small.robots; ++r) {
    const int b = best_index(last.agents, r);
    t.best.push_back(last.genotypes[static_cast<std::size_t>(b)]);
    best_agent.push_back(last.agents[static_cast<std::size_t>(b)].index);
  }
  // Phase 3: test lifetimes, the same world seeds with and without shaping; one of them recorded, if asked.
  for (int trial = 0; trial < trials; ++trial) {
    const std::uint64_t seed3 = survival::transfer_trial_seed(t.seed, trial);
    for (const bool shaping : {true, false}) {
      auto& results = shaping ? t.with_shaping : t.without_shaping;
      if (!record.enabled() || record.run != run || record.trial != trial || record.shaping != shaping) {
        results.push_back(test_lifetime(c2, layout, t.best, shaping, seed3));
        continue;
      }
      survival::SurvivalConfig tested = c2;
      tested.learning.shaping = shaping;
      survival::ReplayRecorder recorder(tested, layout);
      results.push_back(test_lifetime(c2, layout, t.best, shaping, seed3, &recorder, best_agent, last.generation));
      nlohmann::ordered_json info;
      info["program"] = "transfer";
      info["source"] = {{"run", run}, {"phase", 3}, {"trial", trial}, {"shaping", shaping}, {"seed", t.seed},
                        {"master_seed", large.run.seed}};
      info["stretch"] = {{"kind", "test_lifetime"}, {"trial", trial}, {"shaping", shaping}};
      tested.run.threads = survival::RunConfig{}.threads;  // the same file whatever --threads
      info["config"] = nlohmann::ordered_json::parse(survival::config_json(tested));
      t.replay = survival::encode_replay(recorder.finish(std::move(info)));
      t.replay_frames = recorder.frames();
    }
  }
  return t;
}

nlohmann::ordered_json mean_std_json(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m += x;
  m /= static_cast<double>(v.size());
  double s = 0.0;
  for (const double x : v) s += (x - m) * (x - m);
  return {{"mean", m}, {"std", std::sqrt(s / static_cast<double>(v.size()))}, {"n", v.size()}};
}

}  // namespace

int main(int argc, char** argv) {
  return survival::run_program("transfer", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("transfer", survival::program_description("transfer"));
    survival::define_program("transfer", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    const int phase1 = o.phase1;
    const int phase2 = o.phase2;
    const int trials = o.trials;
    const survival::SurvivalConfig config = cli.resolve();
    const survival::SurvivalConfig small = survival::small_arena(config);
    // Both phases' configurations whole (phase 2: Section 5's small arena), and what the run builds from them,
    // before any output.
    {
      survival::SurvivalConfig c1 = config;
      c1.evolution.generations = phase1;
      survival::SurvivalConfig c2 = small;
      c2.evolution.generations = phase2;
      try {
        cli.check(c1);
      } catch (const survival::ConfigError& e) {
        throw survival::ConfigError(e.key(), e.detail() + " (phase 1, --phase1 generations)", e.file());
      }
      try {
        cli.check(c2);
      } catch (const survival::ConfigError& e) {
        throw survival::ConfigError(e.key(), e.detail() + " (phase 2, in Section 5's small arena: 1.25 x 1.75 m, "
                                    "2 robots, 6 packs)", e.file());
      }
      survival::check_runnable(c1);
      survival::check_runnable(c2);
      // The replay asked for: its flags and its file, and a recorder of the tested configuration.
      survival::check_replay_options("transfer", cli, o, config);
      if (o.record.enabled()) {
        survival::SurvivalConfig tested = c2;
        tested.learning.shaping = o.record.shaping;
        const survival::ReplayRecorder probe(tested, survival::paper_genotype_layout(tested.genotype));
        (void)probe;
      }
    }
    const survival::ReplayRequest& record = o.record;
    const survival::OutputFolder out = survival::OutputFolder::open(cli.out(), cli.existing_output());
    state.started = true;
    // run.threads changes no result, so config.json records the default (as survival's does).
    survival::SurvivalConfig written = config;
    written.run.threads = survival::RunConfig{}.threads;
    survival::write_file_atomically(out / "config.json", survival::config_json(written));
    survival::create_replay_folder(record);
    const auto start = std::chrono::steady_clock::now();
    std::vector<TransferRun> runs(static_cast<std::size_t>(config.run.runs));
    std::atomic<int> next{0};
    std::mutex lock;
    std::exception_ptr failure;
    auto worker = [&]() {
      for (int i = next.fetch_add(1); i < config.run.runs; i = next.fetch_add(1)) {
        try {
          runs[static_cast<std::size_t>(i)] = run_transfer(config, small, phase1, phase2, trials, i, record);
          if (!cli.quiet()) std::fprintf(stderr, "transfer: run %d done\n", i);
        } catch (...) {
          std::lock_guard<std::mutex> guard(lock);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min(config.run.threads, config.run.runs); ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::string csv = "run,trial,robot,shaping,matings,batteries,steps_lived\n";
    std::vector<double> m_with, m_without;
    std::vector<std::vector<double>> b_with(static_cast<std::size_t>(small.robots)), b_without(b_with);
    for (const auto& t : runs) {
      for (int shaping = 1; shaping >= 0; --shaping) {
        const auto& results = shaping ? t.with_shaping : t.without_shaping;
        for (std::size_t trial = 0; trial < results.size(); ++trial) {
          for (std::size_t r = 0; r < results[trial].size(); ++r) {
            const auto& x = results[trial][r];
            char line[128];
            std::snprintf(line, sizeof line, "%d,%zu,%zu,%d,%d,%d,%d\n", t.run, trial, r, shaping, x.matings,
                          x.batteries, x.steps_lived);
            csv += line;
            (shaping ? b_with : b_without)[r].push_back(x.batteries);
          }
          // A mating involves both robots: the trial's number of matings is robot 0's count.
          (shaping ? m_with : m_without).push_back(results[trial][0].matings);
        }
      }
    }
    survival::write_file_atomically(out / "transfer.csv", csv);
    nlohmann::ordered_json summary;
    summary["program"] = "transfer";
    summary["phase1_generations"] = phase1;
    summary["phase2_generations"] = phase2;
    summary["trials_per_run"] = trials;
    summary["runs"] = config.run.runs;
    summary["master_seed"] = config.run.seed;
    summary["wall_seconds"] = wall;
    summary["matings_with_shaping"] = mean_std_json(m_with);
    summary["matings_without_shaping"] = mean_std_json(m_without);
    for (std::size_t r = 0; r < b_with.size(); ++r) {
      summary["batteries_with_shaping_CR" + std::to_string(r + 1)] = mean_std_json(b_with[r]);
      summary["batteries_without_shaping_CR" + std::to_string(r + 1)] = mean_std_json(b_without[r]);
    }
    survival::write_file_atomically(out / "transfer_summary.json", summary.dump(2) + "\n");
    if (record.enabled()) {
      const TransferRun& recorded = runs[static_cast<std::size_t>(record.run)];
      survival::write_file_atomically(record.file, recorded.replay);
      std::fprintf(stderr, "transfer: replay of %zu frames (%.2f MB) written to %s\n", recorded.replay_frames,
                   static_cast<double>(recorded.replay.size()) / 1e6, survival::printable(record.file, 300).c_str());
    }
    std::fprintf(stderr, "transfer: matings with shaping %.2f ± %.2f, without %.2f ± %.2f (%.0f s); outputs in %s\n",
                 summary["matings_with_shaping"]["mean"].get<double>(),
                 summary["matings_with_shaping"]["std"].get<double>(),
                 summary["matings_without_shaping"]["mean"].get<double>(),
                 summary["matings_without_shaping"]["std"].get<double>(), wall,
                 survival::printable(out.path().string(), 300).c_str());
    return 0;
  });
}
