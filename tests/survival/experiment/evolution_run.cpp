// One evolutionary run of the survival task (examples/survival/experiment/evolution_run.hpp) and the thread
// pool over runs (parallel_runs.hpp): the per-generation rows, the saved populations, the seeding scheme and
// reproducibility whatever the number of threads.
//
// The tiny configuration: the paper's world and 4 robots, N_va = 3, N_ts = 3, T_ts = 50, 4 generations. A
// lifetime is 3 x 50 = 150 steps, fewer than the 401 steps an agent needs to die from E_init = 400 without a
// single capture, so nobody dies: every robot ends each generation after exactly 3 x 150 = 450 steps, the
// robots stay in step, and each generation adds 4 x 3 x 150 = 1800 agent-steps.
#include "survival/experiment/evolution_run.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/parallel_runs.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace survival;

namespace {

constexpr int kGenerations = 4;
constexpr int kAgentsPerRobot = 3;
constexpr int kLifetime = 3 * 50;
constexpr std::int64_t kAgentStepsPerGeneration = 4 * kAgentsPerRobot * kLifetime;  // 1800

SurvivalConfig tiny_config(embevo::SelectionScheme selection = embevo::SelectionScheme::embodied) {
  SurvivalConfig c;
  c.evolution.num_virtual_agents = kAgentsPerRobot;
  c.evolution.num_time_sharings = 3;
  c.evolution.time_sharing_steps = 50;
  c.evolution.generations = kGenerations;
  c.evolution.selection = selection;
  c.run.seed = 7;
  c.run.save_every = 3;  // saved: 1 (a figure's generation), 3 (every 3rd), 4 (the last); not 2
  return c;
}

bool same(const MeanStd& a, const MeanStd& b) { return a.mean == b.mean && a.std == b.std; }

bool same(const GenerationRow& a, const GenerationRow& b) {
  return a.generation == b.generation && a.agents == b.agents && same(a.reproductive_matings, b.reproductive_matings) &&
         same(a.matings, b.matings) && same(a.batteries, b.batteries) && a.alive_fraction == b.alive_fraction &&
         a.steps_lived_mean == b.steps_lived_mean && same(a.alpha, b.alpha) && same(a.gamma, b.gamma) &&
         same(a.lambda, b.lambda) && same(a.tau, b.tau) && a.tau_median == b.tau_median &&
         a.agent_steps == b.agent_steps;
}

bool same(const AgentSummary& a, const AgentSummary& b) {
  return a.robot == b.robot && a.index == b.index && a.matings == b.matings &&
         a.reproductive_matings == b.reproductive_matings && a.batteries == b.batteries &&
         a.steps_lived == b.steps_lived && a.survived == b.survived && a.alpha == b.alpha && a.gamma == b.gamma &&
         a.lambda == b.lambda && a.tau == b.tau;
}

bool same(const RunResult& a, const RunResult& b) {
  if (a.run != b.run || a.selection != b.selection || a.seed != b.seed || a.agent_steps != b.agent_steps) return false;
  if (a.rows.size() != b.rows.size() || a.populations.size() != b.populations.size()) return false;
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    if (!same(a.rows[i], b.rows[i])) return false;
  for (std::size_t p = 0; p < a.populations.size(); ++p) {
    const auto& x = a.populations[p];
    const auto& y = b.populations[p];
    if (x.generation != y.generation || x.genotypes != y.genotypes || x.agents.size() != y.agents.size()) return false;
    for (std::size_t i = 0; i < x.agents.size(); ++i)
      if (!same(x.agents[i], y.agents[i])) return false;
  }
  return true;
}

AgentSummary agent(int robot, int index, int matings, int reproductive, int batteries, int steps, bool survived,
                   double tau) {
  return AgentSummary{robot, index, matings, reproductive, batteries, steps, survived, 0.1, 0.5, 0.5, tau};
}

}  // namespace

TEST_CASE("summarize: means, population standard deviations and the median over the agents", "[evolution_run]") {
  // reproductive matings 1, 2, 3, 6: mean 3, variance ((-2)^2 + (-1)^2 + 0 + 3^2) / 4 = 14 / 4 = 3.5.
  // batteries 0, 0, 4, 4: mean 2, std 2. survived 3 of 4. tau 0.4, 0.1, 0.3, 0.2: median (0.2 + 0.3) / 2.
  const std::vector<AgentSummary> agents{agent(0, 0, 2, 1, 0, 1200, true, 0.4), agent(0, 1, 2, 2, 0, 1200, true, 0.1),
                                         agent(1, 0, 4, 3, 4, 1200, true, 0.3), agent(1, 1, 8, 6, 4, 600, false, 0.2)};
  const GenerationRow row = summarize(5, agents, 12345);
  CHECK(row.generation == 5);
  CHECK(row.agents == 4);
  CHECK(row.reproductive_matings.mean == 3.0);
  CHECK(row.reproductive_matings.std == Approx(std::sqrt(3.5)).epsilon(1e-15));
  CHECK(row.matings.mean == 4.0);                                       // (2 + 2 + 4 + 8) / 4
  CHECK(row.matings.std == Approx(std::sqrt((4.0 + 4.0 + 0.0 + 16.0) / 4.0)).epsilon(1e-15));  // sqrt(6)
  CHECK(row.batteries.mean == 2.0);
  CHECK(row.batteries.std == 2.0);
  CHECK(row.alive_fraction == 0.75);
  CHECK(row.steps_lived_mean == 1050.0);  // (3 x 1200 + 600) / 4
  CHECK(row.alpha.mean == Approx(0.1));
  CHECK(row.alpha.std == Approx(0.0).margin(1e-15));
  CHECK(row.tau.mean == Approx(0.25));
  CHECK(row.tau_median == Approx(0.25));
  CHECK(row.agent_steps == 12345);
  // An odd count takes the middle value.
  const std::vector<AgentSummary> three{agent(0, 0, 0, 0, 0, 1, true, 0.9), agent(0, 1, 0, 0, 0, 1, true, 0.0),
                                        agent(0, 2, 0, 0, 0, 1, true, 0.5)};
  CHECK(summarize(1, three, 0).tau_median == 0.5);
  // No agents: zeros, no division by zero.
  const GenerationRow empty = summarize(1, {}, 0);
  CHECK(empty.agents == 0);
  CHECK(empty.matings.mean == 0.0);
  CHECK(empty.tau_median == 0.0);
}

TEST_CASE("is_saved_generation: every save_every-th, the figures' generations and the last", "[evolution_run]") {
  SurvivalConfig c;  // 400 generations, save_every 50
  for (const int g : {1, 10, 40, 50, 100, 150, 200, 250, 300, 350, 400}) CHECK(is_saved_generation(g, c));
  for (const int g : {2, 9, 11, 39, 49, 51, 99, 101, 199, 399}) CHECK_FALSE(is_saved_generation(g, c));
  c.run.save_every = 0;
  for (const int g : {1, 10, 40, 50, 100, 200, 400}) CHECK(is_saved_generation(g, c));
  for (const int g : {150, 250, 300, 350}) CHECK_FALSE(is_saved_generation(g, c));
  c.evolution.generations = 7;
  CHECK(is_saved_generation(7, c));
  CHECK_FALSE(is_saved_generation(6, c));
}

TEST_CASE("run_evolution: one row per generation, values in range, the right populations saved", "[evolution_run]") {
  for (const auto selection : {embevo::SelectionScheme::embodied, embevo::SelectionScheme::centralized}) {
    const SurvivalConfig c = tiny_config(selection);
    const RunResult r = run_evolution(c, 0);
    const std::string name = selection == embevo::SelectionScheme::embodied ? "embodied" : "centralized";
    INFO(name);
    CHECK(r.selection == name);
    CHECK(r.run == 0);
    CHECK(r.seed == run_seed(c.run.seed, 0));
    REQUIRE(r.rows.size() == static_cast<std::size_t>(kGenerations));
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      const GenerationRow& row = r.rows[i];
      CHECK(row.generation == static_cast<int>(i) + 1);
      CHECK(row.agents == 4 * kAgentsPerRobot);
      // Nobody can die in 150 steps (see the top of the file).
      CHECK(row.alive_fraction == 1.0);
      CHECK(row.steps_lived_mean == kLifetime);
      CHECK(row.agent_steps == kAgentStepsPerGeneration * (static_cast<std::int64_t>(i) + 1));
      CHECK(row.reproductive_matings.mean >= 0.0);
      CHECK(row.reproductive_matings.mean <= row.matings.mean);
      CHECK(row.batteries.mean >= 0.0);
      CHECK(row.matings.std >= 0.0);
      CHECK(row.batteries.std >= 0.0);
      // Every mating counts for the two agents that controlled the robots, both of this generation (the robots
      // stay in step), so the generation's total is even.
      const double total = row.matings.mean * row.agents;
      CHECK(std::fmod(std::round(total), 2.0) == 0.0);
      CHECK(total == Approx(std::round(total)).margin(1e-9));
      // The metaparameter genes stay in their bounds (Section 3.5), so do their means.
      CHECK(row.alpha.mean >= 0.0);
      CHECK(row.alpha.mean <= 1.0 / 3.0);
      CHECK(row.gamma.mean >= 0.0);
      CHECK(row.gamma.mean <= 1.0);
      CHECK(row.lambda.mean >= 0.0);
      CHECK(row.lambda.mean <= 1.0);
      CHECK(row.tau.mean >= 0.0);
      CHECK(row.tau_median >= 0.0);
    }
    CHECK(r.agent_steps == kAgentStepsPerGeneration * kGenerations);

    // Populations: generations 1, 3 and 4.
    REQUIRE(r.populations.size() == 3);
    CHECK(r.populations[0].generation == 1);
    CHECK(r.populations[1].generation == 3);
    CHECK(r.populations[2].generation == 4);
    const auto layout = survival::paper_genotype_layout(c.genotype);
    for (const SavedPopulation& p : r.populations) {
      REQUIRE(p.agents.size() == static_cast<std::size_t>(4 * kAgentsPerRobot));
      REQUIRE(p.genotypes.size() == p.agents.size());
      for (std::size_t i = 0; i < p.agents.size(); ++i) {
        const AgentSummary& a = p.agents[i];
        CHECK(a.robot == static_cast<int>(i) / kAgentsPerRobot);  // ordered by (robot, index)
        CHECK(a.index == static_cast<int>(i) % kAgentsPerRobot);
        CHECK(a.survived);
        CHECK(a.steps_lived == kLifetime);
        CHECK(a.reproductive_matings <= a.matings);
        CHECK(layout.within_bounds(p.genotypes[i]));
        CHECK(a.alpha == p.genotypes[i][static_cast<std::size_t>(layout.segment("alpha").offset)]);
        CHECK(a.tau == p.genotypes[i][static_cast<std::size_t>(layout.segment("tau").offset)]);
      }
      // The row of a saved generation is the summary of its agents.
      const GenerationRow& row = r.rows[static_cast<std::size_t>(p.generation - 1)];
      CHECK(same(summarize(p.generation, p.agents, row.agent_steps), row));
    }

    // Generation 1 is the initial random population of Algorithm 1 line 1: N_sub x N_va genotypes from the
    // scheduler's global stream, robot-major, seeded as arena/random_streams.hpp and evolution/streams.hpp
    // document, written out here: master -> run 0 (index 0) -> scheduler (index 1) -> global (index 2^32).
    const std::uint64_t run0 = embevo::derive_seed(c.run.seed, 0);
    const std::uint64_t scheduler = embevo::derive_seed(run0, 1);
    embevo::Rng global(embevo::derive_seed(scheduler, std::uint64_t{1} << 32));
    for (std::size_t i = 0; i < r.populations[0].genotypes.size(); ++i) {
      CHECK(r.populations[0].genotypes[i] == layout.random(global));
    }
    // Evolution happened: the last population is not the first.
    CHECK(r.populations[2].genotypes != r.populations[0].genotypes);
  }
}

TEST_CASE("run_evolution: the same seed gives identical results, another run index others", "[evolution_run]") {
  const SurvivalConfig c = tiny_config();
  const RunResult a = run_evolution(c, 0);
  const RunResult b = run_evolution(c, 0);
  CHECK(same(a, b));
  const RunResult other_run = run_evolution(c, 1);
  CHECK(other_run.seed != a.seed);
  CHECK(other_run.populations[0].genotypes != a.populations[0].genotypes);
  SurvivalConfig d = c;
  d.run.seed = 8;
  CHECK(run_evolution(d, 0).populations[0].genotypes != a.populations[0].genotypes);
  // The three derived seeds of a run are distinct streams.
  const std::uint64_t s = run_seed(c.run.seed, 0);
  CHECK(world_seed(s) != evolution_seed(s));
  CHECK(world_seed(s) != s);
}

TEST_CASE("run_evolution: a robot that finishes early is not reported beyond the last generation",
          "[evolution_run]") {
  // With deaths (E_init = 20: dead after 21 steps without a capture) the robots turn over at different times;
  // the ones that finish first keep running, but only generations 1..G are reported, each once, complete.
  SurvivalConfig c = tiny_config();
  c.evolution.initial_energy = 20.0;
  c.evolution.generations = 3;
  const RunResult r = run_evolution(c, 0);
  REQUIRE(r.rows.size() == 3);
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    CHECK(r.rows[i].generation == static_cast<int>(i) + 1);
    CHECK(r.rows[i].agents == 4 * kAgentsPerRobot);
    CHECK(r.rows[i].alive_fraction <= 1.0);
    CHECK(r.rows[i].alive_fraction >= 0.0);
    CHECK(r.rows[i].steps_lived_mean <= kLifetime);
    if (i > 0) CHECK(r.rows[i].agent_steps > r.rows[i - 1].agent_steps);
  }
  CHECK(r.rows.back().agent_steps <= r.agent_steps);
  CHECK(r.populations.back().generation == 3);
  // Records arrived robot by robot in the order the robots finished; the saved order is (robot, index).
  for (const SavedPopulation& p : r.populations) {
    REQUIRE(p.agents.size() == static_cast<std::size_t>(4 * kAgentsPerRobot));
    for (std::size_t i = 0; i < p.agents.size(); ++i) {
      CHECK(p.agents[i].robot == static_cast<int>(i) / kAgentsPerRobot);
      CHECK(p.agents[i].index == static_cast<int>(i) % kAgentsPerRobot);
    }
  }
}

TEST_CASE("run_jobs: results in (selection, run) order and identical for 1 and 2 threads", "[evolution_run]") {
  SurvivalConfig c = tiny_config();
  c.evolution.generations = 2;
  c.run.runs = 2;
  const auto jobs = make_jobs(c, {"embodied", "centralized"});
  REQUIRE(jobs.size() == 4);
  CHECK(jobs[0].config.evolution.selection == embevo::SelectionScheme::embodied);
  CHECK(jobs[1].run == 1);
  CHECK(jobs[2].config.evolution.selection == embevo::SelectionScheme::centralized);
  CHECK(jobs[2].run == 0);

  std::vector<std::pair<std::string, int>> done;
  const auto one = run_jobs(jobs, 1, true,
                            [&](const RunJob&, const RunResult& r) { done.emplace_back(r.selection, r.run); });
  CHECK(done.size() == 4);
  const auto two = run_jobs(jobs, 2, true, nullptr);
  const auto many = run_jobs(jobs, 8, true, nullptr);  // more threads than jobs
  // Without keeping the results: the callback still sees each run whole, nothing is held.
  std::vector<RunResult> seen(jobs.size());
  const auto dropped = run_jobs(
      jobs, 2, true, [&](const RunJob& j, const RunResult& r) { seen[static_cast<std::size_t>(&j - jobs.data())] = r; },
      false);
  REQUIRE(dropped.size() == 4);
  for (const auto& r : dropped) CHECK(r.rows.empty());
  REQUIRE(one.size() == 4);
  REQUIRE(two.size() == 4);
  REQUIRE(many.size() == 4);
  const std::vector<std::pair<std::string, int>> order{{"embodied", 0}, {"embodied", 1}, {"centralized", 0},
                                                       {"centralized", 1}};
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("job " << i);
    CHECK(std::pair(one[i].selection, one[i].run) == order[i]);
    CHECK(same(one[i], two[i]));
    CHECK(same(one[i], many[i]));
    CHECK(same(one[i], seen[i]));
    CHECK(same(one[i], run_evolution(jobs[i].config, jobs[i].run)));
  }
  // The two schemes start from the same initial population (same seed, same run) and then differ.
  CHECK(one[0].populations.front().genotypes == one[2].populations.front().genotypes);
  CHECK(one[0].populations.back().genotypes != one[2].populations.back().genotypes);
}

TEST_CASE("run_jobs: an invalid configuration's exception reaches the caller", "[evolution_run]") {
  SurvivalConfig c = tiny_config();
  c.evolution.initial_energy = 600.0;  // above E_max = 500
  const auto jobs = make_jobs(c, {"embodied"});
  CHECK_THROWS_AS(run_jobs(jobs, 2, true, nullptr), std::invalid_argument);
}

namespace {

// A run with deaths (a lifetime of 3 x 150 = 450 steps outlasts E_init = 400 only with captures), so that under
// embodied selection the robots end their generations at different steps and every checkpoint falls inside
// lifetimes of other robots, with traces, cooldowns and offspring lists in use.
SurvivalConfig checkpointed_config(embevo::SelectionScheme selection) {
  SurvivalConfig c = tiny_config(selection);
  c.evolution.time_sharing_steps = 150;
  c.evolution.generations = 6;
  c.run.save_every = 2;
  return c;
}

}  // namespace

TEST_CASE("run_evolution: a run resumed from its checkpoint at any generation ends as the uninterrupted run",
          "[evolution_run][checkpoint]") {
  for (const auto selection : {embevo::SelectionScheme::embodied, embevo::SelectionScheme::centralized}) {
    const SurvivalConfig config = checkpointed_config(selection);
    const RunResult whole = run_evolution(config, 1);
    std::vector<std::pair<int, std::string>> saved;
    RunCheckpoints every{
        1, [&](int generation, const std::string& state) { saved.emplace_back(generation, state); }, ""};
    const RunResult checkpointed = run_evolution(config, 1, nullptr, {}, nullptr, &every);
    CHECK(same(checkpointed, whole));  // checkpoints change nothing
    CHECK(checkpointed.final_population == whole.final_population);
    // One checkpoint after each generation but the last: 1 .. 5.
    REQUIRE(saved.size() == 5);
    for (std::size_t k = 0; k < saved.size(); ++k) CHECK(saved[k].first == static_cast<int>(k) + 1);
    bool any_death = false;
    for (const auto& row : whole.rows) any_death = any_death || row.alive_fraction < 1.0;
    CHECK(any_death);
    for (const auto& [generation, state] : saved) {
      INFO("selection " << embevo::selection_scheme_name(selection) << ", resumed after generation " << generation);
      std::vector<std::pair<int, std::string>> later;
      RunCheckpoints resume{1, [&](int g, const std::string& s) { later.emplace_back(g, s); }, state};
      const RunResult resumed = run_evolution(config, 1, nullptr, {}, nullptr, &resume);
      CHECK(same(resumed, whole));
      CHECK(resumed.final_population == whole.final_population);
      // The checkpoint was taken as the generation completed: its agent-steps are that generation's row's.
      CHECK(resumed.resumed_agent_steps == whole.rows[static_cast<std::size_t>(generation - 1)].agent_steps);
      CHECK(resumed.computed_agent_steps() == whole.agent_steps - resumed.resumed_agent_steps);
      // The resumed run keeps checkpointing from where it was, and its whole state at each later checkpoint is
      // the uninterrupted run's, byte for byte but the first 8 (the wall time so far): nothing was lost or
      // restored differently, even where the results would not show it for a while.
      REQUIRE(later.size() == saved.size() - static_cast<std::size_t>(generation));
      for (const auto& [g, s] : later) {
        const std::string& uninterrupted = saved[static_cast<std::size_t>(g - 1)].second;
        CHECK(s.size() == uninterrupted.size());
        CHECK(s.compare(8, std::string::npos, uninterrupted, 8, std::string::npos) == 0);
      }
    }
  }
}

TEST_CASE("run_evolution: a checkpoint of another configuration or a damaged one is refused",
          "[evolution_run][checkpoint]") {
  const SurvivalConfig config = checkpointed_config(embevo::SelectionScheme::embodied);
  std::string state;
  RunCheckpoints save{3, [&](int, const std::string& s) { state = s; }, ""};
  (void)run_evolution(config, 0, nullptr, {}, nullptr, &save);
  REQUIRE(!state.empty());
  SurvivalConfig more_agents = config;
  more_agents.evolution.num_virtual_agents = 4;
  RunCheckpoints resume{0, {}, state};
  CHECK_THROWS_WITH(run_evolution(more_agents, 0, nullptr, {}, nullptr, &resume),
                    Catch::Contains("EmbodiedEvolution agents: the saved state is of another configuration"));
  RunCheckpoints cut{0, {}, state.substr(0, state.size() - 1)};
  CHECK_THROWS_WITH(run_evolution(config, 0, nullptr, {}, nullptr, &cut), Catch::Contains("ends early"));
  RunCheckpoints longer{0, {}, state + "x"};
  CHECK_THROWS_WITH(run_evolution(config, 0, nullptr, {}, nullptr, &longer), Catch::Contains("left over"));
}
