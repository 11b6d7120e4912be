// Benchmarks of the survival task (Elfwing et al. 2011, Sections 3-4) on the paper's configuration
// (survival::SurvivalConfig's defaults: 4 robots, 20 virtual agents each, 3 time-sharings of 400 steps,
// embodied selection):
//   - arena_step: one EmbodiedEvolution::run_step(), i.e. one SurvivalWorld::step for all four robots under the
//     agents the scheduler assigns (Algorithm 1 lines 8-18 around Algorithm 2 and 3), plus the scheduler's
//     bookkeeping and, when a robot's generation ends, its turnover. One world step = 4 agent-steps.
//     From generation 0 (random genotypes), and from an evolved population (arena_step_evolved), whose agents
//     live longer, keep longer trace lists and mate: the bulk of a 400-generation run looks like the latter.
//   - run_evolution: a whole run (survival::run_evolution, the code the survival program runs), single thread,
//     including setup and the recorder: 3 and 10 generations, and the paper's 400 (the figure of merit).
//   - run_jobs: several independent runs on a pool of 1 or 2 threads (survival::run_jobs), wall-clock time.
// The figure of merit is agent-steps per second (one agent-step = one 240 ms step of one robot under one virtual
// agent), reported as the rate counter "agent_steps/s". A run of the paper's 400 generations is
// 400 x 4 x 20 x 1200 = 38.4 M agent-steps (plus the steps of robots that finish early and keep running).
#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace {

constexpr std::uint64_t kSeed = 1;  // the survival program's default master seed

survival::SurvivalConfig paper_config(int generations) {
  survival::SurvivalConfig config;  // the paper's values
  config.evolution.generations = generations;
  config.run.seed = kSeed;
  return config;
}

void report_agent_steps(benchmark::State& state, std::int64_t agent_steps) {
  state.counters["agent_steps/s"] = benchmark::Counter(static_cast<double>(agent_steps), benchmark::Counter::kIsRate);
  state.counters["agent_steps"] =
      benchmark::Counter(static_cast<double>(agent_steps), benchmark::Counter::kAvgIterations);
}

// ---------------------------------------------------------------------------------------------------------------
// 4. One arena step for all robots, driven as the evolution drives it. Setup (the world, 80 agents, the initial
// genotypes) is outside the timed loop; the timed steps start at generation 0 (random genotypes) and run
// through as many world steps as the time allows (a generation is 24000 world steps), turnovers included.

// Times world steps of the paper's configuration (run 0 of seed 1), from `initial` genotypes (empty: random).
void time_arena_steps(benchmark::State& state, std::span<const embevo::Genotype> initial) {
  const survival::SurvivalConfig config = paper_config(400);
  const embevo::GenotypeLayout layout = survival::paper_genotype_layout(config.genotype);
  survival::SurvivalWorld world(config, layout, survival::world_seed(survival::run_seed(kSeed, 0)));
  embevo::EmbodiedEvolution<survival::SurvivalWorld> evolution(world, layout, config.evolution,
                                                               survival::evolution_seed(survival::run_seed(kSeed, 0)));
  if (!initial.empty()) evolution.set_population(initial);
  const std::int64_t before = evolution.agent_steps();
  for (auto _ : state) {
    evolution.run_step();
  }
  benchmark::ClobberMemory();
  state.SetItemsProcessed(state.iterations());  // world steps
  report_agent_steps(state, evolution.agent_steps() - before);
}

void arena_step(benchmark::State& state) { time_arena_steps(state, {}); }

BENCHMARK(arena_step)->Unit(benchmark::kMicrosecond);

// The same from the population that run 0 of seed 1 evolved in 400 generations (the golden test's
// tests/survival/golden/evolved_population.json): about 4.5 reproductive matings per agent and generation.
void arena_step_evolved(benchmark::State& state) {
  const survival::PopulationFile evolved = survival::read_population_file(
      std::filesystem::path(EMBEVO_TESTS_DIR) / "survival" / "golden" / "evolved_population.json",
      survival::paper_genotype_layout(paper_config(400).genotype).size());
  time_arena_steps(state, evolved.genotypes);
}

BENCHMARK(arena_step_evolved)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------------------------
// 5a. A whole run of `generations` generations on one thread. Every iteration repeats the same run (run 0 of
// seed 1), so each does exactly the same work.

void run_evolution(benchmark::State& state) {
  const survival::SurvivalConfig config = paper_config(static_cast<int>(state.range(0)));
  std::int64_t agent_steps = 0;
  for (auto _ : state) {
    const survival::RunResult result = survival::run_evolution(config, 0);
    agent_steps += result.agent_steps;
    benchmark::DoNotOptimize(result.rows.data());
  }
  report_agent_steps(state, agent_steps);
}

// 3 generations are mostly random agents, many of which die before their lifetime is over; by generation 10 most
// agents survive and mate (Section 4.1: a sustainable population after about 5 generations), closer to the bulk
// of a 400-generation run.
BENCHMARK(run_evolution)->ArgName("generations")->Arg(3)->Arg(10)->Unit(benchmark::kMillisecond);
// The paper's run of 400 generations (issue 6's target: under 8 s), once per repetition.
BENCHMARK(run_evolution)->ArgName("generations")->Arg(400)->Iterations(1)->Unit(benchmark::kSecond);

// ---------------------------------------------------------------------------------------------------------------
// 5b. `runs` independent runs of 10 generations each over a pool of `threads` threads. The work happens on
// run_jobs' worker threads, so the time is wall-clock (UseRealTime) and agent_steps/s is the total throughput.
// Runs differ in length (agent-steps), so with few runs per thread the last one finishes alone: 8 runs show the
// scaling that a protocol of many runs gets.

constexpr int kJobGenerations = 10;  // as run_evolution/generations:10 (run 0 is the same run, runs 1.. other seeds)

void run_jobs(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  survival::SurvivalConfig config = paper_config(kJobGenerations);
  config.run.runs = static_cast<int>(state.range(1));
  config.run.threads = threads;
  const std::vector<survival::RunJob> jobs = survival::make_jobs(config, {std::string("embodied")});
  std::int64_t agent_steps = 0;
  for (auto _ : state) {
    const std::vector<survival::RunResult> results = survival::run_jobs(jobs, threads, /*quiet=*/true, {});
    for (const survival::RunResult& r : results) agent_steps += r.agent_steps;
    benchmark::DoNotOptimize(results.data());
  }
  report_agent_steps(state, agent_steps);
}

BENCHMARK(run_jobs)
    ->ArgNames({"threads", "runs"})
    ->Args({1, 2})
    ->Args({2, 2})
    ->Args({1, 8})
    ->Args({2, 8})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
