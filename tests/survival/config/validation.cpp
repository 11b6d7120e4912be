// validate() and the rules between keys (examples/survival/config/validation.hpp): each rule at its boundary
// (hand-computed), its message naming the key and the values, the per-key ranges applied to a config built in
// code, and configurations that pass being configurations that run.
#include "survival/config/validation.hpp"

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

using namespace survival;

namespace {

std::string error_of(const SurvivalConfig& c) {
  try {
    validate(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string key_of(const SurvivalConfig& c) {
  try {
    validate(c);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "";
}

}  // namespace

TEST_CASE("validate: the paper's configuration and its small arena pass", "[validation]") {
  CHECK(error_of(SurvivalConfig{}).empty());
  CHECK(error_of(small_arena(SurvivalConfig{})).empty());
}

TEST_CASE("validate: a config built in code is held to the keys' ranges", "[validation]") {
  SurvivalConfig c;
  c.vision.battery_range = std::numeric_limits<double>::quiet_NaN();
  CHECK(error_of(c) == "vision.battery_range: expected a number in (0, 100], got nan");
  c = SurvivalConfig{};
  c.evolution.genetic_operators.mutation_stddev = std::numeric_limits<double>::infinity();
  CHECK(error_of(c) == "evolution.mutation_stddev: expected a number in [0, 10], got inf");
  c = SurvivalConfig{};
  c.robots = 0;
  CHECK(error_of(c) == "robots: expected an integer in [1, 16], got 0");
  c = SurvivalConfig{};
  c.infrared.half_angle = 4.0;  // 229 degrees
  CHECK_THAT(error_of(c), Catch::StartsWith("infrared.half_angle_deg: expected a number in [0, 180], got 229.18"));
}

TEST_CASE("validate: energies", "[validation]") {
  SurvivalConfig c;
  c.evolution.initial_energy = 500.0;  // = E_max: allowed
  CHECK(error_of(c).empty());
  c.evolution.initial_energy = 600.0;
  CHECK(error_of(c) == "evolution.initial_energy: expected at most evolution.max_energy (500), got 600");
}

TEST_CASE("validate: the sizes a run may reach", "[validation]") {
  SurvivalConfig c;
  // A lifetime of N_ts x T_ts steps: 1000 x 10000 = 1e7 is the most.
  c.evolution.num_time_sharings = 1000;
  c.evolution.time_sharing_steps = 10000;
  c.evolution.generations = 1;
  CHECK(key_of(c).empty());
  c.evolution.time_sharing_steps = 10001;
  CHECK(key_of(c) == "evolution.time_sharing_steps");
  // Agent-steps: runs x generations x robots x agents x lifetime <= 2^53 = 9007199254740992.
  c = SurvivalConfig{};
  c.run.runs = 10000;
  c.evolution.generations = 1000000;
  c.evolution.num_virtual_agents = 1000;
  c.robots = 1;
  c.run.save_every = 0;                   // (20008 saved generations of 1000 agents would not fit 2 GiB)
  c.evolution.time_sharing_steps = 300;  // lifetime 900: 1e4 x 1e6 x 1 x 1000 x 900 = 9e15 <= 9.007e15
  CHECK(key_of(c).empty());
  c.evolution.time_sharing_steps = 301;  // 9.03e15
  CHECK(key_of(c) == "evolution.generations");
  // Memory of the agents: 16 robots x 1000 agents with 100 x 100 tiles is 16000 x 16 x (5 x 30606 + 7 x 61209) B
  // = 150 GB.
  c = SurvivalConfig{};
  c.robots = 16;
  c.evolution.num_virtual_agents = 1000;
  c.learning.angle_tiles = 100;
  c.learning.distance_tiles = 100;
  CHECK(key_of(c) == "evolution.agents_per_robot");
  // The paper's learners (about 55 KB an agent) at the largest population, 16000 agents: 0.9 GB, allowed.
  c.learning.angle_tiles = 11;
  c.learning.distance_tiles = 4;
  c.arena.width = c.arena.height = 10.0;
  CHECK(key_of(c).empty());
  // Saved populations: every generation of 1e6 saved, 16000 agents x 62 genes.
  c.run.save_every = 1;
  c.evolution.generations = 1000000;
  c.evolution.num_time_sharings = 1;
  c.evolution.time_sharing_steps = 1;
  CHECK(key_of(c) == "run.save_every");
  c.run.save_every = 0;  // the figures' and the last: 8 populations, 8 x 16000 x (51 x 8 + 64) B = 60 MB
  CHECK(key_of(c).empty());
}

TEST_CASE("validate: centralized tournaments fit the population", "[validation]") {
  SurvivalConfig c;
  c.robots = 2;
  c.evolution.num_virtual_agents = 3;
  c.evolution.centralized.tournament_size = 7;
  CHECK(error_of(c).empty());  // embodied selection does not use it
  c.evolution.selection = embevo::SelectionScheme::centralized;
  CHECK(error_of(c) == "evolution.tournament_size: expected at most the population, robots x "
                       "evolution.agents_per_robot = 6, for centralized selection, got 7");
  c.evolution.centralized.tournament_size = 6;
  CHECK(error_of(c).empty());
}

TEST_CASE("validate: the body's points, the wheel base and the arena", "[validation]") {
  SurvivalConfig c;
  c.robot.camera = {5.0, 0.0};
  CHECK(error_of(c) == "robot.camera[0]: expected a number in [-1, 1], got 5");  // the key's own range first
  c.robot.camera = {0.08, 0.08};  // 0.113 m from the centre, radius 0.11
  CHECK_THAT(error_of(c), Catch::StartsWith("robot.camera: expected a point inside the body disc (at most "
                                            "robot.body_radius = 0.11 m from the centre), got (0.08, 0.08)"));
  c.robot.camera = {0.0, 0.11};  // on the rim: inside
  CHECK(error_of(c).empty());
  for (auto* p : {&c.robot.jaw, &c.robot.ir_port, &c.robot.face, &c.robot.tail_led}) {
    const Vec2 before = *p;
    *p = {-0.2, 0.0};
    CHECK_THAT(error_of(c), Catch::Contains("expected a point inside the body disc"));
    *p = before;
  }
  c.robot.wheel_base = 0.22;  // = the diameter: allowed
  CHECK(error_of(c).empty());
  c.robot.wheel_base = 0.23;
  CHECK(error_of(c) ==
        "robot.wheel_base: expected at most the body's diameter (2 x robot.body_radius = 0.22 m), got 0.23");
  c = SurvivalConfig{};
  c.arena.width = 0.2;
  c.batteries.wall_margin = 0.0;
  c.robots = 1;
  CHECK(key_of(c) == "arena.width");
  c = SurvivalConfig{};
  c.batteries.wall_margin = 1.25;
  CHECK(key_of(c) == "arena.battery_wall_margin");
}

TEST_CASE("validate: room for the robots and for every relocated pack (hand-computed areas)", "[validation]") {
  SurvivalConfig c;
  // Robots: (N - 1) pi (2r)^2 <= (W - 2r)(H - 2r) / 2. r = 0.11, a 1 m square: 0.78^2 / 2 = 0.3042 m^2; each
  // robot past the first excludes pi 0.22^2 = 0.15205 m^2: 2 robots fit (0.152), 3 do (0.304 <= 0.3042), 4 not.
  c.arena.width = c.arena.height = 1.0;
  c.batteries.count = 0;
  c.robots = 3;
  CHECK(key_of(c).empty());
  c.robots = 4;
  CHECK(key_of(c) == "robots");
  // Packs: the default robot excludes a disc of max(0.11 + 0.04, 0, 0.11 + 0.08) = 0.19 m; 4 robots and 7 other
  // packs of 2 x 0.04: 4 pi 0.0361 + 7 pi 0.0064 = 0.5944 m^2 of (2.5 - 0.08)^2 / 2 = 2.9282: fine.
  c = SurvivalConfig{};
  CHECK(key_of(c).empty());
  // capture_distance 1 (the case): discs of 1.11 m, 4 pi 1.2321 = 15.48 m^2: no room.
  c.batteries.capture_distance = 1.0;
  CHECK(key_of(c) == "arena.capture_distance");
  CHECK_THAT(error_of(c), Catch::Contains("a robot excludes a disc of radius 1.11 m"));
  // Just below the bound: 4 pi R^2 + 0.1407 <= 2.9282 -> R <= 0.4710.
  c.batteries.capture_distance = 0.47 - 0.11;
  CHECK(key_of(c).empty());
  c.batteries.capture_distance = 0.472 - 0.11;
  CHECK(key_of(c) == "arena.capture_distance");
  c = SurvivalConfig{};
  c.batteries.relocation_clearance = 0.9;
  CHECK(key_of(c) == "arena.relocation_clearance");
  c = SurvivalConfig{};
  c.batteries.count = 32;
  c.batteries.radius = 0.2;  // 31 pi 0.16 = 15.6 m^2
  CHECK(key_of(c) == "arena.batteries");
}

TEST_CASE("validate: steps, the camera's angles and ranges, the genotype's intervals", "[validation]") {
  SurvivalConfig c;
  // 250 mm/s: 0.22 m / 0.25 m/s = 0.88 s is the longest step.
  c.arena.step_seconds = 0.88;
  CHECK(key_of(c).empty());
  c.arena.step_seconds = 0.9;
  CHECK(error_of(c) == "arena.step_seconds: expected a step in which no wheel travels farther than the body's "
                       "diameter (0.22 m), got 0.225 m at 0.25 m/s (task.foraging_action_1)");
  c = SurvivalConfig{};
  c.vision.full_range_half_angle = c.vision.field_of_view_half_angle;
  CHECK(error_of(c) == "vision.full_range_half_angle_deg: expected less than vision.field_of_view_half_angle_deg "
                       "(75), got 75");
  c = SurvivalConfig{};
  c.vision.edge_range = 0.9;  // above face_range 0.8
  CHECK(error_of(c) == "vision.face_range: expected at least vision.edge_range (0.9 m), got 0.8");
  c = SurvivalConfig{};
  c.genotype.gamma_init = {0.6, 0.4};
  CHECK(key_of(c) == "genotype.gamma_range");
  c = SurvivalConfig{};
  c.learning.angle_centres = 5;  // the genotype's shaping sizes not updated by hand
  CHECK(key_of(c) == "learning.angle_centres");
  c.genotype.num_foraging_shaping = foraging_shaping_genes(c.learning);
  c.genotype.num_mating_shaping = mating_shaping_genes(c.learning);
  CHECK(key_of(c).empty());
}

TEST_CASE("validate: every rule documented names a key of the description", "[validation]") {
  std::vector<KeyEntry> entries;
  SurvivalConfig defaults;
  auto documenter = ConfigBinder::documenter(entries);
  describe(documenter, defaults);
  for (const auto& rule : config_rules()) {
    INFO(rule.key);
    CHECK(std::any_of(entries.begin(), entries.end(), [&](const KeyEntry& e) { return e.key == rule.key; }));
    CHECK_FALSE(rule.requirement.empty());
    CHECK(rule.check(defaults).empty());
  }
}

TEST_CASE("validate: what passes builds and runs (no library check left to fail)", "[validation]") {
  // Configurations at the edges the rules allow: built and stepped without a throw.
  SurvivalConfig c;
  c.evolution.num_virtual_agents = 2;
  c.evolution.time_sharing_steps = 20;
  c.arena.width = c.arena.height = 1.0;
  c.robots = 3;
  // With the earlier models' capture distance of 0.08 m (|jaw| + 0.08 = 0.19 m):
  // 3 pi 0.19^2 + 3 pi 0.08^2 = 0.4005 m^2 of 0.92^2 / 2 = 0.4232: room for 4 packs (5 would be 0.4408).
  c.batteries.capture_distance = 0.08;
  c.batteries.count = 4;
  c.evolution.initial_energy = c.evolution.max_energy;
  c.robot.wheel_base = 2.0 * c.robot.body_radius;
  c.learning.greedy_threshold = 1000.0;
  c.learning.rbf_sigma = 0.001;
  c.vision.full_range_half_angle = 0.0;
  c.infrared.half_angle = 0.0;
  REQUIRE(error_of(c).empty());
  CHECK_NOTHROW(check_runnable(c));
  const auto layout = survival::paper_genotype_layout(c.genotype);
  SurvivalWorld world(c, layout, 3);
  embevo::EmbodiedEvolution<SurvivalWorld> evolution(world, layout, c.evolution, 4);
  for (int t = 0; t < 300; ++t) evolution.run_step();
  CHECK(evolution.agent_steps() == 300 * 3);
}
