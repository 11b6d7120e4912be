// ReplayRecorder (examples/survival/replay/replay_recorder.hpp): every recorded field against what the world
// says after the step, on agents evolved for 400 generations (they capture and mate); the potential grids
// against Eq. 9-10 worked by hand; the ring of the last N frames and the lifetimes it keeps; idle robots; errors.
#include "survival/replay/replay_recorder.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/replay/replay_format.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

using namespace survival;

namespace {

// One agent per robot for one continuous lifetime, as the transfer test drives the world; an empty genotype
// leaves the robot idle.
struct Driver {
  SurvivalConfig config;
  embevo::GenotypeLayout layout;
  SurvivalWorld world;
  std::vector<embevo::Genotype> genotypes;
  std::vector<SurvivalAgent> agents;
  std::vector<SurvivalWorld::Slot> slots;
  std::vector<double> energy;
  std::int64_t steps = 0;

  Driver(const SurvivalConfig& c, std::uint64_t seed, std::vector<embevo::Genotype> g)
      : config(c),
        layout(survival::paper_genotype_layout(c.genotype)),
        world(c, layout, seed),
        genotypes(std::move(g)) {
    for (std::size_t r = 0; r < genotypes.size(); ++r) {  // one agent per robot: agent 0 of robot r
      const embevo::AgentId id{static_cast<int>(r), 0};
      agents.push_back(world.make_agent(id));
      if (!genotypes[r].empty()) world.begin_lifetime(agents.back(), genotypes[r], id);
    }
    slots.resize(genotypes.size());
    energy.assign(genotypes.size(), c.evolution.initial_energy);
  }
  [[nodiscard]] bool controlled(std::size_t r) const { return !genotypes[r].empty(); }

  void step() {
    for (std::size_t r = 0; r < slots.size(); ++r) {
      auto& s = slots[r];
      s = SurvivalWorld::Slot{};
      s.agent = controlled(r) ? &agents[r] : nullptr;
      s.genotype = controlled(r) ? &genotypes[r] : nullptr;
      s.energy = energy[r];
      s.max_energy = config.evolution.max_energy;
      s.first_step = steps == 0;
    }
    world.step(std::span<SurvivalWorld::Slot>(slots));
    for (std::size_t r = 0; r < slots.size(); ++r) {
      if (controlled(r)) energy[r] = std::min(energy[r] + slots[r].outcome.energy_delta, config.evolution.max_energy);
    }
    ++steps;
  }

  // Who controlled each robot, for the recorder: agent `index_base + r` of generation 1.
  [[nodiscard]] std::vector<ReplayController> controllers(int index_base = 0) const {
    std::vector<ReplayController> c(slots.size());
    for (std::size_t r = 0; r < slots.size(); ++r) {
      if (!controlled(r)) continue;
      c[r].agent = &agents[r];
      c[r].genotype = &genotypes[r];
      c[r].index = index_base + static_cast<int>(r);
      c[r].generation = 1;
      c[r].round = 1;
      c[r].time_sharing = 1;
      c[r].energy = energy[r];
    }
    return c;
  }
};

// Agent 0 of each robot of the population that run 0 of seed 1 evolved in 400 generations.
std::vector<embevo::Genotype> evolved_agents(const SurvivalConfig& config) {
  const auto layout = survival::paper_genotype_layout(config.genotype);
  const PopulationFile p = read_population_file(
      std::filesystem::path(EMBEVO_TESTS_DIR) / "survival" / "golden" / "evolved_population.json", layout.size());
  std::vector<embevo::Genotype> g;
  for (int r = 0; r < config.robots; ++r) g.push_back(p.genotypes[static_cast<std::size_t>(r * 20)]);
  return g;
}

std::array<float, 2> as_pair(const Sighting& s) {
  return {static_cast<float>(s.angle), static_cast<float>(s.distance)};
}

}  // namespace

TEST_CASE("every recorded field is what the world says after the step") {
  const SurvivalConfig config;  // the paper's arena
  Driver e(config, 11, evolved_agents(config));
  ReplayRecorder recorder(config, e.layout);
  const auto vf = e.layout.segment(survival::paper_segment::v_foraging);
  const auto vm = e.layout.segment(survival::paper_segment::v_mating);
  // What the world says after each step, kept to compare with the replay at the end: the whole lifetime goes
  // into one recorder.
  struct Expected {
    std::vector<Pose> poses;
    std::vector<Vec2> packs;
    std::vector<double> energy;
    std::vector<bool> led;
    std::vector<bool> magnet;
    std::vector<bool> invited;
    std::vector<int> module;
    std::vector<int> action;
    std::vector<embevo::StepOutcome> outcome;
    std::vector<Percept> seen;
    std::vector<embevo::FeatureState<2>> state;
    std::vector<double> phi;
  };
  std::vector<Expected> expected;
  constexpr int kSteps = 1200;
  for (int t = 0; t < kSteps; ++t) {
    e.step();
    recorder.record(1000 + t, e.world, e.controllers());
    Expected x;
    const auto packs = e.world.batteries().positions();
    x.packs.assign(packs.begin(), packs.end());
    for (int r = 0; r < config.robots; ++r) {
      const std::size_t i = static_cast<std::size_t>(r);
      const SurvivalAgent& agent = e.agents[i];
      const bool mating = agent.module == mating_module;
      x.poses.push_back(e.world.poses()[i]);
      x.energy.push_back(e.energy[i]);
      x.led.push_back(e.world.tail_led_on(r));
      x.magnet.push_back(e.world.arena().magnet_was_on(r));
      x.invited.push_back(e.world.arena().initiated(r));
      x.module.push_back(agent.module);
      x.action.push_back(agent.action);
      x.outcome.push_back(e.slots[i].outcome);
      x.seen.push_back(e.world.percept(r));
      const auto s = mating ? e.world.mating_state_of(r) : e.world.foraging_state_of(r);
      x.state.push_back(s);
      x.phi.push_back(mating ? e.world.mating_potential().value(s, e.layout.view(e.genotypes[i], vm))
                             : e.world.foraging_potential().value(s, e.layout.view(e.genotypes[i], vf)));
    }
    expected.push_back(std::move(x));
  }
  const ReplayData data = recorder.finish();
  REQUIRE(data.frames() == static_cast<std::size_t>(kSteps));
  REQUIRE(data.lifetimes.size() == 4);  // in order of first appearance: robot order
  int captures = 0;
  int matings = 0;
  int invitations = 0;
  int mating_steps = 0;
  for (std::size_t f = 0; f < data.frames(); ++f) {
    const Expected& w = expected[f];
    CHECK(data.steps[f] == static_cast<std::uint32_t>(1000 + f));
    for (int b = 0; b < config.batteries.count; ++b) {
      CHECK(data.pack(f, b).x == static_cast<float>(w.packs[static_cast<std::size_t>(b)].x));
      CHECK(data.pack(f, b).y == static_cast<float>(w.packs[static_cast<std::size_t>(b)].y));
    }
    for (int r = 0; r < config.robots; ++r) {
      const std::size_t i = static_cast<std::size_t>(r);
      const ReplayRobot& x = data.robot(f, r);
      CHECK(x.x == static_cast<float>(w.poses[i].position.x));
      CHECK(x.y == static_cast<float>(w.poses[i].position.y));
      CHECK(x.heading == static_cast<float>(w.poses[i].heading));
      CHECK(x.energy == static_cast<float>(w.energy[i]));
      CHECK(x.lifetime == static_cast<std::uint32_t>(r));
      CHECK(x.round == 1);
      CHECK(x.time_sharing == 1);
      CHECK((x.flags & replay_flag::controlled) != 0);
      CHECK(((x.flags & replay_flag::tail_led) != 0) == w.led[i]);
      const bool mating = w.module[i] == mating_module;
      CHECK(((x.flags & replay_flag::mating_module) != 0) == mating);
      CHECK(((x.flags & replay_flag::magnet) != 0) == !mating);  // Section 3.3: magnet on while foraging
      CHECK(((x.flags & replay_flag::magnet) != 0) == w.magnet[i]);
      CHECK(x.action == w.action[i]);
      const bool invited = (x.flags & replay_flag::invitation) != 0;
      CHECK(invited == (mating && w.action[i] == kMatingAction));
      CHECK(invited == w.invited[i]);
      CHECK(((x.flags & replay_flag::capture) != 0) == (w.outcome[i].task_events > 0));
      CHECK(x.partner == w.outcome[i].mating_partner);
      CHECK((x.flags & (replay_flag::death | replay_flag::reproductive)) == 0);  // the controllers said none
      const Percept& seen = w.seen[i];
      CHECK(((x.sightings & replay_sighting::battery) != 0) == seen.battery.visible);
      CHECK(((x.sightings & replay_sighting::tail_led) != 0) == seen.tail.visible);
      CHECK(((x.sightings & replay_sighting::face) != 0) == seen.face.visible);
      if (seen.battery.visible) CHECK(x.battery == as_pair(seen.battery));
      if (seen.tail.visible) CHECK(x.tail == as_pair(seen.tail));
      if (seen.face.visible) CHECK(x.face == as_pair(seen.face));
      const auto& s = w.state[i];
      if (s.is_special()) {
        CHECK(x.state == (kSpecialStateBit | s.special));
      } else {
        CHECK(x.state == s.selector);
        CHECK(x.state_value[0] == static_cast<float>(s.x[0]));
        CHECK(x.state_value[1] == static_cast<float>(s.x[1]));
      }
      CHECK(x.phi == static_cast<float>(w.phi[i]));
      captures += (x.flags & replay_flag::capture) != 0 ? 1 : 0;
      matings += x.partner >= 0 ? 1 : 0;
      invitations += invited ? 1 : 0;
      mating_steps += mating ? 1 : 0;
    }
  }
  // The evolved agents do all of it within a lifetime (else this test would check little).
  CHECK(captures >= 5);
  CHECK(matings >= 2);
  CHECK(invitations >= 5);
  CHECK(mating_steps >= 50);
  const ReplayEvents events = count_events(data);
  CHECK(events.captures == captures);
  CHECK(events.matings == matings);
}

TEST_CASE("each lifetime's potentials on the grid are Eq. 9-10 of its genotype") {
  const SurvivalConfig config;
  Driver d(config, 3, evolved_agents(config));
  // Robot 0: v^1 one-hot on the RBF at centre (angle 0, distance 0), its special states 7, 8, 9;
  // v^2 all 2 on the face grid, all -3 on the tail LED grid, specials -1, -2, -4.
  embevo::Genotype& g = d.genotypes[0];
  auto vf = d.layout.mutable_view(g, survival::paper_segment::v_foraging);
  auto vm = d.layout.mutable_view(g, survival::paper_segment::v_mating);
  std::fill(vf.begin(), vf.end(), 0.0);
  vf[0] = 1.0;
  vf[12] = 7.0;
  vf[13] = 8.0;
  vf[14] = 9.0;
  std::fill(vm.begin(), vm.begin() + 12, 2.0);
  std::fill(vm.begin() + 12, vm.begin() + 24, -3.0);
  vm[24] = -1.0;
  vm[25] = -2.0;
  vm[26] = -4.0;
  d.layout.mutable_view(g, survival::paper_segment::alpha)[0] = 0.125;
  d.layout.mutable_view(g, survival::paper_segment::tau)[0] = 0.75;
  ReplayRecorder recorder(config, d.layout);
  d.step();
  recorder.record(0, d.world, d.controllers());
  const ReplayData data = recorder.finish();
  REQUIRE(data.lifetimes.size() == 4);
  const ReplayLifetime& l = data.lifetimes[0];
  CHECK(l.robot == 0);
  CHECK(l.agent == 0);
  CHECK(l.generation == 1);
  CHECK(l.alpha == 0.125);
  CHECK(l.tau == 0.75);
  REQUIRE(l.w.size() == 5);
  CHECK(l.w[0] == g[0]);
  REQUIRE(l.potential.size() == static_cast<std::size_t>(kPotentialValues));

  // Eq. 10 by hand, sigma = sqrt(2)/4 so 2 sigma^2 = 1/4: in one dimension with centres c_j the normalized
  // weight of centre 0 at x is exp(-4 x^2) / sum_j exp(-4 (x - c_j)^2). Angle centres 0, 1/3, 2/3, 1;
  // distance centres 0, 1/2, 1.
  const auto weight0 = [](double x, std::initializer_list<double> centres) {
    double sum = 0.0;
    for (const double c : centres) sum += std::exp(-4.0 * (x - c) * (x - c));
    return std::exp(-4.0 * x * x) / sum;
  };
  const auto phi_hand = [&](double x0, double x1) {
    return weight0(x0, {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}) * weight0(x1, {0.0, 0.5, 1.0});
  };
  // At (0, 0): (1 / 1.82848) x (1 / 1.38621) = 0.39452.
  CHECK(l.potential[0] == Approx(0.39452).epsilon(1e-4));
  for (int j = 0; j < kPotentialDistancePoints; ++j) {
    for (int i = 0; i < kPotentialAnglePoints; ++i) {
      const double x0 = i / 30.0;
      const double x1 = j / 12.0;
      const std::size_t k = static_cast<std::size_t>(j * kPotentialAnglePoints + i);  // angle fastest
      CHECK(l.potential[k] == Approx(phi_hand(x0, x1)).epsilon(1e-5).margin(1e-7));
      // A constant v gives that constant everywhere (the weights of Eq. 10 sum to 1).
      CHECK(l.potential[kPotentialGridValues + k] == Approx(2.0).epsilon(1e-6));
      CHECK(l.potential[2 * kPotentialGridValues + k] == Approx(-3.0).epsilon(1e-6));
    }
  }
  // Far corner (angle 1, distance 1): the weight of centre (0, 0) is the smallest of the grid.
  CHECK(l.potential[kPotentialGridValues - 1] < l.potential[0] / 100);
  const std::size_t specials = 3 * kPotentialGridValues;
  CHECK(l.potential[specials + 0] == 7.0F);
  CHECK(l.potential[specials + 1] == 8.0F);
  CHECK(l.potential[specials + 2] == 9.0F);
  CHECK(l.potential[specials + 3] == -1.0F);
  CHECK(l.potential[specials + 4] == -2.0F);
  CHECK(l.potential[specials + 5] == -4.0F);
}

TEST_CASE("with a capacity only the last frames are kept, and only the lifetimes they show") {
  SurvivalConfig config;
  config.robots = 2;
  Driver d(config, 5, evolved_agents(config));
  ReplayRecorder recorder(config, d.layout, 5);
  // Robot 0's "agent" changes every 3 steps (indices 0, 1, 2, 3 for steps 0-2, 3-5, 6-8, 9-11); robot 1 keeps
  // agent 100.
  for (int t = 0; t < 12; ++t) {
    d.step();
    auto c = d.controllers();
    c[0].index = t / 3;
    c[1].index = 100;
    recorder.record(t, d.world, c);
  }
  CHECK(recorder.frames() == 5);
  CHECK(recorder.recorded() == 12);
  const ReplayData data = recorder.finish();
  REQUIRE(data.frames() == 5);
  CHECK(data.steps == std::vector<std::uint32_t>{7, 8, 9, 10, 11});
  // Steps 7-8 show robot 0's agent 2, steps 9-11 its agent 3; robot 1's agent 100 throughout. In order of first
  // appearance: (0, 2), (1, 100), (0, 3).
  REQUIRE(data.lifetimes.size() == 3);
  CHECK(data.lifetimes[0].agent == 2);
  CHECK(data.lifetimes[1].agent == 100);
  CHECK(data.lifetimes[2].agent == 3);
  CHECK(data.robot(0, 0).lifetime == 0);
  CHECK(data.robot(1, 0).lifetime == 0);
  CHECK(data.robot(2, 0).lifetime == 2);
  CHECK(data.robot(4, 0).lifetime == 2);
  CHECK(data.robot(3, 1).lifetime == 1);
  // The poses are those of the last steps: the last frame is the world now.
  CHECK(data.robot(4, 1).x == static_cast<float>(d.world.poses()[1].position.x));
  // And the file holds the same.
  const ReplayData back = decode_replay(encode_replay(data));
  CHECK(back.steps == data.steps);
  CHECK(back.lifetimes.size() == 3);
}

TEST_CASE("an idle robot is recorded as idle") {
  SurvivalConfig config;
  config.robots = 2;
  auto genotypes = evolved_agents(config);
  genotypes[1].clear();  // robot 1 idle
  Driver d(config, 9, genotypes);
  ReplayRecorder recorder(config, d.layout);
  for (int t = 0; t < 3; ++t) {
    d.step();
    recorder.record(t, d.world, d.controllers());
  }
  const ReplayData data = recorder.finish();
  REQUIRE(data.lifetimes.size() == 1);
  for (std::size_t f = 0; f < 3; ++f) {
    const ReplayRobot& idle = data.robot(f, 1);
    CHECK(idle.lifetime == kIdleLifetime);
    CHECK((idle.flags & replay_flag::controlled) == 0);
    CHECK((idle.flags & replay_flag::tail_led) == 0);  // an idle robot shows no tail LED (docs/MODEL.md)
    CHECK(idle.x == static_cast<float>(d.world.poses()[1].position.x));
    CHECK(data.robot(f, 0).lifetime == 0);
  }
}

TEST_CASE("the recorder refuses a world it was not made for") {
  SurvivalConfig config;
  config.robots = 2;
  Driver d(config, 1, evolved_agents(config));
  d.step();
  SurvivalConfig other = config;
  other.robots = 3;
  ReplayRecorder recorder(other, d.layout);
  CHECK_THROWS_AS(recorder.record(0, d.world, d.controllers()), ReplayError);
  ReplayRecorder fits(config, d.layout);
  CHECK_THROWS_AS(fits.record(-1, d.world, d.controllers()), ReplayError);
  CHECK_THROWS_AS(fits.record(std::int64_t{1} << 32, d.world, d.controllers()), ReplayError);
  auto c = d.controllers();
  c.pop_back();
  CHECK_THROWS_AS(fits.record(0, d.world, c), ReplayError);
  embevo::GenotypeLayout no_tau;
  no_tau.add("w", 5, embevo::GaussianInit{0.0, 0.1});
  CHECK_THROWS_AS(ReplayRecorder(config, no_tau), ReplayError);
}
