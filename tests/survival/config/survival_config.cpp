// SurvivalConfig (examples/survival/config/survival_config.hpp): the paper preset and its one JSON description
// (describe() over ConfigBinder, config_binder.hpp): every default against the paper, write-then-read round
// trips, partial files, the derived shaping segments, and the one-line error for every kind of bad value. The
// file front end is tested in config_file.cpp, the rules between keys in validation.cpp.
#include "survival/config/survival_config.hpp"

#include "survival/config/config_binder.hpp"
#include "survival/config/validation.hpp"
#include "survival/task/survival_agent.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/genotype.hpp>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

using namespace survival;
using nlohmann::json;

namespace {

constexpr double pi = std::numbers::pi;

json write(SurvivalConfig c) {
  json j;
  auto writer = ConfigBinder::writer(j);
  describe(writer, c);
  return j;
}

SurvivalConfig read(const json& j, SurvivalConfig c = {}) {
  auto reader = ConfigBinder::reader(j);
  describe(reader, c);
  return c;
}

// The message of the ConfigError that reading `j` over the defaults throws ("" if none).
std::string read_error(const json& j) {
  try {
    (void)read(j);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("SurvivalConfig: every default is the paper's value (Sections 3.1-3.6)", "[survival_config]") {
  const SurvivalConfig c;
  // Section 3.5: four robots, 20 virtual agents each, three time-sharings of 400 steps, 400 generations (Fig. 4).
  CHECK(c.robots == 4);
  CHECK(c.evolution.num_virtual_agents == 20);
  CHECK(c.evolution.num_time_sharings == 3);
  CHECK(c.evolution.time_sharing_steps == 400);
  CHECK(c.evolution.generations == 400);
  CHECK(c.evolution.selection == embevo::SelectionScheme::embodied);
  // Section 3.4: E_max = 500, E_init = 400, -1 per step, +100 per battery.
  CHECK(c.evolution.initial_energy == 400.0);
  CHECK(c.evolution.max_energy == 500.0);
  CHECK(c.task.energy_per_step == 1.0);
  CHECK(c.task.battery_energy == 100.0);
  // Section 3.5: one-point crossover with probability 1, mutation probability 0.1, N(0, 0.1^2).
  CHECK(c.evolution.genetic_operators.crossover_probability == 1.0);
  CHECK(c.evolution.genetic_operators.mutation_probability == 0.1);
  CHECK(c.evolution.genetic_operators.mutation_stddev == 0.1);
  // Section 3.6: the fittest 10 % pass unchanged, tournaments of two.
  CHECK(c.evolution.centralized.elite_fraction == 0.1);
  CHECK(c.evolution.centralized.tournament_size == 2);
  // Section 3.5: the genotype: 5 + 15 + 27 + 4 = 51 genes; w and v ~ N(0, 0.1^2); alpha in [0, 1/3], gamma,
  // lambda, tau in [0, 1]; metaparameters kept in their initial ranges except tau (only >= 0).
  CHECK(c.genotype.num_selector_weights == 5);
  CHECK(c.genotype.num_foraging_shaping == 15);
  CHECK(c.genotype.num_mating_shaping == 27);
  CHECK(c.genotype.weight_init.mean == 0.0);
  CHECK(c.genotype.weight_init.stddev == 0.1);
  CHECK(c.genotype.alpha_init.lo == 0.0);
  CHECK(c.genotype.alpha_init.hi == 1.0 / 3.0);
  CHECK(c.genotype.gamma_init.lo == 0.0);
  CHECK(c.genotype.gamma_init.hi == 1.0);
  CHECK(c.genotype.lambda_init.lo == 0.0);
  CHECK(c.genotype.lambda_init.hi == 1.0);
  CHECK(c.genotype.tau_init.lo == 0.0);
  CHECK(c.genotype.tau_init.hi == 1.0);
  const auto layout = survival::paper_genotype_layout(c.genotype);
  CHECK(layout.size() == 51);
  CHECK(layout.segment(survival::paper_segment::tau).bounds.lower == 0.0);
  CHECK(layout.segment(survival::paper_segment::tau).bounds.upper == std::numeric_limits<double>::infinity());
  CHECK(layout.segment(survival::paper_segment::alpha).bounds.upper == 1.0 / 3.0);
  // Section 3.3: rewards, the 50-step cooldown and the two action sets (mm/s, left and right wheel).
  CHECK(c.task.battery_reward == 1.0);
  CHECK(c.task.mating_reward == 1.0);
  CHECK(c.task.mating_cooldown_steps == 50);
  const std::array<WheelPair, 5> foraging{{{167, -167}, {250, 167}, {250, 250}, {167, 250}, {-167, 167}}};
  const std::array<WheelPair, 7> mating{{{0, 0}, {167, -167}, {250, 167}, {250, 250}, {167, 250}, {-167, 167},
                                         {-167, -167}}};
  CHECK(c.task.foraging_actions == foraging);
  CHECK(c.task.mating_actions == mating);
  CHECK(kMatingAction == 0);  // "The first action, (0, 0), was defined as the mating action"
  // Section 3.3: 3 tilings of 11 x 4 tiles offset by a constant amount; RBF grids 4 x 3 with sigma = sqrt(2)/4;
  // Section 3.5: greedy below tau = 0.001; Eq. 5 with the clearing of Algorithm 3 lines 11-13.
  CHECK(kTilings == 3);
  CHECK(c.learning.angle_tiles == 11);
  CHECK(c.learning.distance_tiles == 4);
  CHECK(c.learning.tiling_offsets == embevo::TilingOffsets::uniform);
  CHECK(c.learning.angle_centres == 4);
  CHECK(c.learning.distance_centres == 3);
  CHECK(c.learning.rbf_sigma == std::sqrt(2.0) / 4.0);
  CHECK(c.learning.greedy_threshold == 0.001);
  CHECK(c.learning.traces == embevo::TraceKind::replacing_with_clearing);
  CHECK(c.learning.shaping);
  // Section 3.2: the 2.5 m x 2.5 m arena with eight battery packs; Section 3.3: 240 ms steps.
  CHECK(c.arena.width == 2.5);
  CHECK(c.arena.height == 2.5);
  CHECK(c.arena.step_seconds == 0.24);
  CHECK(c.batteries.count == 8);
  // Section 3.1: 22 cm long.
  CHECK(2.0 * c.robot.body_radius == Approx(0.22));
  // Section 3.1: field of view +-75 deg; within +-45 deg batteries and tail LEDs up to 1.2 m, faces up to 0.8 m;
  // 0.2 m at +-75 deg. Section 3.2: noise 1 deg and 2 cm.
  CHECK(c.vision.field_of_view_half_angle == Approx(75.0 * pi / 180.0).epsilon(1e-15));
  CHECK(c.vision.full_range_half_angle == Approx(45.0 * pi / 180.0).epsilon(1e-15));
  CHECK(c.vision.battery_range == 1.2);
  CHECK(c.vision.tail_led_range == 1.2);
  CHECK(c.vision.face_range == 0.8);
  CHECK(c.vision.edge_range == 0.2);
  CHECK(c.vision.angle_noise_sd == Approx(1.0 * pi / 180.0).epsilon(1e-15));
  CHECK(c.vision.distance_noise_sd == 0.02);
  // Section 3.2: infrared 1 m, [-30, 30] deg.
  CHECK(c.infrared.range == 1.0);
  CHECK(c.infrared.half_angle == Approx(30.0 * pi / 180.0).epsilon(1e-15));
  // Section 3.3: (s + 75 deg) / 150 deg and 1 - s / d_max with d_max 1.2 m (batteries, tail LEDs), 0.8 m (faces).
  CHECK(c.encoder.angle_half_range == Approx(75.0 * pi / 180.0).epsilon(1e-15));
  CHECK(c.encoder.battery_distance_max == 1.2);
  CHECK(c.encoder.tail_led_distance_max == 1.2);
  CHECK(c.encoder.face_distance_max == 0.8);

  SECTION("the written JSON shows the paper's numbers, angles in whole degrees") {
    const json j = write(c);
    CHECK(j["robots"] == 4);
    CHECK(j["evolution"]["agents_per_robot"] == 20);
    CHECK(j["evolution"]["selection"] == "embodied");
    CHECK(j["vision"]["field_of_view_half_angle_deg"].get<double>() == 75.0);
    CHECK(j["vision"]["full_range_half_angle_deg"].get<double>() == 45.0);
    CHECK(j["vision"]["angle_noise_sd_deg"].get<double>() == 1.0);
    CHECK(j["infrared"]["half_angle_deg"].get<double>() == 30.0);
    CHECK(j["encoder"]["angle_half_range_deg"].get<double>() == 75.0);
    CHECK(j["task"]["mating_action_0"] == json::array({0.0, 0.0}));
    CHECK(j["task"]["foraging_action_4"] == json::array({-167.0, 167.0}));
    CHECK(j["arena"]["batteries"] == 8);
  }
}

TEST_CASE("SurvivalConfig: the presets: paper.json is the defaults, second_model.json and first_model.json the "
          "earlier defaults", "[survival_config]") {
  const auto presets = std::filesystem::path(EMBEVO_TESTS_DIR).parent_path() / "examples" / "survival" / "presets";
  const auto load = [&](const char* name) {
    std::ifstream in(presets / name);
    REQUIRE(in.good());
    return json::parse(in);
  };
  // The screen's pick (docs/RESULTS.md, "Screening" and its stage 5): sliding contacts, a 0.09 m wheel base, the
  // tail LED seen only from behind and a 0.11 m capture distance; every other open reading keeps the first
  // model's value.
  const SurvivalConfig defaults;
  CHECK(defaults.arena.contacts == ContactModel::slide);
  CHECK(defaults.robot.wheel_base == 0.09);
  CHECK(defaults.vision.tail_led_visible_half_angle == degrees(90.0));
  CHECK(defaults.batteries.capture_distance == 0.11);
  CHECK_FALSE(defaults.task.cooldown_answers);
  CHECK(defaults.learning.step_divisor == embevo::StepDivisor::tilings);
  CHECK(write(read(load("paper.json"))) == write(defaults));

  // The second model (the defaults before stage 5) differs from the defaults in two keys only.
  const SurvivalConfig second = read(load("second_model.json"));
  json second_expected = write(defaults);
  second_expected["vision"]["tail_led_visible_half_angle_deg"] = 180.0;
  second_expected["arena"]["capture_distance"] = 0.08;
  CHECK(write(second) == second_expected);

  // The first model differs from the second in the contacts and the wheel base.
  const SurvivalConfig first = read(load("first_model.json"));
  CHECK(first.arena.contacts == ContactModel::stop);
  CHECK(first.robot.wheel_base == 0.12);
  json first_expected = second_expected;
  first_expected["arena"]["contacts"] = "stop";
  first_expected["robot"]["wheel_base"] = 0.12;
  CHECK(write(first) == first_expected);

  // Stage 4's single reading (docs/RESULTS.md, "A tail LED seen only from behind"): the second model with the
  // tail LED seen only from behind.
  const SurvivalConfig behind = read(load("tail_led_behind.json"));
  json behind_expected = second_expected;
  behind_expected["vision"]["tail_led_visible_half_angle_deg"] = 90.0;
  CHECK(write(behind) == behind_expected);
}

TEST_CASE("SurvivalConfig: small_arena() is Section 5's setting", "[survival_config]") {
  const SurvivalConfig paper;
  const SurvivalConfig small = small_arena(paper);
  CHECK(small.arena.width == 1.25);
  CHECK(small.arena.height == 1.75);
  CHECK(small.robots == 2);
  CHECK(small.batteries.count == 6);
  // Nothing else changes.
  json expected = write(paper);
  expected["arena"]["width"] = 1.25;
  expected["arena"]["height"] = 1.75;
  expected["robots"] = 2;
  expected["arena"]["batteries"] = 6;
  CHECK(write(small) == expected);
}

TEST_CASE("SurvivalConfig: writing then reading gives the same values", "[survival_config]") {
  SECTION("the paper preset, bit for bit (angles included)") {
    const SurvivalConfig paper;
    const SurvivalConfig back = read(write(paper));
    CHECK(write(back) == write(paper));
    CHECK(back.vision.field_of_view_half_angle == paper.vision.field_of_view_half_angle);
    CHECK(back.vision.full_range_half_angle == paper.vision.full_range_half_angle);
    CHECK(back.vision.face_visible_half_angle == paper.vision.face_visible_half_angle);
    CHECK(back.vision.tail_led_visible_half_angle == paper.vision.tail_led_visible_half_angle);
    CHECK(back.vision.angle_noise_sd == paper.vision.angle_noise_sd);
    CHECK(back.infrared.half_angle == paper.infrared.half_angle);
    CHECK(back.encoder.angle_half_range == paper.encoder.angle_half_range);
  }

  SECTION("a configuration that differs from the paper everywhere") {
    SurvivalConfig c;
    c.robots = 3;
    c.evolution.num_virtual_agents = 7;
    c.evolution.num_time_sharings = 2;
    c.evolution.time_sharing_steps = 123;
    c.evolution.initial_energy = 321.5;
    c.evolution.max_energy = 654.25;
    c.evolution.generations = 17;
    c.evolution.selection = embevo::SelectionScheme::centralized;
    c.evolution.genetic_operators = {0.75, 0.05, 0.2};
    c.evolution.centralized.elite_fraction = 0.2;
    c.evolution.centralized.tournament_size = 3;
    c.genotype.weight_init = {0.01, 0.3};
    c.genotype.alpha_init = {0.0, 0.5};
    c.genotype.gamma_init = {0.1, 0.9};
    c.genotype.lambda_init = {0.2, 0.8};
    c.genotype.tau_init = {0.0, 2.0};
    c.task.energy_per_step = 2.0;
    c.task.battery_energy = 50.0;
    c.task.battery_reward = 0.5;
    c.task.mating_reward = 2.5;
    c.task.mating_cooldown_steps = 25;
    c.task.foraging_actions[2] = {300.0, 301.0};
    c.task.mating_actions[6] = {-100.0, -99.5};
    c.learning.angle_tiles = 9;
    c.learning.distance_tiles = 5;
    c.learning.tiling_offsets = embevo::TilingOffsets::asymmetric;
    c.learning.angle_centres = 5;
    c.learning.distance_centres = 2;
    c.learning.rbf_sigma = 0.3;
    c.learning.greedy_threshold = 0.01;
    c.learning.traces = embevo::TraceKind::accumulating;
    c.learning.shaping = false;
    c.arena.width = 3.0;
    c.arena.height = 2.0;
    c.arena.step_seconds = 0.1;
    c.batteries.count = 5;
    c.batteries.radius = 0.03;
    c.batteries.capture_distance = 0.06;
    c.batteries.wall_margin = 0.05;
    c.robot.body_radius = 0.12;
    c.robot.wheel_base = 0.13;
    c.robot.camera = {0.07, 0.01};
    c.robot.jaw = {0.12, 0.0};
    c.robot.ir_port = {0.09, -0.03};
    c.robot.face = {0.12, 0.001};
    c.robot.tail_led = {-0.11, 0.0};
    c.vision.field_of_view_half_angle = degrees(70.0);
    c.vision.full_range_half_angle = degrees(33.3);
    c.vision.battery_range = 1.1;
    c.vision.tail_led_range = 1.3;
    c.vision.face_range = 0.7;
    c.vision.edge_range = 0.25;
    c.vision.face_visible_half_angle = degrees(80.0);
    c.vision.tail_led_visible_half_angle = degrees(100.0);
    c.vision.angle_noise_sd = degrees(2.5);
    c.vision.distance_noise_sd = 0.03;
    c.encoder.angle_half_range = degrees(70.0);
    c.encoder.battery_distance_max = 1.1;
    c.encoder.tail_led_distance_max = 1.3;
    c.encoder.face_distance_max = 0.7;
    c.infrared.range = 0.9;
    c.infrared.half_angle = degrees(25.0);
    c.run.runs = 5;
    c.run.seed = 18446744073709551615ULL;  // the largest seed survives (JSON unsigned)
    c.run.threads = 3;
    c.run.save_every = 7;
    // The model's open readings (docs/MODEL.md), each away from its default.
    c.genotype.shaping_init = {0.02, 0.25};
    c.genotype.alpha_bounds = embevo::Bounds::both(0.0, 1.0);
    c.task.cooldown_mating = CooldownMating::mating_without_mating_action;
    c.task.cooldown_clock = CooldownClock::world;
    c.task.cooldown_answers = !c.task.cooldown_answers;
    c.task.cooldown_carries_over = !c.task.cooldown_carries_over;
    c.learning.step_divisor = embevo::StepDivisor::active_features;
    c.learning.special_tiles = embevo::SpecialTiles::per_tiling;
    c.arena.contacts = c.arena.contacts == ContactModel::stop ? ContactModel::slide : ContactModel::stop;
    c.arena.blocked_step_turns = !c.arena.blocked_step_turns;
    c.batteries.capture_half_angle = degrees(40.0);
    c.batteries.relocation_clearance = 0.35;
    c.vision.falloff = RangeFalloff::geometric;
    c.vision.occlusion = !c.vision.occlusion;
    c.encoder.mating_target = MatingTargetRule::nearest;
    c.encoder.selector_beyond_range_not_visible = !c.encoder.selector_beyond_range_not_visible;
    c.encoder.selector_distance = SelectorDistance::proportional;

    const json j = write(c);
    const SurvivalConfig back = read(j);
    CHECK(write(back) == j);
    // Spot checks of the struct itself, one per object.
    CHECK(back.robots == 3);
    CHECK(back.evolution.selection == embevo::SelectionScheme::centralized);
    CHECK(back.evolution.initial_energy == 321.5);
    CHECK(back.genotype.tau_init.hi == 2.0);
    CHECK(back.task.mating_actions[6] == WheelPair{-100.0, -99.5});
    CHECK(back.learning.traces == embevo::TraceKind::accumulating);
    CHECK(back.learning.tiling_offsets == embevo::TilingOffsets::asymmetric);
    CHECK_FALSE(back.learning.shaping);
    CHECK(back.batteries.count == 5);
    CHECK(back.robot.face.y == 0.001);
    CHECK(back.run.seed == 18446744073709551615ULL);
    CHECK(back.genotype.shaping_init.stddev == 0.25);
    REQUIRE(back.genotype.alpha_bounds.has_value());
    CHECK(back.genotype.alpha_bounds->upper == 1.0);
    CHECK(back.task.cooldown_mating == CooldownMating::mating_without_mating_action);
    CHECK(back.task.cooldown_clock == CooldownClock::world);
    CHECK(back.task.cooldown_answers == c.task.cooldown_answers);
    CHECK(back.task.cooldown_carries_over == c.task.cooldown_carries_over);
    CHECK(back.learning.step_divisor == embevo::StepDivisor::active_features);
    CHECK(back.learning.special_tiles == embevo::SpecialTiles::per_tiling);
    CHECK(back.arena.contacts == c.arena.contacts);
    CHECK(back.arena.blocked_step_turns == c.arena.blocked_step_turns);
    CHECK(back.batteries.capture_half_angle == c.batteries.capture_half_angle);
    CHECK(back.batteries.relocation_clearance == 0.35);
    CHECK(back.vision.falloff == RangeFalloff::geometric);
    CHECK(back.vision.occlusion == c.vision.occlusion);
    CHECK(back.encoder.mating_target == MatingTargetRule::nearest);
    CHECK(back.encoder.selector_beyond_range_not_visible == c.encoder.selector_beyond_range_not_visible);
    CHECK(back.encoder.selector_distance == SelectorDistance::proportional);
    // Angles of 12 significant digits in degrees come back exactly.
    CHECK(back.vision.full_range_half_angle == c.vision.full_range_half_angle);
    CHECK(back.vision.angle_noise_sd == c.vision.angle_noise_sd);
    CHECK(back.infrared.half_angle == c.infrared.half_angle);
  }

  SECTION("an arbitrary angle in radians comes back to 12 significant digits") {
    SurvivalConfig c;
    c.infrared.half_angle = 0.5;  // 28.6478897565... deg
    const SurvivalConfig back = read(write(c));
    CHECK(back.infrared.half_angle == Approx(0.5).epsilon(1e-11));
  }
}

TEST_CASE("SurvivalConfig: a partial file changes only the keys it gives", "[survival_config]") {
  const json partial = json::parse(R"({"robots": 3, "vision": {"battery_range": 1.0},
                                       "evolution": {"selection": "centralized"}, "learning": {}})");
  const SurvivalConfig c = read(partial);
  CHECK(c.robots == 3);
  CHECK(c.vision.battery_range == 1.0);
  CHECK(c.evolution.selection == embevo::SelectionScheme::centralized);
  json expected = write(SurvivalConfig{});
  expected["robots"] = 3;
  expected["vision"]["battery_range"] = 1.0;
  expected["evolution"]["selection"] = "centralized";
  CHECK(write(c) == expected);

  SECTION("read over a non-default base, the base's other values stay") {
    SurvivalConfig base;
    base.arena.width = 4.0;
    base.infrared.half_angle = degrees(20.0);
    const SurvivalConfig d = read(json::parse(R"({"arena": {"height": 3.0}})"), base);
    CHECK(d.arena.width == 4.0);
    CHECK(d.arena.height == 3.0);
    CHECK(d.infrared.half_angle == base.infrared.half_angle);
  }
  SECTION("an empty object changes nothing") { CHECK(write(read(json::object())) == write(SurvivalConfig{})); }
}

TEST_CASE("SurvivalConfig: every bad value is one line naming the key", "[survival_config]") {
  const auto check = [](const char* text, const std::string& key, const std::string& expected) {
    const std::string message = read_error(json::parse(text));
    INFO(text << " -> " << message);
    CHECK(one_line(message));
    CHECK_THAT(message, Catch::Contains(key));
    CHECK_THAT(message, Catch::Contains(expected));
  };
  SECTION("unknown keys, with the full path") {
    check(R"({"vision": {"fov": 70}})", "vision.fov: unknown key",
          "expected one of the keys in vision (angle_noise_sd_deg");
    check(R"({"robts": 4})", "robts: unknown key", "(did you mean \"robots\"?");
    check(R"({"vision": {"edge_rang": 4}})", "vision.edge_rang", "did you mean \"vision.edge_range\"?");
    check(R"({"evolution": {"agents": 4}})", "evolution.agents: unknown key", "agents_per_robot");  // the known keys
  }
  SECTION("wrong types") {
    check(R"({"robots": "four"})", "robots", "expected an integer");
    check(R"({"robots": 4.0})", "robots", "expected an integer");
    check(R"({"learning": {"shaping": 1}})", "learning.shaping", "true or false");
    check(R"({"vision": {"battery_range": "far"}})", "vision.battery_range", "a number");
    check(R"({"evolution": 3})", "evolution", "an object");
    check(R"({"task": {"mating_action_0": [0]}})", "task.mating_action_0", "an array of 2 numbers");
    check(R"({"run": {"seed": -1}})", "run.seed", "an integer in [0, 18446744073709551615], got -1");
    check(R"({"run": {"seed": 1.5}})", "run.seed", "an integer in [0, 18446744073709551615], got 1.5");
    check(R"({"task": {"mating_action_0": [0, "fast"]}})", "task.mating_action_0[1]", "got the string \"fast\"");
    check(R"({"learning": {"traces": "dutch"}})", "learning.traces", "\"replacing_with_clearing\"");
    check(R"({"evolution": {"selection": "central"}})", "evolution.selection", "\"centralized\"");
  }
  SECTION("out of range") {
    check(R"({"evolution": {"mutation_probability": 1.5}})", "evolution.mutation_probability", "[0, 1]");
    check(R"({"robots": 17})", "robots", "[1, 16]");
    check(R"({"robots": 0})", "robots", "[1, 16]");
    check(R"({"arena": {"batteries": 33}})", "arena.batteries", "[0, 32]");
    check(R"({"vision": {"field_of_view_half_angle_deg": 200}})", "vision.field_of_view_half_angle_deg", "180");
    check(R"({"task": {"foraging_action_1": [0, 2500]}})", "task.foraging_action_1[1]", "2000");
    check(R"({"evolution": {"max_energy": 0}})", "evolution.max_energy", "(0, 1000000], got 0");
    check(R"({"arena": {"step_seconds": 1000}})", "arena.step_seconds", "[0.001, 10], got 1000");
    check(R"({"task": {"battery_reward": 1e300}})", "task.battery_reward", "[-1000, 1000], got 1e+300");
    check(R"({"evolution": {"mutation_stddev": 1e300}})", "evolution.mutation_stddev", "[0, 10], got 1e+300");
    check(R"({"robot": {"wheel_base": 10}})", "robot.wheel_base", "(0, 2], got 10");
    check(R"({"genotype": {"alpha_range": [0.5, 0.25]}})", "genotype.alpha_range", "lo <= hi");
  }
  SECTION("a rejected value is described, never dumped") {
    const std::string long_text(5000, 'x');
    const std::string m = read_error(json{{"learning", {{"traces", long_text}}}});
    CHECK(m.size() < 300);
    CHECK_THAT(m, Catch::Contains("got the string \"xxxxx") && Catch::Contains("..."));
    json deep = json::array();
    for (int i = 0; i < 500; ++i) deep = json::array({deep});
    const std::string n = read_error(json{{"robot", {{"camera", deep}}}});
    CHECK_THAT(n, Catch::Contains("robot.camera: expected an array of 2 numbers") &&
                      Catch::EndsWith("got an array of 1 element"));
    CHECK_THAT(read_error(json{{"arena", json::object({{"width", json::object()}})}}),
               Catch::EndsWith("got an empty object"));
  }
}

TEST_CASE("SurvivalConfig: the shaping segments follow learning.angle_centres and distance_centres (Section 3.3)",
          "[survival_config]") {
  // v1 has one value per RBF centre of the foraging grid plus one per not-visible state; v2 one grid per selector
  // (face, tail LED) plus the same three: 4 x 3 + 3 = 15 and 2 x 12 + 3 = 27 in the paper.
  const SurvivalConfig paper = read(json::object());
  CHECK(paper.genotype.num_foraging_shaping == 15);
  CHECK(paper.genotype.num_mating_shaping == 27);
  const SurvivalConfig c = read(json::parse(R"({"learning": {"angle_centres": 5, "distance_centres": 2}})"));
  CHECK(c.genotype.num_foraging_shaping == 5 * 2 + 3);
  CHECK(c.genotype.num_mating_shaping == 2 * 5 * 2 + 3);
  CHECK_NOTHROW(validate(c));
  // The world accepts the genotype of that layout (it checks each segment against its potential) and runs.
  const auto layout = survival::paper_genotype_layout(c.genotype);
  CHECK(layout.size() == 5 + 13 + 23 + 4);
  SurvivalWorld world(c, layout, 7);
  CHECK(world.foraging_potential().num_parameters() == 13);
  CHECK(world.mating_potential().num_parameters() == 23);
  // Every grid in range works, the extremes included.
  for (const auto& [a, d] : {std::pair{1, 1}, std::pair{32, 32}, std::pair{1, 32}, std::pair{7, 3}}) {
    const SurvivalConfig g = read(json{{"learning", {{"angle_centres", a}, {"distance_centres", d}}}});
    INFO(a << " x " << d);
    CHECK_NOTHROW(SurvivalWorld(g, survival::paper_genotype_layout(g.genotype), 1));
  }
}

TEST_CASE("SurvivalConfig: the paper's configuration and the presets pass every check", "[survival_config]") {
  CHECK_NOTHROW(validate(SurvivalConfig{}));
  CHECK_NOTHROW(validate(small_arena(SurvivalConfig{})));
}

TEST_CASE("SurvivalConfig: a greedy threshold of 0 is rejected when read, with its key",
          "[survival_config]") {
  // The learners' policy needs greedy_threshold > 0 (BoltzmannPolicy::set_greedy_threshold); the reader must
  // reject 0 itself, naming the key, instead of letting the run fail later with a message that does not.
  const std::string message = read_error(json::parse(R"({"learning": {"greedy_threshold": 0}})"));
  CHECK_THAT(message, Catch::Contains("learning.greedy_threshold"));
}

