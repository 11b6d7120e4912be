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
#include "survival/task/genotype_layout.hpp"

#include <embevo/evolution/config.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/features/config.hpp>
#include <embevo/rl/sarsa_lambda.hpp>  // StepDivisor (rl/ has no configuration header yet)

#include <array>
#include <cstdint>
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
  embevo::TilingOffsets tiling_offsets = embevo::TilingOffsets::uniform;  // the paper; or Sutton's asymmetric
  int angle_centres = 4;         // RBF centres in the angle dimension (Section 3.3)
  int distance_centres = 3;      // RBF centres in the distance dimension (Section 3.3)
  double rbf_sigma = std::numbers::sqrt2 / 4.0;  // RBF width on normalized inputs (Section 3.3)
  double greedy_threshold = 0.001;               // tau below this: greedy action selection (Section 3.5)
  embevo::TraceKind traces = embevo::TraceKind::replacing_with_clearing;  // or replacing, accumulating (Eq. 5)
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
  PaperGenotypeConfig genotype{};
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

inline void point(ConfigBinder& b, const std::string& key, Vec2& p, KeyDoc doc) {
  std::array<double, 2> xy{p.x, p.y};
  b.numbers(key, xy, Range::closed(-1.0, 1.0), doc);
  p = {xy[0], xy[1]};
}

// A [lo, hi] pair of a uniform initialization, each end in `range`, lo <= hi.
inline void interval(ConfigBinder& b, const std::string& key, embevo::UniformInit& init, Range range, KeyDoc doc) {
  std::array<double, 2> lo_hi{init.lo, init.hi};
  if (b.numbers(key, lo_hi, range, doc) && lo_hi[0] > lo_hi[1]) {
    b.reject(key, "an interval [lo, hi] with lo <= hi", nlohmann::json(lo_hi));
  }
  init = {lo_hi[0], lo_hi[1]};
}

}  // namespace detail

// The shaping segments' sizes that learning.angle_centres and distance_centres give: one potential value per RBF
// centre of each selector's grid, plus one per not-visible state (Section 3.3: 4 x 3 + 3 = 15 and
// 2 x (4 x 3) + 3 = 27).
inline constexpr int kNotVisibleStates = 3;
[[nodiscard]] inline int foraging_shaping_genes(const LearningConfig& l) noexcept {
  return l.angle_centres * l.distance_centres + kNotVisibleStates;
}
[[nodiscard]] inline int mating_shaping_genes(const LearningConfig& l) noexcept {
  return 2 * l.angle_centres * l.distance_centres + kNotVisibleStates;
}

// The one description of SurvivalConfig's JSON form: every key with its range, meaning and paper section
// (docs/CONFIG.md is generated from it). Combinations of keys are checked by validate() (config/validation.hpp).
inline void describe(ConfigBinder& root, SurvivalConfig& c) {
  const auto closed = Range::closed;
  const auto above = Range::above;
  root.integer("robots", c.robots, 1, static_cast<int>(kMaxRobots),
               {"N_sub: robots, one subpopulation each", "3.5"});
  {
    auto b = root.object("evolution", "Algorithm 1: the embodied evolution scheduler");
    auto& e = c.evolution;
    b.integer("agents_per_robot", e.num_virtual_agents, 1, 1000, {"N_va: virtual agents per robot", "3.5"});
    b.integer("time_sharings", e.num_time_sharings, 1, 1000, {"N_ts: time-sharings per agent and generation", "3.5"});
    b.integer("time_sharing_steps", e.time_sharing_steps, 1, 1000000, {"T_ts: steps per time-sharing", "3.5"});
    b.number("initial_energy", e.initial_energy, closed(0.0, 1e6), {"E_init: an agent's energy at birth", "3.4"});
    b.number("max_energy", e.max_energy, above(0.0, 1e6), {"E_max: the energy cap (and Eq. 11's scale)", "3.4"});
    b.integer("generations", e.generations, 1, 1000000, {"generations per run (Algorithm 1 line 2)", "4"});
    b.enumeration("selection", e.selection,
                  {{"embodied", embevo::SelectionScheme::embodied},
                   {"centralized", embevo::SelectionScheme::centralized}},
                  {"the paper's embodied selection, or the centralized baseline", "2.1, 3.6"});
    b.number("crossover_probability", e.genetic_operators.crossover_probability, closed(0.0, 1.0),
             {"one-point crossover probability of GenOps()", "3.5"});
    b.number("mutation_probability", e.genetic_operators.mutation_probability, closed(0.0, 1.0),
             {"per-gene Gaussian mutation probability", "3.5"});
    b.number("mutation_stddev", e.genetic_operators.mutation_stddev, closed(0.0, 10.0),
             {"standard deviation of a gene's mutation", "3.5"});
    b.number("elite_fraction", e.centralized.elite_fraction, closed(0.0, 1.0),
             {"centralized scheme: fraction passed on unchanged", "3.6"});
    b.integer("tournament_size", e.centralized.tournament_size, 1, 16000,
              {"centralized scheme: agents per tournament", "3.6"});
    b.finish();
  }
  {
    auto b = root.object("genotype", "the genotype's initial distributions and bounds");
    auto& g = c.genotype;
    b.number("weight_init_mean", g.weight_init.mean, closed(-10.0, 10.0),
             {"mean of the initial selector weights w", "3.5"});
    b.number("weight_init_stddev", g.weight_init.stddev, closed(0.0, 10.0),
             {"standard deviation of the initial w", "3.5"});
    b.number("shaping_init_mean", g.shaping_init.mean, closed(-10.0, 10.0),
             {"mean of the initial shaping parameters v1, v2", "3.5"});
    b.number("shaping_init_stddev", g.shaping_init.stddev, closed(0.0, 10.0),
             {"standard deviation of the initial v1, v2", "3.5"});
    std::string alpha_bound = g.alpha_bounds ? "unit_interval" : "initial_range";
    b.choice("alpha_bound", alpha_bound, {"initial_range", "unit_interval"},
             {"the bounds alpha is kept in: its initial range (the paper), or [0, 1]", "3.5; ours"});
    g.alpha_bounds = alpha_bound == "unit_interval" ? std::optional(embevo::Bounds::both(0.0, 1.0)) : std::nullopt;
    detail::interval(b, "alpha_range", g.alpha_init, closed(0.0, 1.0),
                     {"initial range of alpha (learning rate)", "3.5"});
    detail::interval(b, "gamma_range", g.gamma_init, closed(0.0, 1.0),
                     {"initial range and bounds of gamma (discount factor)", "3.5"});
    detail::interval(b, "lambda_range", g.lambda_init, closed(0.0, 1.0),
                     {"initial range and bounds of lambda (trace decay)", "3.5"});
    detail::interval(b, "tau_init_range", g.tau_init, closed(0.0, 100.0),
                     {"initial range of tau (temperature); only its lower end is a bound", "3.5"});
    b.finish();
  }
  {
    auto b = root.object("task", "the survival task's events and actions");
    auto& t = c.task;
    b.number("energy_per_step", t.energy_per_step, closed(0.0, 10000.0),
             {"energy the controlling agent loses per step", "3.4"});
    b.number("battery_energy", t.battery_energy, closed(0.0, 1e6), {"energy gained per captured battery", "3.4"});
    b.number("battery_reward", t.battery_reward, closed(-1000.0, 1000.0), {"reward per battery capture", "3.3"});
    b.number("mating_reward", t.mating_reward, closed(-1000.0, 1000.0), {"reward per successful mating", "3.3"});
    b.integer("mating_cooldown_steps", t.mating_cooldown_steps, 0, 1000000,
              {"steps without mating behaviour (tail LED off) after a mating", "3.3"});
    b.enumeration("cooldown_mating", t.cooldown_mating,
                  {{"forage", CooldownMating::forage},
                   {"mating_without_mating_action", CooldownMating::mating_without_mating_action}},
                  {"during the cooldown: forage, or mate without the mating action", "3.3; ours"});
    b.enumeration("cooldown_clock", t.cooldown_clock,
                  {{"agent", CooldownClock::agent}, {"world", CooldownClock::world}},
                  {"whose steps the cooldown counts: the agent's in control, or the world's", "3.3; ours"});
    b.boolean("cooldown_answers", t.cooldown_answers,
              {"whether an agent in its cooldown answers invitations", "3.3; ours"});
    b.boolean("cooldown_carries_over", t.cooldown_carries_over,
              {"whether a cooldown resumes in the agent's next time-sharing", "3.3; ours"});
    for (std::size_t i = 0; i < t.foraging_actions.size(); ++i) {
      b.numbers("foraging_action_" + std::to_string(i), t.foraging_actions[i], closed(-2000.0, 2000.0),
                {"foraging action: left and right wheel speeds, mm/s", "3.3"});
    }
    for (std::size_t i = 0; i < t.mating_actions.size(); ++i) {
      b.numbers("mating_action_" + std::to_string(i), t.mating_actions[i], closed(-2000.0, 2000.0),
                {i == 0 ? "the mating action (initiates infrared contact): wheel speeds, mm/s"
                        : "mating action: left and right wheel speeds, mm/s",
                 "3.3"});
    }
    b.finish();
  }
  {
    auto b = root.object("learning", "tile coding, shaping potentials and Sarsa(lambda); 3 tilings (compile-time)");
    auto& l = c.learning;
    b.integer("angle_tiles", l.angle_tiles, 1, 100, {"tiles per tiling in the angle dimension", "3.3"});
    b.integer("distance_tiles", l.distance_tiles, 1, 100, {"tiles per tiling in the distance dimension", "3.3"});
    b.enumeration("tiling_offsets", l.tiling_offsets,
                  {{"uniform", embevo::TilingOffsets::uniform}, {"asymmetric", embevo::TilingOffsets::asymmetric}},
             {"tiling displacements: uniform (the paper), or Sutton's asymmetric ones", "3.3"});
    b.integer("angle_centres", l.angle_centres, 1, 32,
              {"RBF centres in the angle dimension (sizes the shaping genes)", "3.3"});
    b.integer("distance_centres", l.distance_centres, 1, 32,
              {"RBF centres in the distance dimension (sizes the shaping genes)", "3.3"});
    b.number("rbf_sigma", l.rbf_sigma, closed(0.001, 100.0), {"RBF width on the normalized inputs (Eq. 10)", "3.3"});
    b.number("greedy_threshold", l.greedy_threshold, above(0.0, 1000.0),
             {"a tau below this selects greedily", "3.5"});
    b.enumeration("traces", l.traces,
                  {{"replacing_with_clearing", embevo::TraceKind::replacing_with_clearing},
                   {"replacing", embevo::TraceKind::replacing},
                   {"accumulating", embevo::TraceKind::accumulating}},
             {"eligibility traces (Eq. 5, Algorithm 3 lines 11-13)", "2.3.1"});
    b.boolean("shaping", l.shaping, {"use the evolved shaping rewards in the Q-value updates", "5"});
    b.enumeration("step_divisor", l.step_divisor,
                  {{"tilings", embevo::StepDivisor::tilings},
                   {"active_features", embevo::StepDivisor::active_features}},
                  {"Algorithm 3 line 23's divisor: N_t as printed, or |I_s|", "App. C; ours"});
    b.enumeration("special_tiles", l.special_tiles,
                  {{"single", embevo::SpecialTiles::single}, {"per_tiling", embevo::SpecialTiles::per_tiling}},
                  {"features per not-visible state: one, or one per tiling", "3.3; ours"});
    b.finish();
  }
  {
    auto b = root.object("arena", "the arena and its battery packs");
    b.number("width", c.arena.width, closed(0.1, 100.0), {"arena width, m", "3.2"});
    b.number("height", c.arena.height, closed(0.1, 100.0), {"arena height, m", "3.2"});
    b.number("step_seconds", c.arena.step_seconds, closed(0.001, 10.0), {"duration of one step, s", "3.3"});
    b.integer("batteries", c.batteries.count, 0, kMaxBatteries, {"battery packs in the arena", "3.2"});
    b.number("battery_radius", c.batteries.radius, above(0.0, 1.0), {"footprint radius of a pack, m", "ours"});
    b.number("capture_distance", c.batteries.capture_distance, above(0.0, 10.0),
             {"largest jaw-to-pack distance of a capture, m", "ours"});
    b.angle_degrees("capture_half_angle_deg", c.batteries.capture_half_angle, above(0.0, 180.0),
                    {"a captured pack lies within this angle of the heading (180: anywhere)", "ours"});
    b.number("battery_wall_margin", c.batteries.wall_margin, closed(0.0, 10.0),
             {"least distance of a pack's centre from a wall, m", "ours"});
    b.number("relocation_clearance", c.batteries.relocation_clearance, closed(0.0, 10.0),
             {"least distance of a relocated pack's centre from every robot's centre, m", "ours"});
    b.enumeration("contacts", c.arena.contacts, {{"stop", ContactModel::stop}, {"slide", ContactModel::slide}},
                  {"a robot that meets a wall or robot stops, or slides along it", "ours"});
    b.boolean("blocked_step_turns", c.arena.blocked_step_turns,
              {"stop model: a blocked step still turns by the whole step's turn", "ours"});
    b.finish();
  }
  {
    auto b = root.object("robot", "the Cyber Rodent's body (points in the robot frame: forward, left; m)");
    auto& r = c.robot;
    b.number("body_radius", r.body_radius, closed(0.01, 1.0), {"radius of the body disc, m (22 cm long)", "3.1"});
    b.number("wheel_base", r.wheel_base, above(0.0, 2.0), {"distance between the wheels, m", "ours"});
    detail::point(b, "camera", r.camera, {"the camera; vision is measured from here", "3.1; ours"});
    detail::point(b, "jaw", r.jaw, {"the magnetic jaw, where packs latch", "3.1; ours"});
    detail::point(b, "ir_port", r.ir_port, {"the infrared port, right of centre at the front", "3.2; ours"});
    detail::point(b, "face", r.face, {"the red face (the robot's front)", "3.1; ours"});
    detail::point(b, "tail_led", r.tail_led, {"the green tail LED", "3.1; ours"});
    b.finish();
  }
  {
    auto b = root.object("vision", "the simulated camera");
    auto& v = c.vision;
    b.angle_degrees("field_of_view_half_angle_deg", v.field_of_view_half_angle, above(0.0, 180.0),
                    {"nothing is seen beyond this angle", "3.1"});
    b.angle_degrees("full_range_half_angle_deg", v.full_range_half_angle, closed(0.0, 180.0),
                    {"within this angle the full ranges apply", "3.1"});
    b.number("battery_range", v.battery_range, above(0.0, 100.0),
             {"battery LED range within the full angle, m", "3.1"});
    b.number("tail_led_range", v.tail_led_range, above(0.0, 100.0), {"tail LED range within the full angle, m", "3.1"});
    b.number("face_range", v.face_range, above(0.0, 100.0), {"face range within the full angle, m", "3.1"});
    b.number("edge_range", v.edge_range, above(0.0, 100.0), {"range of every target at the field's edge, m", "3.1"});
    b.angle_degrees("face_visible_half_angle_deg", v.face_visible_half_angle, closed(0.0, 180.0),
                    {"a face is seen from within this angle of its robot's heading", "ours"});
    b.angle_degrees("tail_led_visible_half_angle_deg", v.tail_led_visible_half_angle, closed(0.0, 180.0),
                    {"a tail LED is seen from within this angle of its robot's rear (180: from everywhere)", "ours"});
    b.angle_degrees("angle_noise_sd_deg", v.angle_noise_sd, closed(0.0, 90.0),
                    {"Gaussian noise on every reported angle", "3.2"});
    b.number("distance_noise_sd", v.distance_noise_sd, closed(0.0, 10.0),
             {"Gaussian noise on every reported distance, m", "3.2"});
    b.enumeration("falloff", v.falloff, {{"linear", RangeFalloff::linear}, {"geometric", RangeFalloff::geometric}},
                  {"how the range falls from the full angle to the field's edge", "3.1; ours"});
    b.boolean("occlusion", v.occlusion, {"whether robot bodies hide what lies behind them", "ours"});
    b.finish();
  }
  {
    auto b = root.object("encoder", "the normalization of states (Section 3.3) and selector inputs (Section 3.4)");
    b.angle_degrees("angle_half_range_deg", c.encoder.angle_half_range, above(0.0, 180.0),
                    {"angles map to (s + A) / 2A", "3.3"});
    b.number("battery_distance_max", c.encoder.battery_distance_max, above(0.0, 100.0),
             {"d_max of batteries in 1 - d/d_max, m", "3.3"});
    b.number("tail_led_distance_max", c.encoder.tail_led_distance_max, above(0.0, 100.0),
             {"d_max of tail LEDs, m", "3.3"});
    b.number("face_distance_max", c.encoder.face_distance_max, above(0.0, 100.0), {"d_max of faces, m", "3.3"});
    b.enumeration("mating_target", c.encoder.mating_target,
                  {{"face_first", MatingTargetRule::face_first}, {"nearest", MatingTargetRule::nearest}},
                  {"the mating module's target: a visible face first, or the nearer of face and tail LED",
                   "3.3; ours"});
    b.boolean("selector_beyond_range_not_visible", c.encoder.selector_beyond_range_not_visible,
              {"selector inputs of targets beyond d_max read -1 (not visible) instead of 0", "3.4; ours"});
    b.enumeration("selector_distance", c.encoder.selector_distance,
                  {{"as_states", SelectorDistance::as_states}, {"proportional", SelectorDistance::proportional}},
                  {"selector inputs x3..x5 of a visible target: 1 - d/d_max as the states, or d/d_max", "3.4; ours"});
    b.finish();
  }
  {
    auto b = root.object("infrared", "the infrared link for genotype exchange");
    b.number("range", c.infrared.range, above(0.0, 100.0), {"port-to-port range, m", "3.2"});
    b.angle_degrees("half_angle_deg", c.infrared.half_angle, closed(0.0, 180.0),
                    {"the link's half angle from the heading, seen from the port", "3.2"});
    b.finish();
  }
  {
    auto b = root.object("run", "how a program runs (not part of the model)");
    b.integer("runs", c.run.runs, 1, 10000, {"independent runs, seeds derived from run.seed", "-"});
    b.unsigned64("seed", c.run.seed, {"master seed", "-"});
    b.integer("threads", c.run.threads, 1, 1024, {"runs in parallel (no result depends on it)", "-"});
    b.integer("save_every", c.run.save_every, 0, 1000000,
              {"save the populations every K generations (and the figures' and the last); 0: only those", "-"});
    b.finish();
  }
  root.finish();
  // The genotype's shaping segments follow the RBF grids (not keys of their own).
  if (root.reading()) {
    c.genotype.num_foraging_shaping = foraging_shaping_genes(c.learning);
    c.genotype.num_mating_shaping = mating_shaping_genes(c.learning);
  }
}

}  // namespace survival
