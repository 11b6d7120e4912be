// embevo::evaluate_lifetime (include/embevo/evolution/lifetime_evaluation.hpp) on the scripted mock world:
// one continuous control period per robot, Algorithm 1's energy rules, idle robots, the per-step callback.
#include <embevo/evolution/lifetime_evaluation.hpp>

#include "support/mock_world.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

TEST_CASE("evaluate_lifetime: one continuous period per robot, first_step only at t = 0, begin_lifetime once") {
  mock::World world(2);
  const std::vector<embevo::Genotype> genotypes{{1.0, 2.0}, {3.0}};
  int calls = 0;
  const auto records = embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes),
                                                 embevo::LifetimeConfig{10, 400.0, 500.0},
                                                 [&](int t, auto slots) {
                                                   CHECK(t == calls);
                                                   CHECK(slots.size() == 2);
                                                   ++calls;
                                                 });
  CHECK(calls == 10);
  REQUIRE(records.size() == 2);
  for (int r = 0; r < 2; ++r) {
    CHECK(records[static_cast<std::size_t>(r)].steps_lived == 10);
    CHECK(records[static_cast<std::size_t>(r)].survived);
    CHECK(records[static_cast<std::size_t>(r)].final_energy == 390.0);  // -1 per step
    for (long s = 1; s <= 10; ++s) CHECK(world.at(s, r).first_step == (s == 1));
  }
  CHECK(world.at(1, 0).energy == 400.0);
  CHECK(world.at(10, 1).energy == 391.0);
  CHECK(world.stale_outcomes == 0);
}

TEST_CASE("evaluate_lifetime: energy capped at E_max, death at E < 0 makes the robot idle from the next step") {
  mock::World world(2);
  // Robot 0 gains 300 in step 1 (400 + 300 - 1 capped at 500), robot 1 loses 401 in step 3 (400 - 2 - 401 < 0).
  world.script = [](long step, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
    if (robot == 0 && step == 1) o.energy_delta += 300.0;
    if (robot == 1 && step == 3) o.energy_delta -= 400.0;
    if (robot == 0 && step == 2) {
      o.mating_partner = 1;
      o.task_events = 2;
      o.reward = 1.5;
    }
  };
  const std::vector<embevo::Genotype> genotypes{{0.0}, {0.0}};
  const auto records = embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes),
                                                 embevo::LifetimeConfig{6, 400.0, 500.0});
  CHECK(world.at(2, 0).energy == 500.0);  // capped after step 1
  CHECK(records[0].final_energy == 495.0);
  CHECK(records[0].matings == 1);
  CHECK(records[0].task_events == 2);
  CHECK(records[0].reward_sum == 1.5);
  CHECK(records[1].steps_lived == 3);
  CHECK_FALSE(records[1].survived);
  CHECK(records[1].final_energy == 400.0 - 3.0 - 400.0);
  for (long s = 4; s <= 6; ++s) CHECK(world.at(s, 1).agent_id == -1);  // idle after death
}

TEST_CASE("evaluate_lifetime: an empty genotype leaves its robot idle; bad inputs are rejected") {
  mock::World world(2);
  const std::vector<embevo::Genotype> genotypes{{}, {1.0}};
  const auto records =
      embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes), embevo::LifetimeConfig{3});
  CHECK(records[0].steps_lived == 0);
  CHECK_FALSE(records[0].survived);
  for (long s = 1; s <= 3; ++s) CHECK(world.at(s, 0).agent_id == -1);
  CHECK(records[1].steps_lived == 3);
  const std::vector<embevo::Genotype> one{{1.0}};
  CHECK_THROWS_AS(embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(one), embevo::LifetimeConfig{}),
                  std::invalid_argument);
  CHECK_THROWS_AS(embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes),
                                            embevo::LifetimeConfig{5, 600.0, 500.0}),
                  std::invalid_argument);
}

TEST_CASE("evaluate_lifetime: agent ids {r, 0}, the generation hook once per live robot, E_init after 0 steps") {
  mock::World world(3);
  const std::vector<embevo::Genotype> genotypes{{1.0}, {}, {2.0}};
  const auto records =
      embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes), embevo::LifetimeConfig{0});
  REQUIRE(world.generation_starts.size() == 2);  // robots 0 and 2; robot 1 stays idle
  CHECK(world.generation_starts[0].robot == 0);
  CHECK(world.generation_starts[1].robot == 2);
  CHECK(world.generation_starts[1].generation == 0);
  CHECK(records[0].final_energy == 400.0);  // E_init: no step taken
  CHECK(records[0].survived);
  CHECK(records[1].final_energy == 0.0);
  CHECK(world.steps() == 0);
}

TEST_CASE("evaluate_lifetime: a NaN energy change or a partner that is not another live robot is the world's error") {
  const auto fails_with = [](mock::World::Script script) {
    mock::World world(3);
    world.script = std::move(script);
    const std::vector<embevo::Genotype> genotypes{{0.0}, {0.0}, {}};  // robot 2 idle
    std::string message;
    try {
      (void)embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes), embevo::LifetimeConfig{5});
    } catch (const std::logic_error& e) {
      message = e.what();
    }
    return message;
  };
  CHECK_THAT(fails_with([](long step, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
               if (step == 2 && robot == 1) o.mating_partner = 1;
             }),
             Catch::Contains("robot 1") && Catch::Contains("mating_partner 1"));
  CHECK_THAT(fails_with([](long, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
               if (robot == 0) o.mating_partner = 2;  // idle
             }),
             Catch::Contains("mating_partner 2"));
  CHECK_THAT(fails_with([](long, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
               if (robot == 0) o.mating_partner = 3;  // not a robot
             }),
             Catch::Contains("mating_partner 3"));
  CHECK_THAT(fails_with([](long step, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
               if (step == 3 && robot == 0) o.energy_delta = std::nan("");
             }),
             Catch::Contains("NaN energy_delta"));
  CHECK(fails_with([](long, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
          if (robot == 0) o.mating_partner = 1;
          if (robot == 1) o.mating_partner = 0;
        }).empty());  // a valid mating
}

TEST_CASE("evaluate_lifetime: a bad report of the world is one std::logic_error (world.hpp's check)") {
  // Robot 1 dies in step 1; in step 2 robot 0 reports a mating with it (idle now), or a NaN, or itself.
  for (const int partner : {1, -1, 0}) {
    mock::World world(2);
    world.script = [&](long step, int robot, const mock::World::Slot&, embevo::StepOutcome& o) {
      if (robot == 1 && step == 1) o.energy_delta = -1000.0;
      if (robot == 0 && step == 2) {
        o.mating_partner = partner;
        if (partner == -1) o.energy_delta = std::nan("");
      }
    };
    const std::vector<embevo::Genotype> genotypes{{0.0}, {0.0}};
    const char* expected = partner == 1 ? "that robot is idle" : partner == -1 ? "NaN" : "mate with itself";
    CHECK_THROWS_WITH(embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes),
                                                embevo::LifetimeConfig{4, 400.0, 500.0}),
                      Catch::Contains("evaluate_lifetime") && Catch::Contains("robot 0") && Catch::Contains(expected));
  }
}
