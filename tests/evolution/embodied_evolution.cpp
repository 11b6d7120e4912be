#include <embevo/evolution/embodied_evolution.hpp>

#include "support/mock_world.hpp"
#include "support/section35_layout.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <type_traits>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using embevo::AgentRecord;
using embevo::EmbodiedEvolution;
using embevo::EmbodiedEvolutionConfig;
using embevo::Genotype;
using embevo::GenotypeLayout;
using embevo::GenerationSummary;
using embevo::SelectionScheme;
using embevo::StepOutcome;

namespace {

// Four genes drawn from U[0, 1): every random genotype is identifiable by its values.
GenotypeLayout small_layout() {
  GenotypeLayout layout;
  layout.add("g", 4, embevo::UniformInit{0.0, 1.0});
  return layout;
}

// N_va = 3, N_ts = 2, T_ts = 5: a generation without deaths lasts 3 x 2 x 5 = 30 steps.
EmbodiedEvolutionConfig small_config() {
  EmbodiedEvolutionConfig c;
  c.num_virtual_agents = 3;
  c.num_time_sharings = 2;
  c.time_sharing_steps = 5;
  c.generations = 5;
  return c;
}

struct StoredRecord {
  int robot, index, generation, matings, reproductive_matings, task_events, steps_lived;
  bool survived;
  double final_energy, reward_sum;
  Genotype genotype;
  bool operator==(const StoredRecord&) const = default;
};

struct RecordingObserver {
  std::vector<StoredRecord> records;
  std::vector<GenerationSummary> summaries;

  void on_agent_record(const AgentRecord& r) {
    records.push_back({r.robot, r.index, r.generation, r.matings, r.reproductive_matings, r.task_events,
                       r.steps_lived, r.survived, r.final_energy, r.reward_sum, r.genotype});
  }
  void on_generation_complete(const GenerationSummary& s) { summaries.push_back(s); }

  [[nodiscard]] const StoredRecord& find(int robot, int index, int generation) const {
    for (const auto& r : records) {
      if (r.robot == robot && r.index == index && r.generation == generation) return r;
    }
    FAIL("no record for robot " << robot << " agent " << index << " generation " << generation);
    return records.front();
  }
};

// Reproductive iff E > threshold (deterministic, draws nothing).
struct ThresholdReproduction {
  double threshold = 450.0;
  template <embevo::RandomEngine64 G>
  bool operator()(double energy, double /*max_energy*/, G& /*rng*/) const noexcept {
    return energy > threshold;
  }
};

// Records the (E, E_max) it is called with; always reproductive.
struct RecordingReproduction {
  std::vector<std::pair<double, double>>* calls = nullptr;
  template <embevo::RandomEngine64 G>
  bool operator()(double energy, double max_energy, G& /*rng*/) const {
    calls->emplace_back(energy, max_energy);
    return true;
  }
};

template <class Reproduction = embevo::EnergyProportionalReproduction>
using Evo = EmbodiedEvolution<mock::World, Reproduction, RecordingObserver>;

// Index of the agent of robot r whose mock id is `id`, or -1.
template <class E>
int index_of(const E& evo, int r, int id) {
  for (int n = 0; n < evo.config().num_virtual_agents; ++n) {
    if (evo.agent(r, n).id == id) return n;
  }
  return -1;
}

int find_in(std::span<const Genotype> list, const Genotype& g) {
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (list[k] == g) return static_cast<int>(k);
  }
  return -1;
}

// Mating between robots a and b reported by both sides.
void mate(int robot, int a, int b, StepOutcome& out) {
  if (robot == a) out.mating_partner = b;
  if (robot == b) out.mating_partner = a;
}

}  // namespace

TEST_CASE("the configuration defaults are the paper's (Sections 3.5 and 3.6)") {
  const EmbodiedEvolutionConfig c;
  CHECK(c.num_virtual_agents == 20);
  CHECK(c.num_time_sharings == 3);
  CHECK(c.time_sharing_steps == 400);
  CHECK(c.initial_energy == 400.0);
  CHECK(c.max_energy == 500.0);
  CHECK(c.generations == 400);
  CHECK(c.selection == SelectionScheme::embodied);
  CHECK(c.genetic_operators.crossover_probability == 1.0);
  CHECK(c.genetic_operators.mutation_probability == 0.1);
  CHECK(c.centralized.elite_fraction == 0.1);
  CHECK(c.centralized.tournament_size == 2);
}

TEST_CASE("an invalid configuration is rejected with a message naming the field") {
  mock::World world(2);
  const auto rejects = [&](EmbodiedEvolutionConfig c, const char* field) {
    INFO(field);
    CHECK_THROWS_AS(Evo<>(world, small_layout(), c, 1), std::invalid_argument);
    CHECK_THROWS_WITH(Evo<>(world, small_layout(), c, 1), Catch::Contains(field));
  };
  auto c = small_config();
  c.num_virtual_agents = 0;
  rejects(c, "num_virtual_agents");
  c = small_config();
  c.num_time_sharings = 0;
  rejects(c, "num_time_sharings");
  c = small_config();
  c.time_sharing_steps = -1;
  rejects(c, "time_sharing_steps");
  c = small_config();
  c.generations = 0;
  rejects(c, "generations");
  c = small_config();
  c.max_energy = 0.0;
  rejects(c, "max_energy");
  c = small_config();
  c.max_energy = std::nan("");
  rejects(c, "max_energy");
  c = small_config();
  c.initial_energy = 501.0;  // above E_max = 500
  rejects(c, "initial_energy");
  c = small_config();
  c.initial_energy = -1.0;
  rejects(c, "initial_energy");
  c = small_config();
  c.genetic_operators.mutation_probability = 1.5;
  rejects(c, "mutation_probability");
  c = small_config();
  c.selection = SelectionScheme::centralized;
  c.centralized.tournament_size = 7;  // more than N_sub x N_va = 6
  rejects(c, "tournament_size");
  c = small_config();
  c.selection = SelectionScheme::centralized;
  c.centralized.elite_fraction = 1.5;
  rejects(c, "elite_fraction");
  c = small_config();
  c.centralized.tournament_size = 7;  // ignored under embodied selection
  CHECK_NOTHROW(Evo<>(world, small_layout(), c, 1));

  mock::World no_robots(0);
  CHECK_THROWS_WITH(Evo<>(no_robots, small_layout(), small_config(), 1), Catch::Contains("num_robots"));
  CHECK_THROWS_WITH(Evo<>(world, GenotypeLayout{}, small_config(), 1), Catch::Contains("gene"));
}

TEST_CASE("every live agent gets N_ts time-sharings of T_ts consecutive steps, a fresh order each round") {
  mock::World world(2);
  Evo<> evo(world, small_layout(), small_config(), 3);
  // One generation: 3 agents x 2 rounds x 5 steps = 30 steps.
  for (int t = 0; t < 29; ++t) evo.run_step();
  CHECK(evo.generation(0) == 0);
  CHECK(evo.generation(1) == 0);
  evo.run_step();
  CHECK(evo.generation(0) == 1);
  CHECK(evo.generation(1) == 1);
  CHECK(world.wrong_slot_counts == 0);
  CHECK(world.stale_outcomes == 0);

  for (int r = 0; r < 2; ++r) {
    INFO("robot " << r);
    std::vector<int> slot_owner;  // agent id of each of the 6 time-sharings
    for (long step = 1; step <= 30; ++step) {
      const mock::Entry& e = world.at(step, r);
      REQUIRE(e.agent_id >= 0);
      const bool starts_slot = (step - 1) % 5 == 0;
      CHECK(e.first_step == starts_slot);  // first_step exactly at the first step of each time-sharing
      if (starts_slot) {
        slot_owner.push_back(e.agent_id);
      } else {
        CHECK(e.agent_id == world.at(step - 1, r).agent_id);  // T_ts consecutive steps
      }
    }
    // Each round (time-sharings 0-2 and 3-5) is a permutation of the robot's three agents.
    for (int round = 0; round < 2; ++round) {
      std::set<int> seen(slot_owner.begin() + 3 * round, slot_owner.begin() + 3 * round + 3);
      CHECK(seen == std::set<int>{evo.agent(r, 0).id, evo.agent(r, 1).id, evo.agent(r, 2).id});
    }
    for (int n = 0; n < 3; ++n) {
      CHECK(evo.agent(r, n).steps == 10);       // N_ts x T_ts = 2 x 5
      CHECK(evo.agent(r, n).first_steps == 2);  // N_ts
      CHECK(evo.agent(r, n).lifetimes == 2);    // begin_lifetime at generations 0 and 1
      CHECK(evo.agent(r, n).lifetime_genotype == evo.subpopulation(r)[static_cast<std::size_t>(n)]);
    }
  }
  for (const auto& rec : evo.observer().records) {
    CHECK(rec.steps_lived == 10);
    CHECK(rec.survived);
    CHECK(rec.final_energy == 390.0);  // 400 - 10 x 1
  }
  CHECK(evo.agent_steps() == 60);
  CHECK(evo.world_steps() == 30);
}

TEST_CASE("each round's order is a fresh uniformly random permutation of the live agents") {
  mock::World world(1);
  auto c = small_config();
  c.time_sharing_steps = 1;  // one step per time-sharing: the log is the order itself
  c.generations = 600;
  Evo<> evo(world, small_layout(), c, 11);
  evo.run();
  REQUIRE(world.steps() == 600 * 6);
  std::map<std::array<int, 3>, int> counts;
  int repeated = 0;  // round 2 in the same order as round 1
  for (int g = 0; g < 600; ++g) {
    std::array<std::array<int, 3>, 2> rounds{};
    for (int round = 0; round < 2; ++round) {
      for (int k = 0; k < 3; ++k) rounds[round][k] = world.at(g * 6 + round * 3 + k + 1, 0).agent_id;
      auto sorted = rounds[round];
      std::sort(sorted.begin(), sorted.end());
      REQUIRE(sorted == std::array<int, 3>{0, 1, 2});
      ++counts[rounds[round]];
    }
    repeated += rounds[0] == rounds[1] ? 1 : 0;
  }
  // 1200 rounds over 3! = 6 orders, 200 expected each; 5 degrees of freedom: P(chi2 > 20.52) = 0.001.
  REQUIRE(counts.size() == 6);
  double chi2 = 0.0;
  for (const auto& [order, count] : counts) chi2 += (count - 200.0) * (count - 200.0) / 200.0;
  CHECK(chi2 < 20.52);
  // Same order twice: binomial(600, 1/6), mean 100, sd 9.1; a reused order would give 600.
  CHECK(repeated > 60);
  CHECK(repeated < 140);
}

TEST_CASE("an agent that dies hands control to the next agent at once and is never scheduled again") {
  mock::World world(1);
  // The agent of step 3 (the first of round 1) gets -1000: E = 400 - 1 - 1 - 1000 = -602 < 0, it dies.
  world.script = [](long step, int, const mock::World::Slot&, StepOutcome& out) {
    if (step == 3) out.energy_delta = -1000.0;
  };
  Evo<> evo(world, small_layout(), small_config(), 5);
  for (int t = 0; t < 4; ++t) evo.run_step();
  const int dead_id = world.at(3, 0).agent_id;
  // Step 4: another agent, on its first time-sharing step.
  CHECK(world.at(4, 0).agent_id != dead_id);
  CHECK(world.at(4, 0).first_step);
  CHECK_FALSE(evo.alive(0, index_of(evo, 0, dead_id)));
  // The generation now lasts 3 + 2 x (2 x 5) = 23 steps.
  for (int t = 4; t < 22; ++t) evo.run_step();
  CHECK(evo.generation(0) == 0);
  evo.run_step();
  CHECK(evo.generation(0) == 1);
  for (long step = 4; step <= 23; ++step) CHECK(world.at(step, 0).agent_id != dead_id);
  // Round 2 (steps 14..23): the two survivors, 5 steps each.
  std::map<int, int> round2;
  for (long step = 14; step <= 23; ++step) ++round2[world.at(step, 0).agent_id];
  CHECK(round2.size() == 2);
  for (const auto& [id, steps] : round2) CHECK(steps == 5);

  const auto& obs = evo.observer();
  REQUIRE(obs.records.size() == 3);
  for (const auto& rec : obs.records) {
    CHECK(rec.generation == 0);
    if (rec.index == index_of(evo, 0, dead_id)) {  // agent objects persist across generations
      CHECK_FALSE(rec.survived);
      CHECK(rec.steps_lived == 3);
      CHECK(rec.final_energy == -602.0);
    } else {
      CHECK(rec.survived);
      CHECK(rec.steps_lived == 10);
      CHECK(rec.final_energy == 390.0);
    }
  }
}

TEST_CASE("paper defaults: an agent without energy gains dies in its 401st step (E < 0, not E <= 0)") {
  mock::World world(4);  // -1 per step, no captures
  Evo<> evo(world, support::section35_layout(), EmbodiedEvolutionConfig{}, 1);
  // E after 400 steps = 0 (alive); step 401 -> -1 (dead, 1 step into its second time-sharing).
  // A generation: 20 agents x 401 steps = 8020 steps.
  for (int t = 0; t < 8019; ++t) evo.run_step();
  CHECK(evo.generation(0) == 0);
  evo.run_step();
  for (int r = 0; r < 4; ++r) CHECK(evo.generation(r) == 1);
  const auto& obs = evo.observer();
  REQUIRE(obs.records.size() == 80);
  for (const auto& rec : obs.records) {
    CHECK(rec.steps_lived == 401);
    CHECK_FALSE(rec.survived);
    CHECK(rec.final_energy == -1.0);
    CHECK(rec.genotype.size() == 51);
  }
  REQUIRE(obs.summaries.size() == 1);
  CHECK(obs.summaries[0].agents == 80);
  CHECK(obs.summaries[0].steps_lived == 80 * 401);
  CHECK(obs.summaries[0].agent_steps == 4 * 8020);
}

TEST_CASE("robots turn over their generations asynchronously") {
  mock::World world(2);
  // Robot 0's agents die in their first step: its generation lasts 3 steps; robot 1's lasts 30.
  world.script = [](long, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (robot == 0) out.energy_delta = -1000.0;
  };
  auto c = small_config();
  c.generations = 20;
  Evo<> evo(world, small_layout(), c, 9);
  for (int t = 0; t < 29; ++t) evo.run_step();
  CHECK(evo.generation(0) == 9);  // floor(29 / 3)
  CHECK(evo.generation(1) == 0);
  CHECK(evo.observer().summaries.empty());  // generation 0 is not complete in robot 1 yet
  evo.run_step();
  CHECK(evo.generation(0) == 10);
  CHECK(evo.generation(1) == 1);
  REQUIRE(evo.observer().summaries.size() == 1);  // generation 0 complete in every robot
  CHECK(evo.observer().summaries[0].agents == 6);
  CHECK(evo.observer().summaries[0].survivors == 3);
  CHECK(evo.completed_generations() == 1);
  for (long step = 1; step <= 30; ++step) CHECK(world.at(step, 0).first_step);  // 1-step time-sharings
  for (const auto& rec : evo.observer().records) {
    if (rec.robot != 0) continue;
    CHECK(rec.steps_lived == 1);
    CHECK(rec.final_energy == -600.0);  // 400 - 1000
  }
}

TEST_CASE("a reproductive mating appends two offspring to the agent's own list; each side decides for itself") {
  auto c = small_config();
  SECTION("always reproductive: two offspring per mating on both sides") {
    mock::World world(2);
    world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
      if (step == 2 || step == 4 || step == 7) mate(robot, 0, 1, out);
    };
    Evo<embevo::AlwaysReproduce> evo(world, small_layout(), c, 2);
    for (int t = 0; t < 10; ++t) evo.run_step();
    CHECK(evo.offspring(0).size() == 6);  // 3 matings x 2
    CHECK(evo.offspring(1).size() == 6);
  }
  SECTION("asymmetric: only the side with E > 450 reproduces") {
    mock::World world(2);
    world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
      if (step == 1 && robot == 0) out.energy_delta = 200.0;  // E = min(600, 500) = 500
      if (step >= 2 && step <= 4) mate(robot, 0, 1, out);     // robot 0: E = 499, 498, 497; robot 1: 398..396
    };
    Evo<ThresholdReproduction> evo(world, small_layout(), c, 2);
    for (int t = 0; t < 10; ++t) evo.run_step();
    CHECK(evo.offspring(0).size() == 6);
    CHECK(evo.offspring(1).size() == 0);
    for (int t = 10; t < 30; ++t) evo.run_step();
    const auto& obs = evo.observer();
    const int a0 = index_of(evo, 0, world.at(2, 0).agent_id);
    const int a1 = index_of(evo, 1, world.at(2, 1).agent_id);
    CHECK(obs.find(0, a0, 0).matings == 3);
    CHECK(obs.find(0, a0, 0).reproductive_matings == 3);
    CHECK(obs.find(1, a1, 0).matings == 3);
    CHECK(obs.find(1, a1, 0).reproductive_matings == 0);
    // The other agents never mated.
    int others = 0;
    for (const auto& rec : obs.records) {
      if ((rec.robot == 0 && rec.index == a0) || (rec.robot == 1 && rec.index == a1)) continue;
      CHECK(rec.matings == 0);
      ++others;
    }
    CHECK(others == 4);
  }
}

TEST_CASE("reproductive_matings(r, n): the current generation's reproductive matings so far, reset at its end") {
  auto c = small_config();
  mock::World world(2);
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (step == 1 && robot == 0) out.energy_delta = 200.0;  // robot 0: E = 500, reproductive under the threshold
    if (step >= 2 && step <= 4) mate(robot, 0, 1, out);
  };
  Evo<ThresholdReproduction> evo(world, small_layout(), c, 2);
  for (int t = 0; t < 2; ++t) evo.run_step();  // world steps 1 and 2 (the mock counts from 1): one mating
  const int a0 = index_of(evo, 0, world.at(2, 0).agent_id);
  const int a1 = index_of(evo, 1, world.at(2, 1).agent_id);
  CHECK(evo.reproductive_matings(0, a0) == 1);
  CHECK(evo.reproductive_matings(1, a1) == 0);  // E <= 450: mated, not reproductive
  for (int t = 2; t < 4; ++t) evo.run_step();  // steps 3 and 4
  CHECK(evo.reproductive_matings(0, a0) == 3);
  CHECK(evo.reproductive_matings(1, a1) == 0);
  for (int n = 0; n < c.num_virtual_agents; ++n) {
    if (n != a0) CHECK(evo.reproductive_matings(0, n) == 0);
  }
  for (int t = 4; t < 30; ++t) evo.run_step();  // a generation is 30 steps: robot 0 starts its second
  REQUIRE(evo.generation(0) == 1);
  CHECK(evo.observer().find(0, a0, 0).reproductive_matings == 3);
  for (int n = 0; n < c.num_virtual_agents; ++n) CHECK(evo.reproductive_matings(0, n) == 0);
}

TEST_CASE("the energy is capped at E_max and ReprodCond sees the energy after this step's update") {
  mock::World world(2);
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (step == 1 && robot == 0) out.energy_delta = 1000.0;
    if (step == 1) mate(robot, 0, 1, out);
  };
  std::vector<std::pair<double, double>> calls;
  Evo<RecordingReproduction> evo(world, small_layout(), small_config(), 4, RecordingReproduction{&calls});
  evo.run_step();
  // Robot 0: min(400 + 1000, 500) = 500; robot 1: 400 - 1 = 399. Called in robot order.
  REQUIRE(calls.size() == 2);
  CHECK(calls[0] == std::pair{500.0, 500.0});
  CHECK(calls[1] == std::pair{399.0, 500.0});
  evo.run_step();
  CHECK(world.at(2, 0).energy == 500.0);  // the energy the world sees before step 2
  CHECK(world.at(2, 1).energy == 399.0);
  CHECK(world.at(2, 0).max_energy == 500.0);
  for (int t = 2; t < 30; ++t) evo.run_step();
  // The agent of step 1 on robot 0: 500 after step 1, then 9 more steps at -1 -> 491.
  const auto& rec = evo.observer().find(0, index_of(evo, 0, world.at(1, 0).agent_id), 0);
  CHECK(rec.final_energy == 491.0);
  CHECK(rec.matings == 1);
  CHECK(calls.size() == 2);  // the outcome is reset before every step: no stale matings
  CHECK(world.stale_outcomes == 0);
}

TEST_CASE("the new subpopulation is drawn from O without replacement, uniformly") {
  mock::World world(2);
  // Matings in the first 10 steps of every 30-step generation: |O| = 20 per robot, none in the last step.
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if ((step - 1) % 30 < 10) mate(robot, 0, 1, out);
  };
  auto c = small_config();
  c.generations = 200;
  c.genetic_operators.mutation_probability = 1.0;  // every offspring distinct
  c.genetic_operators.mutation_stddev = 1.0;
  Evo<embevo::AlwaysReproduce> evo(world, small_layout(), c, 21);
  std::array<std::array<int, 20>, 2> picked{};  // how often each position of O was picked
  for (int g = 0; g < 200; ++g) {
    for (int t = 0; t < 29; ++t) evo.run_step();
    std::array<std::vector<Genotype>, 2> list;
    for (int r = 0; r < 2; ++r) {
      list[r].assign(evo.offspring(r).begin(), evo.offspring(r).end());
      REQUIRE(list[r].size() == 20);
    }
    evo.run_step();
    for (int r = 0; r < 2; ++r) {
      REQUIRE(evo.generation(r) == g + 1);
      CHECK(evo.offspring(r).empty());  // O <- [] at the new generation
      std::set<int> positions;
      for (const Genotype& genotype : evo.subpopulation(r)) {
        const int k = find_in(list[r], genotype);
        REQUIRE(k >= 0);  // every new genotype is a potential offspring of O
        positions.insert(k);
        ++picked[r][static_cast<std::size_t>(k)];
      }
      REQUIRE(positions.size() == 3);  // three distinct entries: without replacement
    }
  }
  // 600 picks per robot over 20 positions, 30 expected each; 19 degrees of freedom: P(chi2 > 43.82) = 0.001.
  for (int r = 0; r < 2; ++r) {
    double chi2 = 0.0;
    for (const int count : picked[r]) chi2 += (count - 30.0) * (count - 30.0) / 30.0;
    CHECK(chi2 < 43.82);
  }
}

TEST_CASE("when |O| < N_va the rest of the new subpopulation is random genotypes") {
  mock::World world(2);
  // One mating at the first step of every generation: |O| = 2 with N_va = 5 (generation = 5 x 2 x 5 = 50).
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if ((step - 1) % 50 == 0) mate(robot, 0, 1, out);
  };
  auto c = small_config();
  c.num_virtual_agents = 5;
  Evo<embevo::AlwaysReproduce> evo(world, small_layout(), c, 8);
  for (int g = 0; g < 3; ++g) {
    for (int t = 0; t < 49; ++t) evo.run_step();
    const std::vector<Genotype> list(evo.offspring(0).begin(), evo.offspring(0).end());
    const std::vector<Genotype> old(evo.subpopulation(0).begin(), evo.subpopulation(0).end());
    REQUIRE(list.size() == 2);
    evo.run_step();
    REQUIRE(evo.generation(0) == g + 1);
    std::set<int> from_list;
    int random = 0;
    for (const Genotype& genotype : evo.subpopulation(0)) {
      const int k = find_in(list, genotype);
      if (k >= 0) {
        from_list.insert(k);
        continue;
      }
      ++random;
      CHECK(find_in(old, genotype) < 0);
      REQUIRE(genotype.size() == 4);
      for (const double gene : genotype) {  // drawn from the layout's U[0, 1)
        CHECK(gene >= 0.0);
        CHECK(gene < 1.0);
      }
    }
    CHECK(from_list.size() == 2);  // both offspring used
    CHECK(random == 3);            // N_va - |O| = 5 - 2
  }
  SECTION("no offspring at all: a fresh random subpopulation") {
    mock::World lonely(1);
    Evo<embevo::AlwaysReproduce> solo(lonely, small_layout(), small_config(), 8);
    const std::vector<Genotype> old(solo.subpopulation(0).begin(), solo.subpopulation(0).end());
    for (int t = 0; t < 30; ++t) solo.run_step();
    REQUIRE(solo.generation(0) == 1);
    for (const Genotype& genotype : solo.subpopulation(0)) CHECK(find_in(old, genotype) < 0);
  }
}

TEST_CASE("G_rec is the genotype of the agent controlling the partner robot in that step") {
  auto c = small_config();
  c.genetic_operators.mutation_probability = 0.0;  // offspring are pure crossovers of the two parents
  // One-point crossover at a cut in 1..3: child 1 starts with the own gene, child 2 with the received one, and
  // at every gene the two children hold the two parents' genes.
  const auto check_children = [](std::span<const Genotype> children, const Genotype& own, const Genotype& received) {
    REQUIRE(children.size() == 2);
    CHECK(children[0][0] == own[0]);
    CHECK(children[1][0] == received[0]);
    for (std::size_t k = 0; k < own.size(); ++k) {
      CHECK(std::minmax(children[0][k], children[1][k]) == std::minmax(own[k], received[k]));
    }
  };
  SECTION("mid-generation, in the second time-sharing") {
    mock::World world(2);
    world.log_genotypes = true;
    world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
      if (step == 7) mate(robot, 0, 1, out);
    };
    Evo<embevo::AlwaysReproduce> evo(world, small_layout(), c, 13);
    for (int t = 0; t < 7; ++t) evo.run_step();
    const Genotype& own = world.at(7, 0).genotype;
    const Genotype& received = world.at(7, 1).genotype;
    REQUIRE(find_in(evo.subpopulation(1), received) == index_of(evo, 1, world.at(7, 1).agent_id));
    check_children(evo.offspring(0), own, received);
    check_children(evo.offspring(1), received, own);
  }
  SECTION("the partner robot turns over in the same step: its old genotype is received") {
    mock::World world(2);
    world.log_genotypes = true;
    // Robot 1's agents die in their first step, so robot 1 ends generation 0 in step 3, when it mates.
    world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
      if (robot == 1) out.energy_delta = -1000.0;
      if (step == 3) mate(robot, 0, 1, out);
    };
    Evo<embevo::AlwaysReproduce> evo(world, small_layout(), c, 17);
    for (int t = 0; t < 3; ++t) evo.run_step();
    REQUIRE(evo.generation(1) == 1);
    const Genotype& received = world.at(3, 1).genotype;
    CHECK(find_in(evo.subpopulation(1), received) < 0);  // gone from robot 1 after its turnover
    check_children(evo.offspring(0), world.at(3, 0).genotype, received);
  }
}

TEST_CASE("the reproduction frequency follows p_mate = E / E_max (Eq. 11)") {
  auto c = small_config();
  c.time_sharing_steps = 50;  // generation: 3 x 2 x 50 = 300 steps
  c.generations = 10;
  const auto script = [](long, int robot, const mock::World::Slot&, StepOutcome& out) { mate(robot, 0, 1, out); };
  const auto fraction = [&](double initial_energy, std::uint64_t seed) {
    mock::World world(2, 0.0);  // constant energy
    world.script = script;
    auto cc = c;
    cc.initial_energy = initial_energy;
    Evo<> evo(world, small_layout(), cc, seed);
    evo.run();
    std::int64_t matings = 0;
    std::int64_t reproductive = 0;
    for (const auto& s : evo.observer().summaries) {
      matings += s.matings;
      reproductive += s.reproductive_matings;
    }
    REQUIRE(matings == 2 * 3000);  // both robots mate in each of the 3000 steps
    return static_cast<double>(reproductive) / static_cast<double>(matings);
  };
  // Binomial(6000, p): sd = sqrt(p(1-p)/6000) = 0.0052 for p = 0.8 or 0.2; tolerance 0.02 (about 4 sd).
  CHECK(fraction(400.0, 31) == Approx(0.8).margin(0.02));
  CHECK(fraction(100.0, 32) == Approx(0.2).margin(0.02));

  SECTION("with energy falling by 1 per step") {
    // One agent per robot, 3 x 100 steps: E after step t is 400 - t, so the expected number of reproductive
    // matings per lifetime is sum_{t=1..300} (400 - t) / 500 = (120000 - 45150) / 500 = 149.7, variance
    // sum p(1-p). 20 generations x 2 robots.
    mock::World world(2);
    world.script = script;
    auto cc = c;
    cc.num_virtual_agents = 1;
    cc.num_time_sharings = 3;
    cc.time_sharing_steps = 100;
    cc.generations = 20;
    Evo<> evo(world, small_layout(), cc, 33);
    evo.run();
    double variance = 0.0;
    for (int t = 1; t <= 300; ++t) variance += (400.0 - t) / 500.0 * (1.0 - (400.0 - t) / 500.0);
    std::int64_t reproductive = 0;
    for (const auto& rec : evo.observer().records) reproductive += rec.reproductive_matings;
    REQUIRE(evo.observer().records.size() == 40);
    CHECK(std::abs(static_cast<double>(reproductive) - 40 * 149.7) < 4.0 * std::sqrt(40 * variance));
  }
}

TEST_CASE("centralized selection: robots wait idle, all turn over together, elites survive") {
  mock::World world(2);
  // N_va = 5, N_sub = 2: 10 agents, round(0.1 x 10) = 1 elite.
  // Robot 0's agents die in the 2nd step of a time-sharing: its generation is 5 x 2 = 10 steps; robot 1's is
  // 5 x 2 x 5 = 50. Robot 1 reports matings with robot 0 in steps 1-3 (E = 399..397, not reproductive under
  // E > 450); robot 0 reports one in step 3, its second agent's first step, with E = min(400 + 200, 500) = 500:
  // the fittest agent has 1 reproductive mating out of 1, not the one with 3 matings.
  world.script = [](long step, int robot, const mock::World::Slot& slot, StepOutcome& out) {
    if (robot == 0 && !slot.first_step) out.energy_delta = -1000.0;
    if (robot == 0 && step == 3) {
      out.energy_delta = 200.0;
      out.mating_partner = 1;
    }
    if (robot == 1 && step <= 3) out.mating_partner = 0;
  };
  auto c = small_config();
  c.num_virtual_agents = 5;
  c.selection = SelectionScheme::centralized;
  c.genetic_operators.mutation_probability = 1.0;  // every non-elite genotype is changed
  c.genetic_operators.mutation_stddev = 1.0;
  c.generations = 3;
  Evo<ThresholdReproduction> evo(world, small_layout(), c, 41);
  const std::vector<Genotype> old(evo.population().begin(), evo.population().end());
  for (int t = 0; t < 49; ++t) evo.run_step();
  CHECK(evo.generation(0) == 0);
  CHECK(evo.generation(1) == 0);
  CHECK(evo.controlling_agent(0) == -1);
  for (long step = 11; step <= 49; ++step) CHECK(world.at(step, 0).agent_id == -1);  // idle, waiting
  for (long step = 1; step <= 49; ++step) CHECK(world.at(step, 1).agent_id >= 0);
  CHECK(evo.agent_steps() == 10 + 49);
  CHECK(evo.observer().summaries.empty());
  evo.run_step();
  CHECK(evo.generation(0) == 1);
  CHECK(evo.generation(1) == 1);
  evo.run_step();
  CHECK(world.at(51, 0).agent_id >= 0);  // both start generation 1 together
  CHECK(world.at(51, 0).first_step);
  CHECK(world.at(51, 1).first_step);
  CHECK(evo.offspring(0).empty());
  CHECK(evo.offspring(1).empty());

  const auto& obs = evo.observer();
  REQUIRE(obs.summaries.size() == 1);
  CHECK(obs.summaries[0].matings == 4);
  CHECK(obs.summaries[0].reproductive_matings == 1);
  const int elite_index = index_of(evo, 0, world.at(3, 0).agent_id);
  const auto& elite = obs.find(0, elite_index, 0);
  CHECK(elite.reproductive_matings == 1);
  CHECK(elite.steps_lived == 2);
  CHECK_FALSE(elite.survived);
  CHECK(obs.find(1, index_of(evo, 1, world.at(1, 1).agent_id), 0).matings == 3);
  // The elite's genotype passes unchanged, once; every other genotype was recombined and mutated.
  int elite_copies = 0;
  for (const Genotype& genotype : evo.population()) {
    if (genotype == elite.genotype) {
      ++elite_copies;
    } else {
      CHECK(find_in(old, genotype) < 0);
    }
  }
  CHECK(elite_copies == 1);

  evo.run();
  CHECK(evo.generation(0) == 3);
  CHECK(evo.generation(1) == 3);
  CHECK(obs.records.size() == 30);
  CHECK(obs.summaries.size() == 3);
  CHECK(evo.world_steps() == 150);
  for (int r = 0; r < 2; ++r) {
    const auto final_pop = evo.final_subpopulation(r);
    REQUIRE(final_pop.size() == 5);
    CHECK(std::equal(final_pop.begin(), final_pop.end(), evo.subpopulation(r).begin()));
  }
}

TEST_CASE("observer: one record per agent and counted generation, summaries in order, finished robots run on") {
  mock::World world(2);
  // Robot 0's agents die at once (3-step generations); robot 1's live 30 steps. Captures: robot 1 reports a
  // task event and reward 0.5 every 10th step.
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (robot == 0) out.energy_delta = -1000.0;
    if (robot == 1 && step % 10 == 0) {
      out.task_events = 1;
      out.reward = 0.5;
    }
  };
  auto c = small_config();
  c.generations = 3;
  Evo<> evo(world, small_layout(), c, 51);
  std::vector<std::pair<int, std::int64_t>> progress;
  evo.run([&](int generations, std::int64_t steps) { progress.emplace_back(generations, steps); });
  REQUIRE(evo.finished());
  // Robot 1 needs 3 x 30 = 90 steps; robot 0 kept running meanwhile: 90 / 3 = 30 generations.
  CHECK(evo.world_steps() == 90);
  CHECK(evo.agent_steps() == 180);
  CHECK(evo.generation(1) == 3);
  CHECK(evo.generation(0) == 30);
  CHECK(progress == std::vector<std::pair<int, std::int64_t>>{{1, 60}, {2, 120}, {3, 180}});

  const auto& obs = evo.observer();
  CHECK(obs.records.size() == 3 * 2 * 3);  // generations x N_sub x N_va: robot 0's later ones not reported
  REQUIRE(obs.summaries.size() == 3);
  for (int g = 0; g < 3; ++g) {
    const GenerationSummary& s = obs.summaries[static_cast<std::size_t>(g)];
    CHECK(s.generation == g);
    CHECK(s.agents == 6);
    CHECK(s.survivors == 3);                  // robot 1's
    CHECK(s.steps_lived == 3 * 1 + 3 * 10);   // robot 0: 1 step each; robot 1: 10 each
    CHECK(s.task_events == 3);                // steps 10, 20, 30 of each 30-step generation of robot 1
    CHECK(s.reward_sum == 1.5);
    CHECK(s.final_energy_sum == 3 * -600.0 + 3 * 390.0);
    CHECK(s.agent_steps == 60 * (g + 1));
    CHECK(s.mean_task_events() == 0.5);
    CHECK(s.survival_rate() == 0.5);
  }
  for (const auto& rec : obs.records) {
    CHECK(rec.generation < 3);
    CHECK(rec.reward_sum == 0.5 * rec.task_events);
  }
  // Robot 1 finished last: its final subpopulation is its current one. Robot 0's was saved 27 generations ago.
  const auto final1 = evo.final_subpopulation(1);
  REQUIRE(final1.size() == 3);
  CHECK(std::equal(final1.begin(), final1.end(), evo.subpopulation(1).begin()));
  const auto final0 = evo.final_subpopulation(0);
  REQUIRE(final0.size() == 3);
  CHECK_FALSE(std::equal(final0.begin(), final0.end(), evo.subpopulation(0).begin()));
}

TEST_CASE("runs are deterministic in the seed") {
  std::map<std::uint64_t, std::vector<int>> controllers;  // agent ids in the world's log, per seed
  const auto records = [&](std::uint64_t seed) {
    mock::World world(3);
    world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
      if (step % 4 == 0) mate(robot, 0, 1, out);
      if (step % 7 == 0 && robot == 2) out.energy_delta = -150.0;
      if (step % 5 == 0 && robot == 1) out.energy_delta = 100.0;
    };
    auto c = small_config();
    c.generations = 4;
    Evo<> evo(world, small_layout(), c, seed);
    evo.run();
    std::vector<int>& ids = controllers[seed];
    ids.clear();
    for (const auto& entry : world.log) ids.push_back(entry.agent_id);
    return evo.observer().records;
  };
  const auto a = records(123);
  const std::vector<int> order_a = controllers[123];
  CHECK(a.size() == 4 * 3 * 3);
  CHECK(a == records(123));
  CHECK(controllers[123] == order_a);
  CHECK_FALSE(a == records(124));
  // The robots' own streams (time-sharing orders) depend on the seed too, not only the initial genotypes.
  CHECK_FALSE(controllers[124] == order_a);
}

TEST_CASE("set_population replaces the initial genotypes robot-major and restarts generation 0") {
  mock::World world(2);
  auto c = small_config();
  Evo<> evo(world, small_layout(), c, 5);
  const int n_va = c.num_virtual_agents;
  std::vector<Genotype> given;
  for (int i = 0; i < 2 * n_va; ++i) {
    given.push_back(Genotype(static_cast<std::size_t>(small_layout().size()), 100.0 + i));
  }
  evo.set_population(given);
  for (int r = 0; r < 2; ++r) {
    for (int n = 0; n < n_va; ++n) {
      // Robot r's agent n holds population[r * N_va + n], and begin_lifetime saw it.
      CHECK(evo.subpopulation(r)[static_cast<std::size_t>(n)] == given[static_cast<std::size_t>(r * n_va + n)]);
      CHECK(evo.agent(r, n).lifetime_genotype == given[static_cast<std::size_t>(r * n_va + n)]);
    }
  }
  CHECK_THROWS_WITH(evo.set_population(std::vector<Genotype>(1)), Catch::Contains("N_sub x N_va"));
  evo.run_step();
  CHECK_THROWS_WITH(evo.set_population(given), Catch::Contains("before the first step"));
}

TEST_CASE("set_population rejects a gene outside its segment's bounds, or NaN, naming it, and changes nothing") {
  mock::World world(2);
  GenotypeLayout layout;
  layout.add("w", 2, embevo::GaussianInit{0.0, 0.1}).add("alpha", 1, embevo::UniformInit{0.0, 0.5},
                                                         embevo::Bounds::both(0.0, 0.5));
  auto c = small_config();
  Evo<> evo(world, layout, c, 5);
  const std::vector<Genotype> before(evo.population().begin(), evo.population().end());
  std::vector<Genotype> given(6, Genotype{0.0, 0.0, 0.25});
  given[4][2] = 0.75;  // alpha above 0.5
  CHECK_THROWS_AS(evo.set_population(given), std::invalid_argument);
  CHECK_THROWS_WITH(evo.set_population(given), Catch::Contains("genotype 4") && Catch::Contains("gene 2") &&
                                                   Catch::Contains("'alpha'") && Catch::Contains("0.75") &&
                                                   Catch::Contains("[0, 0.5]"));
  given[4][2] = 0.5;   // on the bound: accepted below
  given[1][0] = std::nan("");
  CHECK_THROWS_WITH(evo.set_population(given), Catch::Contains("genotype 1") && Catch::Contains("'w'") &&
                                                   Catch::Contains("nan"));
  CHECK(std::equal(before.begin(), before.end(), evo.population().begin()));  // nothing replaced
  given[1][0] = -3.0;  // unbounded
  CHECK_NOTHROW(evo.set_population(given));
  CHECK(evo.subpopulation(0)[1] == Genotype{-3.0, 0.0, 0.25});  // population[1]: robot 0's agent 1
  CHECK(evo.subpopulation(1)[1] == Genotype{0.0, 0.0, 0.5});    // population[4]: robot 1's agent 1
}

TEST_CASE("the world's reports are checked in every build: no self-mating, no partner beyond the robots, no NaN") {
  const auto run_with = [](mock::World::Script script) {
    mock::World world(3);
    world.script = std::move(script);
    Evo<embevo::AlwaysReproduce> evo(world, small_layout(), small_config(), 9);
    evo.run_step();  // step 1: fine
    const int n = evo.controlling_agent(0);
    const double energy = evo.energy(0, n);
    std::string message;
    try {
      evo.run_step();  // step 2: the script's bad report
    } catch (const std::logic_error& e) {
      message = e.what();
    }
    // Nothing of the scheduler changed: the same agent, its energy, no mating counted, O empty.
    CHECK(evo.controlling_agent(0) == n);
    CHECK(evo.energy(0, n) == energy);
    CHECK(evo.offspring(0).empty());
    CHECK(evo.agent_steps() == 3);
    return message;
  };
  CHECK_THAT(run_with([](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
               if (step == 2 && robot == 0) out.mating_partner = 0;
             }),
             Catch::Contains("robot 0") && Catch::Contains("mating_partner 0") &&
                 Catch::Contains("cannot mate with itself"));
  CHECK_THAT(run_with([](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
               if (step == 2 && robot == 0) out.mating_partner = 3;  // 3 robots: 0..2
             }),
             Catch::Contains("mating_partner 3") && Catch::Contains("expected -1 or a robot index (0..2)"));
  CHECK_THAT(run_with([](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
               if (step == 2 && robot == 0) out.mating_partner = -2;
             }),
             Catch::Contains("mating_partner -2"));
  CHECK_THAT(run_with([](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
               if (step == 2 && robot == 0) out.energy_delta = std::nan("");
             }),
             Catch::Contains("robot 0") && Catch::Contains("NaN energy_delta"));
  // A NaN reported by a later robot is found before robot 0's (valid) mating with robot 1 is counted.
  CHECK_THAT(run_with([](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
               if (step == 2) mate(robot, 0, 1, out);
               if (step == 2 && robot == 2) out.energy_delta = std::nan("");
             }),
             Catch::Contains("robot 2"));
  // +-infinity are numbers: +inf caps at E_max, -inf kills.
  mock::World world(2);
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (step == 1) out.energy_delta = robot == 0 ? std::numeric_limits<double>::infinity()
                                                 : -std::numeric_limits<double>::infinity();
  };
  Evo<> evo(world, small_layout(), small_config(), 2);
  const int n0 = evo.controlling_agent(0);
  const int n1 = evo.controlling_agent(1);
  evo.run_step();
  CHECK(evo.energy(0, n0) == 500.0);  // min(400 + inf, E_max = 500)
  CHECK_FALSE(evo.alive(1, n1));
}

TEST_CASE("a mating with an idle robot is an error of the world (centralized selection)") {
  // Robot 1 dies at once in every lifetime, so it is idle while robot 0 still runs; then robot 0 reports it.
  mock::World world(2);
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (robot == 1) out.energy_delta = -1000.0;
    if (robot == 0 && step == 5) out.mating_partner = 1;
  };
  auto c = small_config();
  c.selection = SelectionScheme::centralized;
  Evo<> evo(world, small_layout(), c, 4);
  for (int t = 0; t < 4; ++t) evo.run_step();  // robot 1's three agents died in steps 1-3
  REQUIRE(evo.controlling_agent(1) == -1);
  CHECK_THROWS_WITH(evo.run_step(), Catch::Contains("mating_partner 1") && Catch::Contains("that robot is idle"));
}

TEST_CASE("make_agent and begin_lifetime get the agent's id; begin_generation marks each robot's generations") {
  mock::World world(2);
  world.script = [](long, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (robot == 1) out.energy_delta = -200.0;  // robot 1's agents die in their 3rd step: its generations are short
  };
  auto c = small_config();
  c.generations = 2;
  Evo<> evo(world, small_layout(), c, 6);
  for (int r = 0; r < 2; ++r) {
    for (int n = 0; n < 3; ++n) {
      CHECK(evo.agent(r, n).made_as == embevo::AgentId{r, n});
      CHECK(evo.agent(r, n).lifetime_id == embevo::AgentId{r, n});
      CHECK(evo.agent(r, n).id == 3 * r + n);  // made robot-major
    }
  }
  REQUIRE(world.generation_starts.size() == 2);
  CHECK(world.generation_starts[0].robot == 0);
  CHECK(world.generation_starts[0].generation == 0);
  CHECK(world.generation_starts[1].robot == 1);
  evo.run();
  // Robot 1's generation lasts 3 agents x 3 steps = 9 steps (asynchronous), robot 0's 30: robot 1 starts its
  // generations 1, 2, 3 after steps 9, 18, 27, and robot 0 its generation 1 after step 30 (then 2 at 60).
  std::vector<std::pair<int, long>> robot1;
  std::vector<std::pair<int, long>> robot0;
  for (const auto& s : world.generation_starts) (s.robot == 1 ? robot1 : robot0).push_back({s.generation, s.at_step});
  CHECK(robot0 == std::vector<std::pair<int, long>>{{0, 0}, {1, 30}, {2, 60}});
  REQUIRE(robot1.size() >= 4);
  CHECK(robot1[1] == std::pair<int, long>{1, 9});
  CHECK(robot1[2] == std::pair<int, long>{2, 18});
  CHECK(robot1[3] == std::pair<int, long>{3, 27});
  for (int n = 0; n < 3; ++n) CHECK(evo.agent(1, n).lifetime_id == embevo::AgentId{1, n});
}

TEST_CASE("run() returns the evolved population: final_population(), robot-major, and the counters") {
  mock::World world(2);
  world.script = [](long step, int robot, const mock::World::Slot&, StepOutcome& out) {
    if (step % 3 == 0) mate(robot, 0, 1, out);
  };
  auto c = small_config();
  c.generations = 3;
  Evo<embevo::AlwaysReproduce> evo(world, small_layout(), c, 8);
  CHECK(evo.final_population().empty());  // not finished
  const embevo::EvolutionResult result = evo.run();
  REQUIRE(result.final_population.size() == 6);
  CHECK(result.num_robots == 2);
  CHECK(result.num_virtual_agents == 3);
  CHECK(result.agent_steps == evo.agent_steps());
  CHECK(result.world_steps == evo.world_steps());
  REQUIRE(evo.final_population().size() == 6);
  for (int r = 0; r < 2; ++r) {
    const auto sub = evo.final_subpopulation(r);
    REQUIRE(sub.size() == 3);
    CHECK(std::equal(sub.begin(), sub.end(), result.subpopulation(r).begin()));
    CHECK(std::equal(sub.begin(), sub.end(), evo.final_population().begin() + 3 * r));
  }
}

namespace {
// An agent that cannot be moved: the scheduler keeps its agents in a std::vector, so the concept refuses it.
struct PinnedAgent {
  PinnedAgent() = default;
  PinnedAgent(const PinnedAgent&) = delete;
  PinnedAgent(PinnedAgent&&) = delete;
};
struct PinnedWorld {
  using Agent = PinnedAgent;
  [[nodiscard]] int num_robots() const { return 1; }
  Agent make_agent(embevo::AgentId) { return {}; }
  void begin_lifetime(Agent&, const Genotype&, embevo::AgentId) {}
  void step(std::span<embevo::RobotSlot<Agent>>) {}
};
}  // namespace

TEST_CASE("the EmbodiedWorld concept requires a movable Agent") {
  STATIC_REQUIRE(embevo::EmbodiedWorld<mock::World>);
  STATIC_REQUIRE_FALSE(embevo::EmbodiedWorld<PinnedWorld>);
}

TEST_CASE("an observer without a placeholder ReprodCond(): the default Eq. 11, the observer's type deduced") {
  mock::World world(2);
  auto c = small_config();
  c.generations = 2;
  int summaries = 0;
  auto observer = embevo::make_observer([](const AgentRecord&) {}, [&](const GenerationSummary&) { ++summaries; });
  EmbodiedEvolution evo(world, small_layout(), c, 3, observer);
  STATIC_REQUIRE(std::is_same_v<std::remove_cvref_t<decltype(evo.reproduction())>,
                                embevo::EnergyProportionalReproduction>);
  (void)evo.run();
  CHECK(summaries == 2);  // generations 0 and 1
  // The same run as with the condition given explicitly: the same final population.
  mock::World world2(2);
  EmbodiedEvolution explicit_evo(world2, small_layout(), c, 3, embevo::EnergyProportionalReproduction{}, observer);
  (void)explicit_evo.run();
  CHECK(std::equal(evo.final_population().begin(), evo.final_population().end(),
                   explicit_evo.final_population().begin(), explicit_evo.final_population().end()));
}

namespace {

// A world with state of its own, for the checkpoint test: each robot's engine decides captures (an energy gain
// that grows with the agent's first gene) and matings with the next robot; each agent counts its steps and keeps
// a running sum of what it was paid, which feeds its energy change: a state lost or restored wrongly changes the
// energies, and so the deaths, the matings and the offspring.
struct StatefulAgent {
  long steps = 0;
  double earned = 0.0;
  double gene = 0.0;  // a value from the genotype, set by begin_lifetime (not saved: load_agent sets it again)
};

class StatefulWorld {
 public:
  using Agent = StatefulAgent;
  using Slot = embevo::RobotSlot<Agent>;
  explicit StatefulWorld(int robots, std::uint64_t seed) : engines_(static_cast<std::size_t>(robots)) {
    for (std::size_t r = 0; r < engines_.size(); ++r) engines_[r] = embevo::Rng(seed + r);
  }
  [[nodiscard]] int num_robots() const { return static_cast<int>(engines_.size()); }
  Agent make_agent(embevo::AgentId) const { return {}; }
  void begin_lifetime(Agent& a, const Genotype& g, embevo::AgentId) const { a = Agent{0, 0.0, g[0]}; }
  void step(std::span<Slot> slots) {
    ++clock_;
    for (std::size_t r = 0; r < slots.size(); ++r) {
      Slot& slot = slots[r];
      if (slot.agent == nullptr) continue;
      Agent& a = *slot.agent;
      ++a.steps;
      const bool capture = embevo::bernoulli(engines_[r], 0.05 + 0.1 * a.gene);
      const double gain = capture ? 30.0 : 0.0;
      a.earned += gain;
      slot.outcome.energy_delta = -5.0 + gain + 1e-3 * a.earned / static_cast<double>(a.steps);
      slot.outcome.task_events = capture ? 1 : 0;
      const std::size_t next = (r + 1) % slots.size();
      if (next != r && slots[next].agent != nullptr && embevo::bernoulli(engines_[r], 0.08)) {
        slot.outcome.mating_partner = static_cast<int>(next);
      }
    }
  }
  void save_state(embevo::StateWriter& out) const {
    for (const auto& e : engines_) out.put(e);
    out.put(clock_);
  }
  void load_state(embevo::StateReader& in) {
    for (auto& e : engines_) in.get_into(e, "StatefulWorld");
    in.get_into(clock_, "StatefulWorld");
  }
  void save_agent(const Agent& a, embevo::StateWriter& out) const {
    out.put(a.steps);
    out.put(a.earned);
  }
  void load_agent(Agent& a, const Genotype& g, embevo::AgentId id, embevo::StateReader& in) const {
    begin_lifetime(a, g, id);
    in.get_into(a.steps, "StatefulAgent");
    in.get_into(a.earned, "StatefulAgent");
  }

 private:
  std::vector<embevo::Rng> engines_;
  long clock_ = 0;
};

// An observer with state (every record and summary so far), so it must be checkpointable.
struct CheckpointedObserver {
  std::vector<StoredRecord> records;
  std::vector<std::int64_t> summaries;  // generation, agent_steps, generation, agent_steps, ...
  void on_agent_record(const AgentRecord& r) {
    records.push_back({r.robot, r.index, r.generation, r.matings, r.reproductive_matings, r.task_events,
                       r.steps_lived, r.survived, r.final_energy, r.reward_sum, r.genotype});
  }
  void on_generation_complete(const GenerationSummary& s) {
    summaries.push_back(s.generation);
    summaries.push_back(s.agent_steps);
  }
  void save_state(embevo::StateWriter& out) const {
    out.put<std::uint64_t>(records.size());
    for (const auto& r : records) {
      for (const int v : {r.robot, r.index, r.generation, r.matings, r.reproductive_matings, r.task_events,
                          r.steps_lived}) {
        out.put(v);
      }
      out.put(r.survived);
      out.put(r.final_energy);
      out.put(r.reward_sum);
      out.put_span(std::span<const double>(r.genotype));
    }
    out.put_span(std::span<const std::int64_t>(summaries));
  }
  void load_state(embevo::StateReader& in) {
    records.resize(in.get_count(1 << 20, "records"));
    for (auto& r : records) {
      for (int* v : {&r.robot, &r.index, &r.generation, &r.matings, &r.reproductive_matings, &r.task_events,
                     &r.steps_lived}) {
        in.get_into(*v, "records");
      }
      in.get_into(r.survived, "records");
      in.get_into(r.final_energy, "records");
      in.get_into(r.reward_sum, "records");
      in.get_vector(r.genotype, 64, "records");
    }
    in.get_vector(summaries, 1 << 20, "summaries");
  }
};

static_assert(embevo::CheckpointableWorld<StatefulWorld>);
static_assert(!embevo::CheckpointableWorld<mock::World>);
static_assert(embevo::CheckpointableObserver<CheckpointedObserver>);

}  // namespace

TEST_CASE("save_state / load_state: a scheduler restored at any step continues bit for bit (both schemes)") {
  for (const SelectionScheme scheme : {SelectionScheme::embodied, SelectionScheme::centralized}) {
    EmbodiedEvolutionConfig config = small_config();
    config.selection = scheme;
    config.time_sharing_steps = 150;  // a lifetime of 2 x 150 steps at -5 per step outlasts E_init = 400 only
                                      // with captures: some agents die
    config.generations = 6;
    using Evolution = EmbodiedEvolution<StatefulWorld, embevo::EnergyProportionalReproduction, CheckpointedObserver>;
    StatefulWorld whole_world(3, 11);
    Evolution whole(whole_world, small_layout(), config, 5, CheckpointedObserver{});
    const auto expected = whole.run();
    bool any_death = false;
    for (const auto& r : whole.observer().records) any_death = any_death || !r.survived;
    CHECK(any_death);
    int reproductive = 0;
    for (const auto& r : whole.observer().records) reproductive += r.reproductive_matings;
    CHECK(reproductive > 0);
    for (const int split : {1, 37, 300, 301, 2000, 4111}) {
      CAPTURE(static_cast<int>(scheme), split);
      StatefulWorld first_world(3, 11);
      Evolution first(first_world, small_layout(), config, 5, CheckpointedObserver{});
      for (int s = 0; s < split && !first.finished(); ++s) first.run_step();
      embevo::StateWriter out;
      first.save_state(out);
      // Another process: built alike (same configuration and seeds), then given the state.
      StatefulWorld second_world(3, 11);
      Evolution second(second_world, small_layout(), config, 5, CheckpointedObserver{});
      embevo::StateReader in(out.bytes());
      second.load_state(in);
      in.expect_end("scheduler");
      CHECK(second.world_steps() == first.world_steps());
      const auto resumed = second.run();
      CHECK(resumed.final_population == expected.final_population);
      CHECK(resumed.agent_steps == expected.agent_steps);
      CHECK(resumed.world_steps == expected.world_steps);
      CHECK(second.observer().records == whole.observer().records);
      CHECK(second.observer().summaries == whole.observer().summaries);
      embevo::StateWriter end_second;
      embevo::StateWriter end_whole;
      second.save_state(end_second);
      whole.save_state(end_whole);
      CHECK(end_second.bytes() == end_whole.bytes());
    }
  }
}

TEST_CASE("load_state refuses a state of another number of robots or agents") {
  EmbodiedEvolutionConfig config = small_config();
  using Evolution = EmbodiedEvolution<StatefulWorld>;
  StatefulWorld w3(3, 1);
  Evolution three(w3, small_layout(), config, 5);
  three.run_step();
  embevo::StateWriter out;
  three.save_state(out);
  StatefulWorld w2(2, 1);
  Evolution two(w2, small_layout(), config, 5);
  embevo::StateReader in(out.bytes());
  CHECK_THROWS_WITH(two.load_state(in), "EmbodiedEvolution robots: the saved state is of another configuration");
  EmbodiedEvolutionConfig more = config;
  more.num_virtual_agents = 4;
  StatefulWorld w3b(3, 1);
  Evolution four(w3b, small_layout(), more, 5);
  embevo::StateReader in2(out.bytes());
  CHECK_THROWS_WITH(four.load_state(in2), "EmbodiedEvolution agents: the saved state is of another configuration");
}
