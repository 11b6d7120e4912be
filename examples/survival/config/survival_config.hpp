// Every constant of the survival experiments (Sections 3.1-3.6), in one struct whose defaults are the paper's
// values, and its one JSON description (ConfigBinder): the same code reads a user's file and writes the
// resolved config.json.
#pragma once

#include "survival/arena/arena.hpp"
#include "survival/arena/batteries.hpp"
#include "survival/arena/geometry.hpp"
#include "survival/arena/mating.hpp"
#include "survival/arena/motion.hpp"
#include "survival/arena/perception.hpp"
#include "survival/arena/vision.hpp"
#include "survival/config/config_binder.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/features/tile_coder.hpp>
#include <embevo/rl/sarsa_lambda.hpp>

#include <array>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

namespace survival {

// A pair of wheel speeds (mm/s) as the config writes it.
using WheelPair = std::array<double, 2>;

// What an agent in its post-mating cooldown does when its selector picks the mating module (Section 3.3: it
// "could not execute the mating behavior again until ...").
enum class CooldownMating {
  forage,                        // the mating behaviour is the mating module: the agent forages instead
  mating_without_mating_action,  // the mating behaviour is the mating action: the mating module runs without it
};

// Whose steps the 50-step cooldown counts.
enum class CooldownClock {
  agent,  // the agent's own steps in control (a cooldown pauses while other agents control the robot)
  world,  // the world's steps (a cooldown runs on while the agent waits for its next time-sharing)
};

// The task's events and the modules' actions (Sections 3.3, 3.4).
struct TaskConfig {
  double energy_per_step = 1.0;    // energy the controlling agent loses per step (Section 3.4)
  double battery_energy = 100.0;   // energy gained per captured battery (Section 3.4)
  double battery_reward = 1.0;     // global reward per battery capture (Section 3.3)
  double mating_reward = 1.0;      // global reward per successful mating (Section 3.3)
  int mating_cooldown_steps = 50;  // steps after a mating without the mating behaviour, tail LED off (Section 3.3)
  CooldownMating cooldown_mating = CooldownMating::forage;
  CooldownClock cooldown_clock = CooldownClock::agent;
  // Whether an agent in its cooldown still answers invitations (Section 3.3: another robot in range "would
  // always answer the mating invitation, even if the virtual agent ... was executing the foraging behavior").
  bool cooldown_answers = false;
  // Whether a cooldown running when a time-sharing ends resumes in the agent's next one (false: it ends there).
  bool cooldown_carries_over = true;
  // Section 3.3: the foraging module's five actions and the mating module's seven; (0, 0) is the mating action.
  std::array<WheelPair, 5> foraging_actions{{{167, -167}, {250, 167}, {250, 250}, {167, 250}, {-167, 167}}};
  std::array<WheelPair, 7> mating_actions{
      {{0, 0}, {167, -167}, {250, 167}, {250, 250}, {167, 250}, {-167, 167}, {-167, -167}}};
};

// Tile coding, RBF potentials and the learner (Sections 2.3, 3.3, 3.5). The number of tilings is a
// compile-time constant of the program (3, the paper's), so it is reported but not configurable here.
struct LearningConfig {
  int angle_tiles = 11;          // tiles per tiling in the angle dimension (Section 3.3)
  int distance_tiles = 4;        // tiles per tiling in the distance dimension (Section 3.3)
  std::string tiling_offsets = "uniform";        // "uniform" (the paper) or "asymmetric" (Sutton)
  int angle_centres = 4;         // RBF centres in the angle dimension (Section 3.3)
  int distance_centres = 3;      // RBF centres in the distance dimension (Section 3.3)
  double rbf_sigma = std::numbers::sqrt2 / 4.0;  // RBF width on normalized inputs (Section 3.3)
  double greedy_threshold = 0.001;               // tau below this: greedy action selection (Section 3.5)
  std::string traces = "replacing_with_clearing";  // or "replacing", "accumulating" (Eq. 5)
  bool shaping = true;           // use the evolved shaping rewards in the Q-value updates (Section 5 tests both)
  // Algorithm 3 line 23's divisor: N_t as printed, or |I_s| (a not-visible state then learns at alpha too).
  embevo::StepDivisor step_divisor = embevo::StepDivisor::tilings;
  // Features per not-visible state: one tile (Section 3.3), or one in each tiling.
  embevo::SpecialTiles special_tiles = embevo::SpecialTiles::single;
};

// How a program runs (not part of the model).
struct RunConfig {
  int runs = 1;
  std::uint64_t seed = 1;
  int threads = 1;
  int save_every = 50;  // save the populations every K generations (and at the end); 0: only at the end
};

struct SurvivalConfig {
  int robots = 4;  // N_sub (Section 3.5)
  embevo::EmbodiedEvolutionConfig evolution{};
  embevo::PaperGenotypeConfig genotype{};
  TaskConfig task{};
  LearningConfig learning{};
  ArenaConfig arena{};
  BatteryConfig batteries{};
  RobotGeometry robot{};
  VisionConfig vision{};
  InfraredConfig infrared{};
  EncoderConfig encoder{};
  RunConfig run{};
};

// The physical part of the configuration, what the arena is made of.
inline ArenaSetup arena_setup(const SurvivalConfig& c) {
  return ArenaSetup{c.robots, c.arena, c.batteries, c.robot, c.vision, c.infrared, c.encoder.mating_target};
}

// The Section 5 variant: the smaller arena with two robots and six battery packs.
inline SurvivalConfig small_arena(SurvivalConfig config) {
  config.arena.width = 1.25;
  config.arena.height = 1.75;
  config.robots = 2;
  config.batteries.count = 6;
  return config;
}

namespace detail {

inline std::string round12(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", x);
  return buffer;
}

// An angle kept in radians in the struct, written in degrees in JSON. Written rounded to 12 significant digits
// and read back with the same conversion as the defaults (survival::degrees), so that the paper's 30 degrees is
// written as 30 and a written config.json reproduces the run bit for bit.
inline void angle_degrees(ConfigBinder& b, const std::string& key, double& radians, double lo_deg, double hi_deg) {
  double deg = radians * 180.0 / std::numbers::pi;
  if (b.mode() == ConfigBinder::Mode::write) deg = std::stod(round12(deg));
  const double before = deg;
  b.number(key, deg, lo_deg, hi_deg);
  if (b.mode() == ConfigBinder::Mode::read && deg != before) radians = degrees(deg);
}

inline void point(ConfigBinder& b, const std::string& key, Vec2& p, double limit) {
  std::array<double, 2> xy{p.x, p.y};
  b.numbers(key, xy, -limit, limit);
  p = {xy[0], xy[1]};
}

}  // namespace detail

// The one description of SurvivalConfig's JSON form.
inline void describe(ConfigBinder& root, SurvivalConfig& c) {
  using detail::angle_degrees;
  constexpr double inf = 1e300;
  root.integer("robots", c.robots, 1, static_cast<int>(kMaxRobots));
  {
    auto b = root.object("evolution");
    auto& e = c.evolution;
    b.integer("agents_per_robot", e.num_virtual_agents, 1, 100000);
    b.integer("time_sharings", e.num_time_sharings, 1, 100000);
    b.integer("time_sharing_steps", e.time_sharing_steps, 1, 100000000);
    b.number("initial_energy", e.initial_energy, 0.0, inf);
    b.number("max_energy", e.max_energy, 1e-9, inf);
    b.integer("generations", e.generations, 1, 100000000);
    std::string selection = e.selection == embevo::SelectionScheme::embodied ? "embodied" : "centralized";
    b.choice("selection", selection, {"embodied", "centralized"});
    e.selection = selection == "embodied" ? embevo::SelectionScheme::embodied : embevo::SelectionScheme::centralized;
    b.number("crossover_probability", e.genetic_operators.crossover_probability, 0.0, 1.0);
    b.number("mutation_probability", e.genetic_operators.mutation_probability, 0.0, 1.0);
    b.number("mutation_stddev", e.genetic_operators.mutation_stddev, 0.0, inf);
    b.number("elite_fraction", e.centralized.elite_fraction, 0.0, 1.0);
    b.integer("tournament_size", e.centralized.tournament_size, 1, 1000000);
    b.finish();
  }
  {
    auto b = root.object("genotype");
    auto& g = c.genotype;
    b.number("weight_init_mean", g.weight_init.mean, -inf, inf);
    b.number("weight_init_stddev", g.weight_init.stddev, 0.0, inf);
    b.number("shaping_init_mean", g.shaping_init.mean, -inf, inf);
    b.number("shaping_init_stddev", g.shaping_init.stddev, 0.0, inf);
    std::string alpha_bound = g.alpha_bounds ? "unit_interval" : "initial_range";
    b.choice("alpha_bound", alpha_bound, {"initial_range", "unit_interval"});
    g.alpha_bounds = alpha_bound == "unit_interval" ? std::optional(embevo::Bounds::both(0.0, 1.0)) : std::nullopt;
    std::array<double, 2> alpha{g.alpha_init.lo, g.alpha_init.hi};
    std::array<double, 2> gamma{g.gamma_init.lo, g.gamma_init.hi};
    std::array<double, 2> lambda{g.lambda_init.lo, g.lambda_init.hi};
    std::array<double, 2> tau{g.tau_init.lo, g.tau_init.hi};
    b.numbers("alpha_range", alpha, 0.0, 1.0);
    b.numbers("gamma_range", gamma, 0.0, 1.0);
    b.numbers("lambda_range", lambda, 0.0, 1.0);
    b.numbers("tau_init_range", tau, 0.0, inf);
    g.alpha_init = {alpha[0], alpha[1]};
    g.gamma_init = {gamma[0], gamma[1]};
    g.lambda_init = {lambda[0], lambda[1]};
    g.tau_init = {tau[0], tau[1]};
    b.finish();
  }
  {
    auto b = root.object("task");
    auto& t = c.task;
    b.number("energy_per_step", t.energy_per_step, 0.0, inf);
    b.number("battery_energy", t.battery_energy, 0.0, inf);
    b.number("battery_reward", t.battery_reward, -inf, inf);
    b.number("mating_reward", t.mating_reward, -inf, inf);
    b.integer("mating_cooldown_steps", t.mating_cooldown_steps, 0, 1000000);
    b.enumeration("cooldown_mating", t.cooldown_mating,
                  {{"forage", CooldownMating::forage},
                   {"mating_without_mating_action", CooldownMating::mating_without_mating_action}});
    b.enumeration("cooldown_clock", t.cooldown_clock, {{"agent", CooldownClock::agent}, {"world", CooldownClock::world}});
    b.boolean("cooldown_answers", t.cooldown_answers);
    b.boolean("cooldown_carries_over", t.cooldown_carries_over);
    for (std::size_t i = 0; i < t.foraging_actions.size(); ++i) {
      b.numbers("foraging_action_" + std::to_string(i), t.foraging_actions[i], -2000.0, 2000.0);
    }
    for (std::size_t i = 0; i < t.mating_actions.size(); ++i) {
      b.numbers("mating_action_" + std::to_string(i), t.mating_actions[i], -2000.0, 2000.0);
    }
    b.finish();
  }
  {
    auto b = root.object("learning");
    auto& l = c.learning;
    b.integer("angle_tiles", l.angle_tiles, 1, 1000);
    b.integer("distance_tiles", l.distance_tiles, 1, 1000);
    b.choice("tiling_offsets", l.tiling_offsets, {"uniform", "asymmetric"});
    b.integer("angle_centres", l.angle_centres, 1, 32);
    b.integer("distance_centres", l.distance_centres, 1, 32);
    b.number("rbf_sigma", l.rbf_sigma, 1e-9, inf);
    b.number("greedy_threshold", l.greedy_threshold, std::numeric_limits<double>::min(), inf);  // > 0
    b.choice("traces", l.traces, {"replacing_with_clearing", "replacing", "accumulating"});
    b.boolean("shaping", l.shaping);
    b.enumeration("step_divisor", l.step_divisor,
                  {{"tilings", embevo::StepDivisor::tilings}, {"active_features", embevo::StepDivisor::active_features}});
    b.enumeration("special_tiles", l.special_tiles,
                  {{"single", embevo::SpecialTiles::single}, {"per_tiling", embevo::SpecialTiles::per_tiling}});
    b.finish();
  }
  {
    auto b = root.object("arena");
    b.number("width", c.arena.width, 0.01, 1000.0);
    b.number("height", c.arena.height, 0.01, 1000.0);
    b.number("step_seconds", c.arena.step_seconds, 1e-6, 1000.0);
    b.integer("batteries", c.batteries.count, 0, kMaxBatteries);
    b.number("battery_radius", c.batteries.radius, 0.0, 10.0);
    b.number("capture_distance", c.batteries.capture_distance, 0.0, 10.0);
    angle_degrees(b, "capture_half_angle_deg", c.batteries.capture_half_angle, 1e-6, 180.0);
    b.number("battery_wall_margin", c.batteries.wall_margin, 0.0, 10.0);
    b.number("relocation_clearance", c.batteries.relocation_clearance, 0.0, 10.0);
    b.enumeration("contacts", c.arena.contacts, {{"stop", ContactModel::stop}, {"slide", ContactModel::slide}});
    b.boolean("blocked_step_turns", c.arena.blocked_step_turns);
    b.finish();
  }
  {
    auto b = root.object("robot");
    auto& r = c.robot;
    b.number("body_radius", r.body_radius, 1e-3, 10.0);
    b.number("wheel_base", r.wheel_base, 1e-3, 10.0);
    detail::point(b, "camera", r.camera, 10.0);
    detail::point(b, "jaw", r.jaw, 10.0);
    detail::point(b, "ir_port", r.ir_port, 10.0);
    detail::point(b, "face", r.face, 10.0);
    detail::point(b, "tail_led", r.tail_led, 10.0);
    b.finish();
  }
  {
    auto b = root.object("vision");
    auto& v = c.vision;
    angle_degrees(b, "field_of_view_half_angle_deg", v.field_of_view_half_angle, 0.0, 180.0);
    angle_degrees(b, "full_range_half_angle_deg", v.full_range_half_angle, 0.0, 180.0);
    b.number("battery_range", v.battery_range, 0.0, 1000.0);
    b.number("tail_led_range", v.tail_led_range, 0.0, 1000.0);
    b.number("face_range", v.face_range, 0.0, 1000.0);
    b.number("edge_range", v.edge_range, 0.0, 1000.0);
    angle_degrees(b, "face_visible_half_angle_deg", v.face_visible_half_angle, 0.0, 180.0);
    angle_degrees(b, "angle_noise_sd_deg", v.angle_noise_sd, 0.0, 180.0);
    b.number("distance_noise_sd", v.distance_noise_sd, 0.0, 1000.0);
    b.enumeration("falloff", v.falloff, {{"linear", RangeFalloff::linear}, {"geometric", RangeFalloff::geometric}});
    b.boolean("occlusion", v.occlusion);
    b.finish();
  }
  {
    auto b = root.object("encoder");
    angle_degrees(b, "angle_half_range_deg", c.encoder.angle_half_range, 1e-6, 180.0);
    b.number("battery_distance_max", c.encoder.battery_distance_max, 1e-6, 1000.0);
    b.number("tail_led_distance_max", c.encoder.tail_led_distance_max, 1e-6, 1000.0);
    b.number("face_distance_max", c.encoder.face_distance_max, 1e-6, 1000.0);
    b.enumeration("mating_target", c.encoder.mating_target,
                  {{"face_first", MatingTargetRule::face_first}, {"nearest", MatingTargetRule::nearest}});
    b.boolean("selector_beyond_range_not_visible", c.encoder.selector_beyond_range_not_visible);
    b.finish();
  }
  {
    auto b = root.object("infrared");
    b.number("range", c.infrared.range, 0.0, 1000.0);
    angle_degrees(b, "half_angle_deg", c.infrared.half_angle, 0.0, 180.0);
    b.finish();
  }
  {
    auto b = root.object("run");
    b.integer("runs", c.run.runs, 1, 1000000);
    b.unsigned64("seed", c.run.seed);
    b.integer("threads", c.run.threads, 1, 1024);
    b.integer("save_every", c.run.save_every, 0, 100000000);
    b.finish();
  }
  root.finish();
}

}  // namespace survival
