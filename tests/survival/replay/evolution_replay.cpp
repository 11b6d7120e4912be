// EvolutionReplay (examples/survival/replay/evolution_replay.hpp): a recorded run holds exactly what the
// scheduler counted. Each lifetime's frames are checked against the AgentRecord the scheduler reports at the
// end of the generation (steps lived, captures, matings, reproductive matings, death, final energy), the energy
// of every frame against UpdateEnergy (Algorithm 2 line 13) worked step by step, the rounds and time-sharings
// against Algorithm 1 lines 8-11, and the three stretches against their definitions; recording leaves the run
// unchanged.
//
// The run: the population evolved for 400 generations (it captures and mates), N_va = 20, N_ts = 3, T_ts = 40,
// 2 generations, and E_init = 100 < N_ts x T_ts = 120, so that agents that capture nothing die (line 16) and
// the robots' generations end at different steps.
#include "survival/replay/evolution_replay.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/replay/replay_format.hpp"
#include "survival/replay/replay_request.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/observer.hpp>
#include <embevo/evolution/reproduction_condition.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using namespace survival;

namespace {

struct Record {
  int robot, index, generation, matings, reproductive_matings, task_events, steps_lived;
  bool survived;
  double final_energy;
  embevo::Genotype genotype;
  bool operator==(const Record&) const = default;
};

struct Collector {
  std::vector<Record>* records;
  void on_agent_record(const embevo::AgentRecord& r) {
    records->push_back({r.robot, r.index, r.generation, r.matings, r.reproductive_matings, r.task_events,
                        r.steps_lived, r.survived, r.final_energy, r.genotype});
  }
  void on_generation_complete(const embevo::GenerationSummary&) {}
};

SurvivalConfig run_config(embevo::SelectionScheme selection) {
  SurvivalConfig c;
  c.evolution.num_time_sharings = 3;
  c.evolution.time_sharing_steps = 40;
  c.evolution.generations = 2;
  c.evolution.initial_energy = 100.0;
  c.evolution.selection = selection;
  return c;
}

std::vector<embevo::Genotype> evolved_population(const SurvivalConfig& c) {
  return read_population_file(std::filesystem::path(EMBEVO_TESTS_DIR) / "survival" / "golden" /
                                  "evolved_population.json",
                              survival::paper_genotype_layout(c.genotype).size())
      .genotypes;
}

struct Recorded {
  ReplayData replay;
  std::vector<Record> records;
  std::int64_t world_steps = 0;
};

// Runs the configuration from the evolved population, recording `request`'s stretch (or nothing).
Recorded run(const SurvivalConfig& c, const ReplayRequest* request) {
  Recorded out;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  SurvivalWorld world(c, layout, 123);
  const auto population = evolved_population(c);
  if (request == nullptr) {
    embevo::EmbodiedEvolution<SurvivalWorld, embevo::EnergyProportionalReproduction, Collector> e(
        world, layout, c.evolution, 456, {}, Collector{&out.records});
    e.set_population(population);
    e.run();
    out.world_steps = e.world_steps();
    return out;
  }
  EvolutionReplay replay(*request, c);
  embevo::EmbodiedEvolution<SurvivalWorld, embevo::EnergyProportionalReproduction, ReplayObserver<Collector>> e(
      world, layout, c.evolution, 456, {}, ReplayObserver<Collector>{Collector{&out.records}, &replay});
  e.set_population(population);
  while (!e.finished()) {
    replay.before_step(e);
    e.run_step();
    replay.after_step(e, world);
  }
  out.world_steps = e.world_steps();
  out.replay = replay.recorder().finish();
  return out;
}

ReplayRequest request_for(ReplayStretch stretch) {
  ReplayRequest r;
  r.file = "unused";
  r.stretch = stretch;
  return r;
}

using LifetimeKey = std::tuple<int, int, int>;  // robot, agent, generation (1-based)

LifetimeKey key_of(const ReplayData& d, const ReplayRobot& x) {
  const ReplayLifetime& l = d.lifetimes.at(x.lifetime);
  return {l.robot, l.agent, l.generation};
}

}  // namespace

TEST_CASE("a whole recorded run holds what the scheduler counted") {
  const auto selection = GENERATE(embevo::SelectionScheme::embodied, embevo::SelectionScheme::centralized);
  const SurvivalConfig c = run_config(selection);
  ReplayStretch all;
  all.steps = 1000000;  // more than the run's steps: every step
  const ReplayRequest request = request_for(all);
  const Recorded r = run(c, &request);
  const ReplayData& d = r.replay;
  REQUIRE(d.frames() == static_cast<std::size_t>(r.world_steps));
  for (std::size_t f = 0; f < d.frames(); ++f) REQUIRE(d.steps[f] == f);

  // Recording changes nothing: the same records as a run that records nothing.
  CHECK(run(c, nullptr).records == r.records);

  // Per lifetime: the frames in order.
  std::map<LifetimeKey, std::vector<const ReplayRobot*>> frames_of;
  for (std::size_t f = 0; f < d.frames(); ++f) {
    for (int robot = 0; robot < d.robots; ++robot) {
      const ReplayRobot& x = d.robot(f, robot);
      if (x.lifetime == kIdleLifetime) {
        CHECK((x.flags & replay_flag::controlled) == 0);
        continue;
      }
      CHECK(std::get<0>(key_of(d, x)) == robot);
      frames_of[key_of(d, x)].push_back(&x);
    }
  }
  // Phi(s') of every frame is the lifetime's own genotype's (Eq. 9), the last step of a generation included,
  // in which the scheduler replaces the genotypes: evaluated here from the recorded (float) state.
  const auto layout = survival::paper_genotype_layout(c.genotype);
  const SurvivalWorld probe(c, layout, 0);
  const auto vf = layout.segment(survival::paper_segment::v_foraging);
  const auto vm = layout.segment(survival::paper_segment::v_mating);
  int deaths = 0;
  int reproductive = 0;
  int survivors = 0;
  for (const Record& rec : r.records) {
    const LifetimeKey key{rec.robot, rec.index, rec.generation + 1};
    INFO("robot " << rec.robot << " agent " << rec.index << " generation " << rec.generation + 1);
    const auto& frames = frames_of[key];
    REQUIRE(frames.size() == static_cast<std::size_t>(rec.steps_lived));
    int captures = 0;
    int matings = 0;
    int repro = 0;
    int died = 0;
    double energy = c.evolution.initial_energy;
    for (const ReplayRobot* x : frames) {
      const bool captured = (x->flags & replay_flag::capture) != 0;
      captures += captured ? 1 : 0;
      matings += x->partner >= 0 ? 1 : 0;
      repro += (x->flags & replay_flag::reproductive) != 0 ? 1 : 0;
      died += (x->flags & replay_flag::death) != 0 ? 1 : 0;
      // UpdateEnergy (Algorithm 2 line 13): -1 per step, +100 per capture, at most E_max.
      energy = std::min(energy - c.task.energy_per_step + (captured ? c.task.battery_energy : 0.0),
                        c.evolution.max_energy);
      CHECK(x->energy == static_cast<float>(energy));
      CHECK(x->round >= 1);
      CHECK(x->round <= c.evolution.num_time_sharings);
      const bool mating = (x->flags & replay_flag::mating_module) != 0;
      const auto s = (x->state & kSpecialStateBit) != 0
                         ? embevo::FeatureState<2>::special_state(x->state & ~kSpecialStateBit)
                         : embevo::FeatureState<2>::continuous({x->state_value[0], x->state_value[1]}, x->state);
      const double phi = mating ? probe.mating_potential().value(s, layout.view(rec.genotype, vm))
                                : probe.foraging_potential().value(s, layout.view(rec.genotype, vf));
      CHECK(x->phi == Approx(phi).margin(1e-4));
    }
    CHECK(captures == rec.task_events);
    CHECK(matings == rec.matings);
    CHECK(repro == rec.reproductive_matings);
    CHECK(died == (rec.survived ? 0 : 1));
    if (!rec.survived) {
      CHECK((frames.back()->flags & replay_flag::death) != 0);  // the last step it lived
      CHECK(frames.back()->energy < 0.0F);
    }
    CHECK(frames.back()->energy == static_cast<float>(rec.final_energy));
    deaths += died;
    reproductive += repro;
    survivors += rec.survived ? 1 : 0;
  }
  // The run exercises what it checks.
  CHECK(deaths >= 10);
  CHECK(survivors >= 10);
  CHECK(reproductive >= 2);

  // Time-sharings (Algorithm 1 lines 8-11): per robot and generation, numbered 1, 2, ... in the order they run,
  // a new one whenever the (round, agent) changes; the agent controls for T_ts steps unless it dies.
  for (int robot = 0; robot < d.robots; ++robot) {
    int generation = 0;
    int round = 0;
    int agent = -1;
    int count = 0;
    int length = 0;
    for (std::size_t f = 0; f < d.frames(); ++f) {
      const ReplayRobot& x = d.robot(f, robot);
      if (x.lifetime == kIdleLifetime) continue;
      const auto [kr, ka, kg] = key_of(d, x);
      if (kg != generation) {
        generation = kg;
        count = 0;
        round = 0;
        agent = -1;
      }
      if (x.round != round || ka != agent) {
        if (count > 0) CHECK(length <= c.evolution.time_sharing_steps);
        ++count;
        round = x.round;
        agent = ka;
        length = 0;
      }
      ++length;
      CHECK(x.time_sharing == count);
    }
  }
}

TEST_CASE("a generation, a time-sharing and a lifetime are recorded as they are defined") {
  const auto selection = GENERATE(embevo::SelectionScheme::embodied, embevo::SelectionScheme::centralized);
  const SurvivalConfig c = run_config(selection);
  ReplayStretch all;
  all.steps = 1000000;
  const ReplayRequest whole = request_for(all);
  const Recorded reference = run(c, &whole);
  const ReplayData& ref = reference.replay;

  // The reference frames of robot 1 in generation 2 (1-based), in order.
  std::vector<std::size_t> generation_frames;
  for (std::size_t f = 0; f < ref.frames(); ++f) {
    const ReplayRobot& x = ref.robot(f, 1);
    if (x.lifetime != kIdleLifetime && std::get<2>(key_of(ref, x)) == 2) generation_frames.push_back(f);
  }
  REQUIRE(generation_frames.size() > 100);
  const auto same_frames = [&](const ReplayData& d, const std::vector<std::size_t>& expected) {
    REQUIRE(d.frames() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      CHECK(d.steps[k] == ref.steps[expected[k]]);
      for (int robot = 0; robot < d.robots; ++robot) {
        const ReplayRobot& a = d.robot(k, robot);
        const ReplayRobot& b = ref.robot(expected[k], robot);
        CHECK(a.x == b.x);
        CHECK(a.flags == b.flags);
        CHECK(a.time_sharing == b.time_sharing);
        if (a.lifetime != kIdleLifetime) CHECK(key_of(d, a) == key_of(ref, b));
      }
    }
  };

  SECTION("robot 1's generation 2") {
    ReplayStretch s;
    s.kind = ReplayStretch::Kind::generation;
    s.generation = 2;
    s.robot = 1;
    const ReplayRequest request = request_for(s);
    const Recorded r = run(c, &request);
    same_frames(r.replay, generation_frames);
    // Its steps are consecutive while the robot's agents control it.
    for (std::size_t k = 1; k < r.replay.frames(); ++k) CHECK(r.replay.steps[k] == r.replay.steps[k - 1] + 1);
  }
  SECTION("its 5th time-sharing") {
    std::vector<std::size_t> expected;
    for (const std::size_t f : generation_frames) {
      if (ref.robot(f, 1).time_sharing == 5) expected.push_back(f);
    }
    REQUIRE(!expected.empty());
    CHECK(expected.size() <= static_cast<std::size_t>(c.evolution.time_sharing_steps));
    ReplayStretch s;
    s.kind = ReplayStretch::Kind::generation;
    s.generation = 2;
    s.robot = 1;
    s.time_sharing = 5;
    const ReplayRequest request = request_for(s);
    const Recorded r = run(c, &request);
    same_frames(r.replay, expected);
    std::set<LifetimeKey> agents;
    for (std::size_t k = 0; k < r.replay.frames(); ++k) agents.insert(key_of(r.replay, r.replay.robot(k, 1)));
    CHECK(agents.size() == 1);  // one agent's time-sharing
  }
  SECTION("agent 7's lifetime") {
    std::vector<std::size_t> expected;
    for (const std::size_t f : generation_frames) {
      if (std::get<1>(key_of(ref, ref.robot(f, 1))) == 7) expected.push_back(f);
    }
    const auto record = std::find_if(reference.records.begin(), reference.records.end(), [](const Record& x) {
      return x.robot == 1 && x.index == 7 && x.generation == 1;
    });
    REQUIRE(record != reference.records.end());
    REQUIRE(expected.size() == static_cast<std::size_t>(record->steps_lived));
    ReplayStretch s;
    s.kind = ReplayStretch::Kind::lifetime;
    s.generation = 2;
    s.robot = 1;
    s.agent = 7;
    const ReplayRequest request = request_for(s);
    const Recorded r = run(c, &request);
    same_frames(r.replay, expected);
    // Its time-sharings are apart (other agents run in between), one per round while it lives.
    std::set<int> rounds;
    for (std::size_t k = 0; k < r.replay.frames(); ++k) rounds.insert(r.replay.robot(k, 1).round);
    CHECK(rounds.size() == (record->survived ? 3U : rounds.size()));
  }
  SECTION("the last 500 steps") {
    ReplayStretch s;
    s.steps = 500;
    const ReplayRequest request = request_for(s);
    const Recorded r = run(c, &request);
    std::vector<std::size_t> expected;
    for (std::size_t f = ref.frames() - 500; f < ref.frames(); ++f) expected.push_back(f);
    same_frames(r.replay, expected);
  }
}

TEST_CASE("run_evolution with a replay: the same results as without, and the replay of every step") {
  SurvivalConfig c = run_config(embevo::SelectionScheme::embodied);
  c.run.seed = 77;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  const auto population = evolved_population(c);
  const RunResult plain = run_evolution(c, 0, nullptr, population);
  ReplayStretch all;
  all.steps = 1000000;
  EvolutionReplay replay(request_for(all), c);
  const RunResult recorded = run_evolution(c, 0, nullptr, population, &replay);
  std::string a = generations_csv_header();
  std::string b = a;
  append_generation_rows(a, plain);
  append_generation_rows(b, recorded);
  CHECK(a == b);
  REQUIRE(plain.populations.size() == recorded.populations.size());
  for (std::size_t k = 0; k < plain.populations.size(); ++k) {
    CHECK(population_json(plain.populations[k], plain, layout) ==
          population_json(recorded.populations[k], recorded, layout));
  }
  // One frame per world step: agent-steps / robots when no robot idles (embodied selection).
  const ReplayData d = replay.recorder().finish();
  CHECK(static_cast<std::int64_t>(d.frames()) * c.robots == recorded.agent_steps);
  // The last frame of every lifetime of the last counted generation carries its final energy (reported
  // through RunRecorder, which hands the replay the scheduler's records).
  const auto& last = recorded.populations.back();
  int checked = 0;
  for (const AgentSummary& agent : last.agents) {
    for (std::size_t f = d.frames(); f-- > 0;) {
      const ReplayRobot& x = d.robot(f, agent.robot);
      if (x.lifetime == kIdleLifetime || key_of(d, x) != LifetimeKey{agent.robot, agent.index, last.generation}) {
        continue;
      }
      CHECK(((x.flags & replay_flag::death) != 0) == !agent.survived);
      CHECK(std::isfinite(x.energy));
      ++checked;
      break;
    }
  }
  CHECK(checked == static_cast<int>(last.agents.size()));
}
