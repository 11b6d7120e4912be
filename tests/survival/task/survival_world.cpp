// SurvivalWorld (examples/survival/task/survival_world.hpp): the composition of the arena components into one
// step (decide, move, events, sense, learn) and its contract with the scheduler (embevo::EmbodiedWorld).
// The arena components have their own unit tests (tests/survival/arena/); here the scenes are placed by hand
// through mutable_poses() / mutable_batteries() and refresh_senses(), and the agents are driven either by a
// small driver that fills the robot slots itself or by the library's scheduler (embevo::EmbodiedEvolution).
//
// Most scenes use a "still" configuration: every wheel-speed pair of both action sets is (0, 0), so nobody
// moves and the geometry of the scene is exactly what the test placed, and the vision noise is 0 so that the
// senses are exact. The action indices (and so the mating action 0) are unchanged: only what they do is.
#include "survival/task/survival_world.hpp"

#include "survival/config/survival_config.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/observer.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

using namespace survival;

namespace {

constexpr double pi = std::numbers::pi;

SurvivalConfig exact_senses(SurvivalConfig c) {
  c.vision.angle_noise_sd = 0.0;
  c.vision.distance_noise_sd = 0.0;
  return c;
}

// Nobody moves, senses are exact.
SurvivalConfig still_config(int robots) {
  SurvivalConfig c;
  c.robots = robots;
  for (auto& a : c.task.foraging_actions) a = {0.0, 0.0};
  for (auto& a : c.task.mating_actions) a = {0.0, 0.0};
  return exact_senses(c);
}

// A genotype of the paper's layout with the given selector weights w and metaparameters; v^1 = v^2 = 0 (no
// shaping: Phi = 0 everywhere).
embevo::Genotype make_genotype(const embevo::GenotypeLayout& layout, std::array<double, 5> w, double alpha,
                               double gamma, double lambda, double tau) {
  embevo::Genotype g(static_cast<std::size_t>(layout.size()), 0.0);
  const auto ws = layout.mutable_view(g, survival::paper_segment::w);
  std::copy(w.begin(), w.end(), ws.begin());
  layout.mutable_view(g, survival::paper_segment::alpha)[0] = alpha;
  layout.mutable_view(g, survival::paper_segment::gamma)[0] = gamma;
  layout.mutable_view(g, survival::paper_segment::lambda)[0] = lambda;
  layout.mutable_view(g, survival::paper_segment::tau)[0] = tau;
  return g;
}

// Section 3.4 lines 7a-7d with x1 = 1: w = (-1, 0, 0, 0, 0) gives w.x = -1 <= 0 (foraging) whatever the
// senses; w = (1, 0, 0, 0, 0) gives w.x = 1 > 0 (mating). alpha = 0 keeps Theta = 0, so with tau = 1 every
// action has probability 1/|A| at every step (Eq. 6 with equal Q-values).
embevo::Genotype always_foraging(const embevo::GenotypeLayout& layout) {
  return make_genotype(layout, {-1, 0, 0, 0, 0}, 0.0, 0.0, 0.0, 1.0);
}
embevo::Genotype always_mating(const embevo::GenotypeLayout& layout) {
  return make_genotype(layout, {1, 0, 0, 0, 0}, 0.0, 0.0, 0.0, 1.0);
}

// Drives a SurvivalWorld the way the scheduler does (one agent per robot, one continuous time-sharing), so a
// test can read the outcomes and the agents after every step. An empty genotype makes the robot idle.
struct Driver {
  SurvivalConfig config;
  embevo::GenotypeLayout layout;
  SurvivalWorld world;
  std::vector<embevo::Genotype> genotypes;  // never resized after the agents took views of them
  std::vector<SurvivalAgent> agents;
  std::vector<SurvivalWorld::Slot> slots;
  std::vector<double> energy;
  bool first = true;

  Driver(const SurvivalConfig& c, std::uint64_t seed, std::vector<embevo::Genotype> g)
      : config(c),
        layout(survival::paper_genotype_layout(c.genotype)),
        world(c, layout, seed),
        genotypes(std::move(g)) {
    REQUIRE(static_cast<int>(genotypes.size()) == c.robots);
    for (std::size_t r = 0; r < genotypes.size(); ++r) {
      const embevo::AgentId id{static_cast<int>(r), 0};
      agents.push_back(world.make_agent(id));
      if (!genotypes[r].empty()) world.begin_lifetime(agents.back(), genotypes[r], id);
    }
    slots.resize(genotypes.size());
    energy.assign(genotypes.size(), c.evolution.initial_energy);
  }

  [[nodiscard]] bool controlled(int r) const { return !genotypes[static_cast<std::size_t>(r)].empty(); }
  [[nodiscard]] const embevo::StepOutcome& outcome(int r) const { return slots[static_cast<std::size_t>(r)].outcome; }
  [[nodiscard]] const SurvivalAgent& agent(int r) const { return agents[static_cast<std::size_t>(r)]; }

  void step() {
    for (std::size_t r = 0; r < slots.size(); ++r) {
      auto& s = slots[r];
      const bool on = controlled(static_cast<int>(r));
      s.agent = on ? &agents[r] : nullptr;
      s.genotype = on ? &genotypes[r] : nullptr;
      s.energy = on ? energy[r] : 0.0;
      s.max_energy = config.evolution.max_energy;
      s.first_step = first;
      s.outcome = embevo::StepOutcome{};
    }
    world.step(std::span<SurvivalWorld::Slot>(slots));
    for (std::size_t r = 0; r < slots.size(); ++r) {
      if (controlled(static_cast<int>(r)))
        energy[r] = std::min(energy[r] + slots[r].outcome.energy_delta, config.evolution.max_energy);
    }
    first = false;
  }

  // A battery's centre on robot r's jaw point.
  void battery_on_jaw(int battery, int r) {
    const Pose& p = world.poses()[static_cast<std::size_t>(r)];
    world.mutable_batteries().set_position(battery, p.to_world(config.robot.jaw));
  }
};

// Puts batteries first..count-1 in a row along the top wall (y = 2.4, x = 0.1 .. 0.8): behind every robot of
// the scenes below that heads along +x from x >= 0.9, so invisible to it, and far from every jaw.
void park_batteries(SurvivalWorld& world, int first = 0) {
  for (int k = first; k < world.batteries().count(); ++k) {
    world.mutable_batteries().set_position(k, {0.1 + 0.1 * k, 2.4});
  }
}

// Face to face on y = 1.25, 0.5 m between the centres: the IR ports (centre + (0.10, -0.02) in the robot
// frame) are at (1.10, 1.23) and (1.40, 1.27), 0.303 m apart and 7.6 deg off either heading: each inside the
// other's 1 m / 30 deg infrared cone (Section 3.2).
void face_to_face(SurvivalWorld& world) {
  world.mutable_poses()[0] = {{1.0, 1.25}, 0.0};
  world.mutable_poses()[1] = {{1.5, 1.25}, pi};
}

// The numbers of an AgentRecord (its genotype reference is valid only during the callback).
struct StoredRecord {
  int robot, index, generation, matings, task_events, steps_lived;
  bool survived;
  double final_energy;
};

struct Recorder {
  std::vector<StoredRecord>* records;
  void on_agent_record(const embevo::AgentRecord& r) {
    records->push_back({r.robot, r.index, r.generation, r.matings, r.task_events, r.steps_lived, r.survived,
                        r.final_energy});
  }
  void on_generation_complete(const embevo::GenerationSummary&) {}
};

using Evolution = embevo::EmbodiedEvolution<SurvivalWorld, embevo::EnergyProportionalReproduction, Recorder>;

}  // namespace

TEST_CASE("SurvivalWorld: a foraging agent whose jaw is on a battery captures it in the step", "[survival_world]") {
  SurvivalConfig c = still_config(1);
  Driver d(c, 11, {always_foraging(survival::paper_genotype_layout(c.genotype))});
  d.world.mutable_poses()[0] = {{1.25, 1.25}, 0.0};  // jaw at (1.36, 1.25)
  park_batteries(d.world, 1);
  d.battery_on_jaw(0, 0);
  d.world.refresh_senses();
  const Vec2 before = d.world.batteries().position(0);

  d.step();
  CHECK(d.agent(0).module == foraging_module);
  CHECK(d.outcome(0).task_events == 1);
  CHECK(d.outcome(0).energy_delta == -1.0 + 100.0);  // Section 3.4: -1 per step, +100 per capture
  CHECK(d.outcome(0).reward == 1.0);                 // Section 3.3: +1 per capture
  CHECK(d.outcome(0).mating_partner == -1);
  // The pack moved at once to a free position (off the robot, away from its jaw, inside the margins).
  const Vec2 after = d.world.batteries().position(0);
  CHECK((after - before).norm() > c.batteries.capture_distance);
  CHECK(d.world.batteries().is_free(after, 0, d.world.poses(), c.robot, c.arena));
  // The other packs stay where they were.
  for (int k = 1; k < d.world.batteries().count(); ++k) {
    CHECK(d.world.batteries().position(k).x == 0.1 + 0.1 * k);
    CHECK(d.world.batteries().position(k).y == 2.4);
  }
  // Next step: nothing on the jaw, nothing captured, only the step's cost.
  d.step();
  CHECK(d.outcome(0).task_events == 0);
  CHECK(d.outcome(0).energy_delta == -1.0);
  CHECK(d.outcome(0).reward == 0.0);
}

TEST_CASE("SurvivalWorld: captures are judged after the move", "[survival_world]") {
  // Every foraging action is (250, 250) mm/s: 0.25 m/s x 0.24 s = 0.06 m straight ahead. A pack d + 0.03 m
  // ahead of the jaw (d the capture distance) is out of reach before the move and |d + 0.03 - 0.06| =
  // |d - 0.03| <= d away after it (d >= 0.015 m; the default is 0.11 m).
  SurvivalConfig c = still_config(1);
  for (auto& a : c.task.foraging_actions) a = {250.0, 250.0};
  const double reach = c.batteries.capture_distance;
  REQUIRE(reach >= 0.015);
  Driver d(c, 12, {always_foraging(survival::paper_genotype_layout(c.genotype))});
  d.world.mutable_poses()[0] = {{1.0, 1.25}, 0.0};  // jaw at (1.11, 1.25)
  park_batteries(d.world, 1);
  const Vec2 pack{1.11 + reach + 0.03, 1.25};
  d.world.mutable_batteries().set_position(0, pack);
  d.world.refresh_senses();

  d.step();
  CHECK(d.world.poses()[0].position.x == Approx(1.06).margin(1e-12));
  CHECK(d.world.poses()[0].position.y == Approx(1.25).margin(1e-12));
  CHECK(d.outcome(0).task_events == 1);
  CHECK(d.outcome(0).energy_delta == 99.0);
  CHECK((d.world.batteries().position(0) - pack).norm() > reach);
}

TEST_CASE("SurvivalWorld: a mating agent has its magnet off and captures nothing", "[survival_world]") {
  SurvivalConfig c = still_config(1);
  Driver d(c, 13, {always_mating(survival::paper_genotype_layout(c.genotype))});
  d.world.mutable_poses()[0] = {{1.25, 1.25}, 0.0};
  park_batteries(d.world, 1);
  d.battery_on_jaw(0, 0);
  d.world.refresh_senses();
  const Vec2 on_jaw = d.world.batteries().position(0);
  for (int t = 0; t < 20; ++t) {
    d.step();
    CHECK(d.agent(0).module == mating_module);
    CHECK(d.outcome(0).task_events == 0);
    CHECK(d.outcome(0).energy_delta == -1.0);
    CHECK(d.outcome(0).reward == 0.0);
    CHECK(d.outcome(0).mating_partner == -1);  // alone in the arena
    CHECK(d.world.batteries().position(0).x == on_jaw.x);
    CHECK(d.world.batteries().position(0).y == on_jaw.y);
  }
}

TEST_CASE("SurvivalWorld: the module follows w.x on the world's own selector input", "[survival_world]") {
  const SurvivalConfig c = still_config(1);
  const auto layout = survival::paper_genotype_layout(c.genotype);
  SECTION("x2 = E / E_max: w = (-0.4, 1, 0, 0, 0) mates iff E / 500 > 0.4, i.e. E > 200") {
    Driver d(c, 14, {make_genotype(layout, {-0.4, 1, 0, 0, 0}, 0.0, 0.0, 0.0, 1.0)});
    d.energy[0] = 150.0;  // w.x = -0.4 + 0.3 = -0.1 <= 0
    d.step();
    CHECK(d.agent(0).module == foraging_module);
    d.energy[0] = 250.0;  // w.x = -0.4 + 0.5 = 0.1 > 0
    d.step();
    CHECK(d.agent(0).module == mating_module);
  }
  SECTION("x3 = battery distance: w = (-0.2, 0, 1, 0, 0) mates iff 1 - d / 1.2 > 0.2, i.e. a battery within 0.96 m") {
    Driver d(c, 15, {make_genotype(layout, {-0.2, 0, 1, 0, 0}, 0.0, 0.0, 0.0, 1.0)});
    d.world.mutable_poses()[0] = {{1.0, 1.25}, 0.0};  // camera at (1.08, 1.25)
    park_batteries(d.world);
    d.world.refresh_senses();
    d.step();  // nothing visible: x3 = -1, w.x = -1.2
    CHECK(d.agent(0).module == foraging_module);
    d.world.mutable_batteries().set_position(0, {1.68, 1.25});  // 0.6 m ahead: x3 = 0.5, w.x = 0.3
    d.world.refresh_senses();
    d.step();
    CHECK(d.agent(0).module == mating_module);
    d.world.mutable_batteries().set_position(0, {2.10, 1.25});  // 1.02 m ahead: x3 = 0.15, w.x = -0.05
    d.world.refresh_senses();
    d.step();
    CHECK(d.agent(0).module == foraging_module);
  }
}

TEST_CASE("SurvivalWorld: selector input and module states on a hand-placed scene", "[survival_world]") {
  SurvivalConfig c = still_config(2);
  SurvivalWorld world(c, survival::paper_genotype_layout(c.genotype), 21);
  // Robot 0 at (1, 1) heading 0: camera at (1.08, 1).
  const Vec2 camera{1.08, 1.0};
  const auto ray = [&](double deg, double distance) {
    return camera + Vec2{std::cos(deg * pi / 180.0), std::sin(deg * pi / 180.0)} * distance;
  };
  world.mutable_poses()[0] = {{1.0, 1.0}, 0.0};
  park_batteries(world);
  // Robot 1 parked behind robot 0 (its centre 0.9 m behind the camera: nothing of it is in robot 0's view).
  world.mutable_poses()[1] = {{0.3, 0.5}, 0.0};
  for (int k = 0; k < 4; ++k) world.refresh_senses();  // every memory: not seen for more than three steps

  SECTION("nothing visible: x3 = x4 = x5 = -1 and the third not-visible state") {
    const auto x = world.selector_input(0, 250.0, 500.0);
    CHECK(x(0) == 1.0);
    CHECK(x(1) == 0.5);
    CHECK(x(2) == -1.0);
    CHECK(x(3) == -1.0);
    CHECK(x(4) == -1.0);
    CHECK(world.foraging_state_of(0).special == not_visible::not_seen);
    CHECK(world.mating_state_of(0).special == not_visible::not_seen);
  }

  SECTION("a battery at -30 deg, 0.6 m and a robot facing us with its face at 20 deg, 0.5 m") {
    world.mutable_batteries().set_position(0, ray(-30.0, 0.6));
    // Robot 1 heads 200 deg, straight at the camera: its face (0.11 m ahead of its centre) at 20 deg, 0.5 m;
    // its tail LED (0.10 m behind the centre) on the same ray at 0.5 + 0.21 = 0.71 m, hidden by its front (seen
    // only from behind, the default 90 deg), so x4 = -1 (Section 3.4 "If no tail LED was visible").
    world.mutable_poses()[1] = {ray(20.0, 0.5 + 0.11), 200.0 * pi / 180.0};
    world.refresh_senses();
    const auto x = world.selector_input(0, 250.0, 500.0);
    CHECK(x(0) == 1.0);
    CHECK(x(1) == 0.5);                                      // 250 / 500
    CHECK(x(2) == Approx(1.0 - 0.6 / 1.2).margin(1e-12));    // 0.5
    CHECK(x(3) == -1.0);
    CHECK(x(4) == Approx(1.0 - 0.5 / 0.8).margin(1e-12));    // 0.375
    const auto f = world.foraging_state_of(0);
    CHECK(f.special == -1);
    CHECK(f.x[0] == Approx((-30.0 + 75.0) / 150.0).margin(1e-12));  // 0.3
    CHECK(f.x[1] == Approx(1.0 - 0.6 / 1.2).margin(1e-12));         // 0.5
    const auto m = world.mating_state_of(0);
    CHECK(m.special == -1);
    CHECK(m.selector == mating_selector::face);
    CHECK(m.x[0] == Approx((20.0 + 75.0) / 150.0).margin(1e-12));  // 0.633333
    CHECK(m.x[1] == Approx(1.0 - 0.5 / 0.8).margin(1e-12));        // 0.375

    SECTION("the targets leave the view: the side they were seen on for three steps, then not seen") {
      park_batteries(world);
      world.mutable_poses()[1] = {{0.3, 0.5}, 0.0};
      for (int k = 1; k <= 3; ++k) {
        world.refresh_senses();
        CHECK(world.selector_input(0, 250.0, 500.0)(2) == -1.0);
        CHECK(world.foraging_state_of(0).special == not_visible::seen_at_negative_angle);    // the battery at -30
        CHECK(world.mating_state_of(0).special == not_visible::seen_at_non_negative_angle);  // the face at +20
      }
      world.refresh_senses();
      CHECK(world.foraging_state_of(0).special == not_visible::not_seen);
      CHECK(world.mating_state_of(0).special == not_visible::not_seen);
    }
  }

  SECTION("a robot turned away: only its tail LED, at 20 deg, 0.7 m") {
    // Robot 1 heads 20 deg, away from the camera: the tail LED 0.10 m behind its centre at 0.7 m; the face
    // (0.11 m ahead of the centre, at 0.91 m) is turned away.
    world.mutable_poses()[1] = {ray(20.0, 0.7 + 0.10), 20.0 * pi / 180.0};
    world.refresh_senses();
    const auto x = world.selector_input(0, 100.0, 500.0);
    CHECK(x(1) == Approx(0.2));
    CHECK(x(2) == -1.0);
    CHECK(x(3) == Approx(1.0 - 0.7 / 1.2).margin(1e-12));  // 0.416667
    CHECK(x(4) == -1.0);
    const auto m = world.mating_state_of(0);
    CHECK(m.special == -1);
    CHECK(m.selector == mating_selector::tail_led);
    CHECK(m.x[0] == Approx((20.0 + 75.0) / 150.0).margin(1e-12));
    CHECK(m.x[1] == Approx(1.0 - 0.7 / 1.2).margin(1e-12));  // d_max = 1.2 m for tail LEDs
  }
}

TEST_CASE("SurvivalWorld: mating, the tail LEDs and the 50-step cooldown", "[survival_world]") {
  // Robot 0 always selects the mating module and initiates whenever its (uniformly random) action is the mating
  // action 0; robot 1 always forages and answers every invitation (Section 3.3). Nobody moves, so every
  // initiation outside the cooldown must succeed, and none inside it.
  SurvivalConfig c = still_config(2);
  const auto layout = survival::paper_genotype_layout(c.genotype);
  Driver d(c, 31, {always_mating(layout), always_foraging(layout)});
  face_to_face(d.world);
  park_batteries(d.world);
  d.world.refresh_senses();
  REQUIRE(in_infrared_range(d.world.poses()[0], d.world.poses()[1], c.robot, c.infrared));
  REQUIRE(in_infrared_range(d.world.poses()[1], d.world.poses()[0], c.robot, c.infrared));
  CHECK(d.world.tail_led_on(0));
  CHECK(d.world.tail_led_on(1));

  const auto initiated = [&] { return d.agent(0).module == mating_module && d.agent(0).action == kMatingAction; };
  const auto step_until_mating = [&](int limit) {
    for (int t = 1; t <= limit; ++t) {
      d.step();
      const bool mated = d.outcome(0).mating_partner >= 0;
      CHECK(mated == initiated());
      if (mated) return t;
      CHECK(d.outcome(1).mating_partner == -1);
      CHECK(d.outcome(0).reward == 0.0);
    }
    return -1;
  };

  const int first = step_until_mating(500);
  REQUIRE(first > 0);
  CHECK(d.outcome(0).mating_partner == 1);
  CHECK(d.outcome(1).mating_partner == 0);
  CHECK(d.outcome(0).reward == 1.0);  // Section 3.3: +1 per successful mating, to both
  CHECK(d.outcome(1).reward == 1.0);
  CHECK(d.outcome(0).energy_delta == -1.0);
  CHECK(d.outcome(1).energy_delta == -1.0);
  CHECK_FALSE(d.world.tail_led_on(0));  // "During this time the tail LED was turned off"
  CHECK_FALSE(d.world.tail_led_on(1));
  CHECK(d.agent(0).cooldown.remaining() == 50);
  CHECK(d.agent(1).cooldown.remaining() == 50);

  SECTION("50 steps without mating behaviour, then the LEDs are back on and the next initiation succeeds") {
    // After the mating step the cooldown covers the agent's next 50 steps: remaining = 50 - k after step k.
    for (int k = 1; k <= 50; ++k) {
      d.step();
      CHECK(d.agent(0).module == foraging_module);  // selected mating, but the cooldown forbids it
      CHECK(d.outcome(0).mating_partner == -1);
      CHECK(d.outcome(1).mating_partner == -1);
      CHECK(d.agent(0).cooldown.remaining() == 50 - k);
      CHECK(d.world.tail_led_on(0) == (k == 50));
      CHECK(d.world.tail_led_on(1) == (k == 50));
    }
    d.step();
    CHECK(d.agent(0).module == mating_module);  // step 51 after the mating: free again
    const bool mated_now = d.outcome(0).mating_partner >= 0;
    CHECK(mated_now == initiated());
    if (!mated_now) CHECK(step_until_mating(500) > 0);
  }

  SECTION("a battery capture ends the cooldown at once: LED back on, mating behaviour allowed") {
    for (int k = 1; k <= 5; ++k) d.step();
    CHECK(d.agent(0).cooldown.remaining() == 45);
    // Robot 0 forages during its cooldown, so both magnets are on: a pack on each jaw.
    d.battery_on_jaw(0, 0);
    d.battery_on_jaw(1, 1);
    d.world.refresh_senses();
    d.step();
    CHECK(d.outcome(0).task_events == 1);
    CHECK(d.outcome(1).task_events == 1);
    CHECK(d.outcome(0).reward == 1.0);
    CHECK_FALSE(d.agent(0).cooldown.active());
    CHECK_FALSE(d.agent(1).cooldown.active());
    CHECK(d.world.tail_led_on(0));
    CHECK(d.world.tail_led_on(1));
    d.step();
    CHECK(d.agent(0).module == mating_module);  // 7 steps after the mating, not 51
    const bool mated_now = d.outcome(0).mating_partner >= 0;
    CHECK(mated_now == initiated());
    if (!mated_now) CHECK(step_until_mating(500) > 0);
  }
}

TEST_CASE("SurvivalWorld: only one of the two needs to be out of cooldown to block a mating", "[survival_world]") {
  // After a mating, only robot 1 captures a battery: robot 0's agent is still in its cooldown (no mating
  // behaviour, does not answer), so robot 1's LED is on again but no mating can happen until step 51.
  SurvivalConfig c = still_config(2);
  const auto layout = survival::paper_genotype_layout(c.genotype);
  // Both always select mating; robot 1 initiates too.
  Driver d(c, 32, {always_mating(layout), always_mating(layout)});
  face_to_face(d.world);
  park_batteries(d.world);
  d.world.refresh_senses();
  int first = -1;
  for (int t = 1; t <= 500 && first < 0; ++t) {
    d.step();
    if (d.outcome(0).mating_partner >= 0) first = t;
  }
  REQUIRE(first > 0);
  d.step();  // both forced to forage (magnets on)
  d.battery_on_jaw(0, 1);
  d.world.refresh_senses();
  d.step();
  CHECK(d.outcome(1).task_events == 1);
  CHECK(d.outcome(0).task_events == 0);
  CHECK(d.world.tail_led_on(1));
  CHECK_FALSE(d.world.tail_led_on(0));
  for (int k = 3; k <= 50; ++k) {
    d.step();
    CHECK(d.agent(0).module == foraging_module);
    CHECK(d.outcome(0).mating_partner == -1);
    CHECK(d.outcome(1).mating_partner == -1);
  }
}

TEST_CASE("SurvivalWorld: a mating needs both robots in each other's range before and after the actions",
          "[survival_world]") {
  // Robot 0 stands still and selects mating (initiating with probability 1/7); robot 1 forages, and every
  // foraging action is the turn in place (167, -167): omega = -334 mm/s / 0.12 m = -2.783 rad/s, -0.668 rad per
  // step. Robot 1 starts turned 0.668 rad to the left of facing robot 0, so its heading sweeps through the
  // infrared cone: some steps are in range before and after, some only before or only after (Section 3.2).
  SurvivalConfig c = still_config(2);
  c.robot.wheel_base = 0.12;  // the first model's, for the turn above
  // The first models' tail LED seen all round, for which the scene was built: robot 0's learning (and so when it
  // initiates) depends on what it sees of robot 1.
  c.vision.tail_led_visible_half_angle = std::numbers::pi;
  for (auto& a : c.task.foraging_actions) a = {167.0, -167.0};
  const auto layout = survival::paper_genotype_layout(c.genotype);
  Driver d(c, 33, {always_mating(layout), always_foraging(layout)});
  d.world.mutable_poses()[0] = {{1.0, 1.25}, 0.0};
  d.world.mutable_poses()[1] = {{1.5, 1.25}, pi + 0.668};
  park_batteries(d.world);
  d.world.refresh_senses();
  const auto mutual = [&](const Pose& a, const Pose& b) {
    return in_infrared_range(a, b, c.robot, c.infrared) && in_infrared_range(b, a, c.robot, c.infrared);
  };
  int both = 0;
  int only_one = 0;
  for (int t = 0; t < 600; ++t) {
    const std::vector<Pose> before(d.world.poses().begin(), d.world.poses().end());
    const bool answerer_receptive = !d.agent(1).cooldown.active();
    d.step();
    const std::vector<Pose> after(d.world.poses().begin(), d.world.poses().end());
    const bool initiated = d.agent(0).module == mating_module && d.agent(0).action == kMatingAction;
    const bool in_before = mutual(before[0], before[1]);
    const bool in_after = mutual(after[0], after[1]);
    if (initiated && answerer_receptive) {
      both += (in_before && in_after) ? 1 : 0;
      only_one += (in_before != in_after) ? 1 : 0;
    }
    CHECK((d.outcome(0).mating_partner == 1) == (initiated && answerer_receptive && in_before && in_after));
    CHECK((d.outcome(1).mating_partner == 0) == (d.outcome(0).mating_partner == 1));
  }
  CHECK(both > 0);      // the scene did produce matings
  CHECK(only_one > 0);  // and initiations that had to fail on the before/after rule
}

TEST_CASE("SurvivalWorld: the first step of a time-sharing re-initializes the selected module", "[survival_world]") {
  // Algorithm 2 lines 2-3: m_old = -1 on the first step, so the module's learner clears its traces and starts
  // from the observed state (Algorithm 3 lines 2-7) even when the same module ran before.
  SurvivalConfig c;  // the paper's actions: the robot drives and its state changes
  const auto layout = survival::paper_genotype_layout(c.genotype);
  c.robots = 1;
  Driver d(c, 34, {make_genotype(layout, {-1, 0, 0, 0, 0}, 0.1, 0.9, 0.9, 1.0)});
  d.step();
  CHECK(d.agent(0).module_switch.previous() == embevo::ModuleSwitch::none);
  // gamma lambda = 0.81: the traces of every visited tile stay non-zero, so they pile up as the state changes.
  for (int t = 0; t < 1000 && d.agent(0).foraging.active_trace_rows() <= static_cast<int>(kTilings); ++t) d.step();
  CHECK(d.agent(0).module_switch.previous() == foraging_module);
  REQUIRE(d.agent(0).foraging.active_trace_rows() > static_cast<int>(kTilings));
  d.first = true;  // a new time-sharing of the same agent
  d.step();
  CHECK(d.agent(0).module_switch.previous() == embevo::ModuleSwitch::none);
  CHECK(d.agent(0).foraging.active_trace_rows() <= static_cast<int>(kTilings));  // only the current state's tiles
}

TEST_CASE("SurvivalWorld: an idle robot stands still, shows no tail LED and never mates", "[survival_world]") {
  SECTION("facing an initiator inside its infrared range") {
    SurvivalConfig c = still_config(2);
    const auto layout = survival::paper_genotype_layout(c.genotype);
    Driver d(c, 41, {embevo::Genotype{}, always_mating(layout)});
    face_to_face(d.world);
    park_batteries(d.world, 1);
    d.battery_on_jaw(0, 0);  // on the idle robot's jaw: its magnet is off
    d.world.refresh_senses();
    const Pose start = d.world.poses()[0];
    const Vec2 pack = d.world.batteries().position(0);
    int initiations = 0;
    for (int t = 0; t < 300; ++t) {
      d.step();
      if (d.agent(1).module == mating_module && d.agent(1).action == kMatingAction) ++initiations;
      CHECK(d.outcome(1).mating_partner == -1);
      // The world writes nothing for an idle robot.
      CHECK(d.outcome(0).mating_partner == -1);
      CHECK(d.outcome(0).task_events == 0);
      CHECK(d.outcome(0).energy_delta == 0.0);
      CHECK(d.outcome(0).reward == 0.0);
      CHECK_FALSE(d.world.tail_led_on(0));
    }
    CHECK(initiations > 10);  // 300 steps at probability 1/7: about 43
    CHECK(d.world.poses()[0].position.x == start.position.x);
    CHECK(d.world.poses()[0].position.y == start.position.y);
    CHECK(d.world.poses()[0].heading == start.heading);
    CHECK(d.world.batteries().position(0).x == pack.x);
    CHECK(d.world.batteries().position(0).y == pack.y);
  }

  SECTION("its tail LED goes dark for the other robots' cameras") {
    SurvivalConfig c = still_config(2);
    const auto layout = survival::paper_genotype_layout(c.genotype);
    Driver d(c, 42, {embevo::Genotype{}, always_foraging(layout)});
    // Robot 0 turned away from robot 1: its tail LED (1.10, 1.25) is 0.42 m straight ahead of robot 1's camera
    // (1.52, 1.25).
    d.world.mutable_poses()[0] = {{1.0, 1.25}, pi};
    d.world.mutable_poses()[1] = {{1.6, 1.25}, pi};
    park_batteries(d.world);
    d.world.refresh_senses();
    CHECK(d.world.tail_led_on(0));  // a new world's LEDs are on
    REQUIRE(d.world.percept(1).tail.visible);
    CHECK(d.world.percept(1).tail.distance == Approx(0.42).margin(1e-12));
    d.step();
    CHECK_FALSE(d.world.tail_led_on(0));
    CHECK_FALSE(d.world.percept(1).tail.visible);
    CHECK(d.world.selector_input(1, 400.0, 500.0)(3) == -1.0);
  }

  SECTION("among robots driving with the paper's actions") {
    SurvivalConfig c;  // paper settings
    const auto layout = survival::paper_genotype_layout(c.genotype);
    embevo::Rng rng(43);
    std::vector<embevo::Genotype> g{embevo::Genotype{}};
    for (int r = 1; r < c.robots; ++r) g.push_back(layout.random(rng));
    Driver d(c, 43, g);
    const std::vector<Pose> start(d.world.poses().begin(), d.world.poses().end());
    for (int t = 0; t < 500; ++t) {
      d.step();
      for (int r = 1; r < c.robots; ++r) CHECK(d.outcome(r).mating_partner != 0);
      CHECK_FALSE(d.world.tail_led_on(0));
    }
    CHECK(d.world.poses()[0].position.x == start[0].position.x);
    CHECK(d.world.poses()[0].position.y == start[0].position.y);
    CHECK(d.world.poses()[0].heading == start[0].heading);
    double moved = 0.0;
    for (std::size_t r = 1; r < start.size(); ++r) moved += (d.world.poses()[r].position - start[r].position).norm();
    CHECK(moved > 0.1);  // the others did drive
  }
}

TEST_CASE("SurvivalWorld under the scheduler: an agent that never captures dies in its 401st step",
          "[survival_world]") {
  // No battery in the arena: E = 400 - t after t steps; E = 0 after step 400 is still alive (death is E < 0,
  // Algorithm 1 line 16), E = -1 after step 401. The lifetime 2 x 300 = 600 spans two time-sharings.
  SurvivalConfig c;
  c.robots = 1;
  c.batteries.count = 0;
  c.evolution.num_virtual_agents = 1;
  c.evolution.num_time_sharings = 2;
  c.evolution.time_sharing_steps = 300;
  c.evolution.generations = 1;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  SurvivalWorld world(c, layout, 51);
  std::vector<StoredRecord> records;
  Evolution evolution(world, layout, c.evolution, 52, {}, Recorder{&records});
  for (int t = 1; t <= 400; ++t) {
    evolution.run_step();
    REQUIRE(evolution.alive(0, 0));
    CHECK(evolution.energy(0, 0) == 400.0 - t);
  }
  evolution.run_step();
  REQUIRE(records.size() == 1);
  CHECK(records[0].steps_lived == 401);
  CHECK_FALSE(records[0].survived);
  CHECK(records[0].final_energy == -1.0);
  CHECK(records[0].task_events == 0);
  CHECK(evolution.agent_steps() == 401);
  CHECK(evolution.finished());
}

TEST_CASE("SurvivalWorld under the scheduler: the energy never exceeds E_max", "[survival_world]") {
  // A pack on the jaw before every step of an always-foraging, never-moving agent: +99 per step, capped at 500:
  // 400 -> 499 -> 500 -> 500 ...
  SurvivalConfig c = still_config(1);
  c.batteries.count = 1;
  c.evolution.num_virtual_agents = 1;
  c.evolution.num_time_sharings = 1;
  c.evolution.time_sharing_steps = 20;
  c.evolution.generations = 1;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  SurvivalWorld world(c, layout, 61);
  std::vector<StoredRecord> records;
  Evolution evolution(world, layout, c.evolution, 62, {}, Recorder{&records});
  const std::vector<embevo::Genotype> population{always_foraging(layout)};
  evolution.set_population(population);
  double expected = 400.0;
  for (int t = 1; t <= 20; ++t) {
    const Pose& p = world.poses()[0];
    world.mutable_batteries().set_position(0, p.to_world(c.robot.jaw));
    world.refresh_senses();
    evolution.run_step();
    expected = std::min(expected + 99.0, 500.0);
    if (t < 20) {
      CHECK(evolution.energy(0, 0) == expected);
      CHECK(evolution.energy(0, 0) <= c.evolution.max_energy);
    }
  }
  REQUIRE(records.size() == 1);
  CHECK(records[0].task_events == 20);
  CHECK(records[0].survived);
  CHECK(records[0].final_energy == 500.0);
  CHECK(records[0].steps_lived == 20);
}

TEST_CASE("SurvivalWorld: robots never overlap and stay inside the walls during a real evolution",
          "[survival_world]") {
  SurvivalConfig c;  // the paper's arena, robots, actions and noise
  c.evolution.num_virtual_agents = 2;
  c.evolution.time_sharing_steps = 200;
  c.evolution.generations = 1000;  // never reached here
  const auto layout = survival::paper_genotype_layout(c.genotype);
  SurvivalWorld world(c, layout, 71);
  embevo::EmbodiedEvolution<SurvivalWorld> evolution(world, layout, c.evolution, 72);
  std::vector<Pose> start(world.poses().begin(), world.poses().end());
  double path = 0.0;
  int captures_seen = 0;
  std::vector<Vec2> packs(world.batteries().positions().begin(), world.batteries().positions().end());
  for (int t = 0; t < 3000; ++t) {
    const std::vector<Pose> before(world.poses().begin(), world.poses().end());
    evolution.run_step();
    REQUIRE(configuration_is_free(world.poses(), c.robot, c.arena));  // exact test, no tolerance
    for (std::size_t r = 0; r < before.size(); ++r) path += (world.poses()[r].position - before[r].position).norm();
    for (int k = 0; k < world.batteries().count(); ++k) {
      const Vec2 p = world.batteries().position(k);
      REQUIRE(p.x >= c.batteries.wall_margin);
      REQUIRE(p.x <= c.arena.width - c.batteries.wall_margin);
      REQUIRE(p.y >= c.batteries.wall_margin);
      REQUIRE(p.y <= c.arena.height - c.batteries.wall_margin);
      if (p.x != packs[static_cast<std::size_t>(k)].x || p.y != packs[static_cast<std::size_t>(k)].y) ++captures_seen;
      packs[static_cast<std::size_t>(k)] = p;
    }
  }
  CHECK(path > 10.0);         // 4 robots x 3000 steps: they did move (at most 0.06 m per step each)
  CHECK(captures_seen > 0);   // and packs were captured and relocated
}

TEST_CASE("SurvivalWorld: the same seeds give the same run, another seed another", "[survival_world]") {
  SurvivalConfig c;
  c.evolution.num_virtual_agents = 2;
  c.evolution.time_sharing_steps = 100;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  const auto poses_after = [&](std::uint64_t world_seed, std::uint64_t evolution_seed, int steps) {
    SurvivalWorld world(c, layout, world_seed);
    embevo::EmbodiedEvolution<SurvivalWorld> evolution(world, layout, c.evolution, evolution_seed);
    for (int t = 0; t < steps; ++t) evolution.run_step();
    std::vector<double> state;
    for (const Pose& p : world.poses()) state.insert(state.end(), {p.position.x, p.position.y, p.heading});
    for (const Vec2& b : world.batteries().positions()) state.insert(state.end(), {b.x, b.y});
    return state;
  };
  const auto a = poses_after(81, 82, 600);
  CHECK(a == poses_after(81, 82, 600));
  CHECK(a != poses_after(83, 82, 600));
  CHECK(a != poses_after(81, 84, 600));
}

TEST_CASE("SurvivalWorld: invalid configurations are rejected with the parameter's name", "[survival_world]") {
  const auto layout = survival::paper_genotype_layout();
  const auto built = [&](const SurvivalConfig& c) -> std::string {
    try {
      SurvivalWorld world(c, layout, 1);
      (void)world.make_agent({0, 0});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  // SurvivalWorld::validate makes the same checks without building anything, with the same message.
  const auto message = [&](const SurvivalConfig& c) -> std::string {
    std::string checked;
    try {
      SurvivalWorld::validate(c, layout);
    } catch (const std::invalid_argument& e) {
      checked = e.what();
    }
    CHECK(checked == built(c));
    return checked;
  };
  SurvivalConfig c;
  CHECK(message(c).empty());
  c.robots = 0;
  CHECK_THAT(message(c), Catch::Contains("robots"));
  c = SurvivalConfig{};
  c.robots = static_cast<int>(kMaxRobots) + 1;
  CHECK_THAT(message(c), Catch::Contains("robots"));
  c = SurvivalConfig{};
  c.vision.face_range = -1.0;
  CHECK_THAT(message(c), Catch::Contains("face_range"));
  c = SurvivalConfig{};
  c.batteries.radius = 0.0;
  CHECK_THAT(message(c), Catch::Contains("BatteryConfig::radius"));
  c = SurvivalConfig{};
  c.batteries.wall_margin = c.arena.width;  // no room left for a pack
  CHECK_THAT(message(c), Catch::Contains("wall_margin"));
  c = SurvivalConfig{};
  c.learning.angle_tiles = 0;
  CHECK_THAT(message(c), Catch::Contains("Config::tiles[0]"));
  c = SurvivalConfig{};
  c.learning.angle_centres = 5;  // 5 x 3 + 3 = 18 potential parameters, the genotype has 15
  CHECK_THAT(message(c), Catch::Contains("v_foraging"));
}

namespace {

// Steps until robot 0 and robot 1 mate (at most `limit` steps); returns the step count, or -1.
int step_until_mated(Driver& d, int limit) {
  for (int t = 1; t <= limit; ++t) {
    d.step();
    if (d.outcome(0).mating_partner >= 0) return t;
  }
  return -1;
}

}  // namespace

TEST_CASE("SurvivalWorld: with cooldown_answers an agent in its cooldown still answers (Section 3.3)",
          "[survival_world]") {
  // Both always select mating. After their mating only robot 1 captures a pack, so its cooldown ends; robot 0's
  // runs on. Robot 1 initiates again: robot 0 answers although cooling down, and its cooldown restarts.
  SurvivalConfig c = still_config(2);
  c.task.cooldown_answers = true;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  Driver d(c, 32, {always_mating(layout), always_mating(layout)});
  face_to_face(d.world);
  park_batteries(d.world);
  d.world.refresh_senses();
  REQUIRE(step_until_mated(d, 500) > 0);
  d.step();
  d.battery_on_jaw(0, 1);
  d.world.refresh_senses();
  d.step();
  REQUIRE(d.outcome(1).task_events == 1);
  REQUIRE(d.agent(0).cooldown.active());
  REQUIRE_FALSE(d.agent(1).cooldown.active());
  CHECK_FALSE(d.world.tail_led_on(0));  // the LED stays off during the cooldown, answering or not
  int t = 0;
  while (t < 45 && d.outcome(0).mating_partner < 0) {
    d.step();
    ++t;
    CHECK(d.agent(0).module == foraging_module);  // robot 0 itself cannot run its mating behaviour
  }
  REQUIRE(d.outcome(0).mating_partner == 1);  // before robot 0's 50 steps are over
  CHECK(d.agent(1).action == kMatingAction);
  CHECK(d.agent(1).module == mating_module);
  CHECK(d.agent(0).cooldown.remaining() == 50);
}

TEST_CASE("SurvivalWorld: cooldown_mating = mating_without_mating_action runs the mating module without action 0",
          "[survival_world]") {
  SurvivalConfig c = still_config(2);
  c.task.cooldown_mating = CooldownMating::mating_without_mating_action;
  const auto layout = survival::paper_genotype_layout(c.genotype);
  Driver d(c, 33, {always_mating(layout), always_foraging(layout)});
  face_to_face(d.world);
  park_batteries(d.world);
  d.world.refresh_senses();
  REQUIRE(step_until_mated(d, 500) > 0);
  std::array<int, kMatingActions> counts{};
  for (int k = 1; k <= 50; ++k) {
    d.step();
    REQUIRE(d.agent(0).module == mating_module);
    ++counts[static_cast<std::size_t>(d.agent(0).action)];
    CHECK(d.outcome(0).mating_partner == -1);
  }
  CHECK(counts[kMatingAction] == 0);
  for (int a = 1; a < kMatingActions; ++a) CHECK(counts[static_cast<std::size_t>(a)] > 0);  // 50 uniform draws over 6
  // Out of the cooldown the mating action is back.
  CHECK(step_until_mated(d, 500) > 0);
}

TEST_CASE("SurvivalWorld: the cooldown's clock and its carry-over across time-sharings", "[survival_world]") {
  // Agent A on robot 0 mates with robot 1, controls 10 more steps (40 left), then agent B controls robot 0 for
  // 30 steps, then A again. Agent clock: A resumes with 40 left; world clock: 40 - 30 = 10 left; without
  // carry-over the cooldown ends with A's time-sharing.
  struct Case {
    CooldownClock clock;
    bool carries_over;
    int remaining_when_back;
  };
  for (const Case k : {Case{CooldownClock::agent, true, 40}, Case{CooldownClock::world, true, 10},
                       Case{CooldownClock::agent, false, 0}}) {
    SurvivalConfig c = still_config(2);
    c.task.cooldown_clock = k.clock;
    c.task.cooldown_carries_over = k.carries_over;
    const auto layout = survival::paper_genotype_layout(c.genotype);
    Driver d(c, 35, {always_mating(layout), always_foraging(layout)});
    face_to_face(d.world);
    park_batteries(d.world);
    d.world.refresh_senses();
    REQUIRE(step_until_mated(d, 500) > 0);
    for (int t = 0; t < 10; ++t) d.step();
    REQUIRE(d.agent(0).cooldown.remaining() == 40);
    // Agent B (a fresh agent, foraging) takes robot 0 for 30 steps; A waits.
    SurvivalAgent a = d.agents[0];
    d.agents[0] = d.world.make_agent({0, 1});
    const embevo::Genotype b_genotype = always_foraging(layout);  // B's agent views it: it must outlive B's steps
    d.world.begin_lifetime(d.agents[0], b_genotype, {0, 1});
    d.first = true;
    for (int t = 0; t < 30; ++t) d.step();
    d.agents[0] = a;
    d.first = true;
    d.step();  // A's first step back: the cooldown is caught up before it decides, then ticks once
    CHECK(d.agent(0).cooldown.remaining() == std::max(k.remaining_when_back - 1, 0));
    CHECK(d.agent(0).module == (k.remaining_when_back > 0 ? foraging_module : mating_module));
  }
}

TEST_CASE("SurvivalWorld: the learning readings reach the learners and the coders", "[survival_world]") {
  SurvivalConfig c;
  c.learning.step_divisor = embevo::StepDivisor::active_features;
  c.learning.special_tiles = embevo::SpecialTiles::per_tiling;
  const SurvivalWorld world(c, survival::paper_genotype_layout(c.genotype), 3);
  const SurvivalAgent agent = world.make_agent({0, 0});
  CHECK(agent.foraging.step_divisor() == embevo::StepDivisor::active_features);
  CHECK(agent.mating.step_divisor() == embevo::StepDivisor::active_features);
  CHECK(world.foraging_coder().num_features() == 180 + 9);
  CHECK(world.mating_coder().num_features() == 360 + 9);
  CHECK(world.foraging_coder().active(embevo::FeatureState<2>::special_state(1)).size() == 3);
}
