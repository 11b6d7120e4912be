// The checks of a whole SurvivalConfig: every key's own range (the description in survival_config.hpp), then the
// rules that tie keys together — geometry (the camera, jaw, IR port, face and tail LED inside the body disc, a
// wheel base no wider than the body, an arena the robots and packs fit in, with room left for every relocated
// pack), the camera's angles and ranges, the energies, and the sizes a run may reach (its step counters, its
// memory). A config that passes runs: nothing the survival programs build from it can throw later, and no
// counter or output can overflow. Messages name config keys, never C++ fields; docs/CONFIG.md lists the rules
// (generated from config_rules()).
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace survival {

// Limits of a run's size (docs/CONFIG.md): a lifetime's steps fit an int with room, a program's agent-steps are
// exact as doubles and int64 counters, and the memory held by the agents and the saved populations stays bounded.
inline constexpr double kMaxLifetimeSteps = 1e7;
inline constexpr double kMaxAgentSteps = 9007199254740992.0;  // 2^53, over all runs of one scheme
inline constexpr double kMaxAgentBytes = 8.0 * (1ull << 30);    // all agents' learners
inline constexpr double kMaxSavedPopulationBytes = 2.0 * (1ull << 30);  // one run's saved populations
// A free position for a pack (or a robot) must always be plentiful: the area excluded by the robots and other
// packs may cover at most this fraction of the area a centre can take. Placement is by rejection sampling with
// 100000 draws, so a placement then fails with probability below 0.5^100000.
inline constexpr double kMaxExcludedFraction = 0.5;

// One rule that ties keys together: `key` is reported, `requirement` is what docs/CONFIG.md says, and check()
// returns "" when the rule holds, otherwise what was expected and what was found ("at most ..., got ..."). A
// check may name a more specific key first, as "@key@..." (the key whose value dominates the violation).
struct ConfigRule {
  std::string key;
  std::string requirement;
  std::function<std::string(const SurvivalConfig&)> check;
};

namespace detail {

inline std::string num(double x) { return format_number_brief(x); }

inline double norm(Vec2 p) noexcept { return std::sqrt(p.x * p.x + p.y * p.y); }

inline double lifetime_steps(const SurvivalConfig& c) noexcept {
  return static_cast<double>(c.evolution.num_time_sharings) * c.evolution.time_sharing_steps;
}

// Bytes of one agent's two learners (weights and traces over every feature and action).
inline double agent_bytes(const SurvivalConfig& c) noexcept {
  const double tiles = (c.learning.angle_tiles + 1.0) * (c.learning.distance_tiles + 1.0) * 3.0;
  const double specials = c.learning.special_tiles == embevo::SpecialTiles::single ? 3.0 : 9.0;
  const double foraging = tiles + specials;
  const double mating = 2.0 * tiles + specials;
  return 16.0 * (5.0 * foraging + 7.0 * mating) + 4096.0;
}

inline double genes(const SurvivalConfig& c) noexcept {
  return 5.0 + foraging_shaping_genes(c.learning) + mating_shaping_genes(c.learning) + 4.0;
}

inline double saved_generations(const SurvivalConfig& c) noexcept {
  const double g = c.evolution.generations;
  return std::min(g, (c.run.save_every > 0 ? std::floor(g / c.run.save_every) : 0.0) + 8.0);
}

// The disc around a robot's centre in which no relocated pack's centre may lie: off its body, its clearance, and
// beyond capture reach of its jaw (batteries.hpp's is_free).
inline double pack_exclusion_radius(const SurvivalConfig& c) noexcept {
  return std::max({c.robot.body_radius + c.batteries.radius, c.batteries.relocation_clearance,
                   norm(c.robot.jaw) + c.batteries.capture_distance});
}

inline double pack_area(const SurvivalConfig& c) noexcept {
  const double m = c.batteries.wall_margin;
  return std::max(0.0, c.arena.width - 2.0 * m) * std::max(0.0, c.arena.height - 2.0 * m);
}

inline double pack_excluded_area(const SurvivalConfig& c) noexcept {
  const double pi = std::numbers::pi;
  const double r = pack_exclusion_radius(c);
  const double apart = 2.0 * c.batteries.radius;
  return c.robots * pi * r * r + std::max(0, c.batteries.count - 1) * pi * apart * apart;
}

// The fastest wheel speed of all actions, m/s, and the key of its action.
inline std::pair<double, std::string> fastest_wheel(const SurvivalConfig& c) {
  double v = 0.0;
  std::string key;
  const auto consider = [&](const WheelPair& a, const std::string& name) {
    const double s = std::max(std::fabs(a[0]), std::fabs(a[1]));
    if (s > v) {
      v = s;
      key = name;
    }
  };
  for (std::size_t i = 0; i < c.task.foraging_actions.size(); ++i) {
    consider(c.task.foraging_actions[i], "task.foraging_action_" + std::to_string(i));
  }
  for (std::size_t i = 0; i < c.task.mating_actions.size(); ++i) {
    consider(c.task.mating_actions[i], "task.mating_action_" + std::to_string(i));
  }
  return {v / 1000.0, key};
}

inline ConfigRule inside_body(const std::string& name, Vec2 RobotGeometry::*point) {
  return {"robot." + name, "inside the body disc: its distance from the centre at most robot.body_radius",
          [name, point](const SurvivalConfig& c) -> std::string {
            const Vec2 p = c.robot.*point;
            if (norm(p) <= c.robot.body_radius) return "";
            return "a point inside the body disc (at most robot.body_radius = " + num(c.robot.body_radius) +
                   " m from the centre), got (" + num(p.x) + ", " + num(p.y) + "), " + num(norm(p)) + " m away";
          }};
}

inline ConfigRule range_at_least_edge(const std::string& name, double VisionConfig::*range) {
  return {"vision." + name, "at least vision.edge_range", [name, range](const SurvivalConfig& c) -> std::string {
            if (c.vision.*range >= c.vision.edge_range) return "";
            return "at least vision.edge_range (" + num(c.vision.edge_range) + " m), got " + num(c.vision.*range);
          }};
}

inline ConfigRule ordered(const std::string& name, embevo::UniformInit survival::PaperGenotypeConfig::*init) {
  return {"genotype." + name, "lo <= hi", [point = init](const SurvivalConfig& c) -> std::string {
            const auto& i = c.genotype.*point;
            if (i.lo <= i.hi) return "";
            return "an interval [lo, hi] with lo <= hi, got [" + num(i.lo) + ", " + num(i.hi) + "]";
          }};
}

}  // namespace detail

// Every rule, in the order validate() checks them.
inline const std::vector<ConfigRule>& config_rules() {
  using namespace detail;
  static const std::vector<ConfigRule> rules = {
      {"evolution.initial_energy", "at most evolution.max_energy",
       [](const SurvivalConfig& c) -> std::string {
         if (c.evolution.initial_energy <= c.evolution.max_energy) return "";
         return "at most evolution.max_energy (" + num(c.evolution.max_energy) + "), got " +
                num(c.evolution.initial_energy);
       }},
      {"evolution.time_sharing_steps",
       "a lifetime, evolution.time_sharings x time_sharing_steps, at most " + num(kMaxLifetimeSteps) + " steps",
       [](const SurvivalConfig& c) -> std::string {
         if (lifetime_steps(c) <= kMaxLifetimeSteps) return "";
         return "a lifetime (evolution.time_sharings x time_sharing_steps) of at most " + num(kMaxLifetimeSteps) +
                " steps, got " + std::to_string(c.evolution.num_time_sharings) + " x " +
                std::to_string(c.evolution.time_sharing_steps);
       }},
      {"evolution.generations",
       "run.runs x evolution.generations x robots x evolution.agents_per_robot x the lifetime at most 2^53 "
       "agent-steps",
       [](const SurvivalConfig& c) -> std::string {
         const double total = static_cast<double>(c.run.runs) * c.evolution.generations * c.robots *
                              c.evolution.num_virtual_agents * lifetime_steps(c);
         if (total <= kMaxAgentSteps) return "";
         return "at most 2^53 agent-steps in all (run.runs x evolution.generations x robots x "
                "evolution.agents_per_robot x the lifetime), got " + num(total);
       }},
      {"evolution.tournament_size",
       "with centralized selection, at most the population, robots x evolution.agents_per_robot",
       [](const SurvivalConfig& c) -> std::string {
         const int population = c.robots * c.evolution.num_virtual_agents;
         if (c.evolution.selection != embevo::SelectionScheme::centralized ||
             c.evolution.centralized.tournament_size <= population) {
           return "";
         }
         return "at most the population, robots x evolution.agents_per_robot = " + std::to_string(population) +
                ", for centralized selection, got " + std::to_string(c.evolution.centralized.tournament_size);
       }},
      {"evolution.agents_per_robot",
       "the agents' learners fit in 8 GiB: robots x evolution.agents_per_robot x the learners' size, which grows "
       "with learning.angle_tiles x distance_tiles",
       [](const SurvivalConfig& c) -> std::string {
         const double bytes = c.robots * static_cast<double>(c.evolution.num_virtual_agents) * agent_bytes(c);
         if (bytes <= kMaxAgentBytes) return "";
         return "agents whose learners fit in 8 GiB (robots x evolution.agents_per_robot x the learners of "
                "learning.angle_tiles x distance_tiles tiles), got " + num(bytes / (1ull << 30)) + " GiB";
       }},
      {"run.save_every",
       "one run's saved populations fit in 2 GiB (saved generations x robots x evolution.agents_per_robot x the "
       "genes)",
       [](const SurvivalConfig& c) -> std::string {
         const double bytes =
             saved_generations(c) * c.robots * c.evolution.num_virtual_agents * (genes(c) * 8.0 + 64.0);
         if (bytes <= kMaxSavedPopulationBytes) return "";
         return "saved populations that fit in 2 GiB per run (saved generations x robots x "
                "evolution.agents_per_robot x genes), got " + num(bytes / (1ull << 30)) + " GiB";
       }},
      ordered("alpha_range", &survival::PaperGenotypeConfig::alpha_init),
      ordered("gamma_range", &survival::PaperGenotypeConfig::gamma_init),
      ordered("lambda_range", &survival::PaperGenotypeConfig::lambda_init),
      ordered("tau_init_range", &survival::PaperGenotypeConfig::tau_init),
      {"learning.angle_centres",
       "the genotype's shaping segments hold learning.angle_centres x distance_centres (+ 3) and twice that (+ 3) "
       "genes (set by the reader)",
       [](const SurvivalConfig& c) -> std::string {
         if (c.genotype.num_foraging_shaping == foraging_shaping_genes(c.learning) &&
             c.genotype.num_mating_shaping == mating_shaping_genes(c.learning) &&
             c.genotype.num_selector_weights == 5) {
           return "";
         }
         return "genotype segments of " + std::to_string(foraging_shaping_genes(c.learning)) + " and " +
                std::to_string(mating_shaping_genes(c.learning)) + " shaping genes for these RBF grids, got " +
                std::to_string(c.genotype.num_foraging_shaping) + " and " +
                std::to_string(c.genotype.num_mating_shaping);
       }},
      inside_body("camera", &RobotGeometry::camera),
      inside_body("jaw", &RobotGeometry::jaw),
      inside_body("ir_port", &RobotGeometry::ir_port),
      inside_body("face", &RobotGeometry::face),
      inside_body("tail_led", &RobotGeometry::tail_led),
      {"robot.wheel_base", "at most the body's diameter, 2 x robot.body_radius",
       [](const SurvivalConfig& c) -> std::string {
         if (c.robot.wheel_base <= 2.0 * c.robot.body_radius) return "";
         return "at most the body's diameter (2 x robot.body_radius = " + num(2.0 * c.robot.body_radius) +
                " m), got " + num(c.robot.wheel_base);
       }},
      {"arena.width", "larger than the robot's diameter, 2 x robot.body_radius",
       [](const SurvivalConfig& c) -> std::string {
         if (c.arena.width > 2.0 * c.robot.body_radius) return "";
         return "more than the robot's diameter (" + num(2.0 * c.robot.body_radius) + " m), got " + num(c.arena.width);
       }},
      {"arena.height", "larger than the robot's diameter, 2 x robot.body_radius",
       [](const SurvivalConfig& c) -> std::string {
         if (c.arena.height > 2.0 * c.robot.body_radius) return "";
         return "more than the robot's diameter (" + num(2.0 * c.robot.body_radius) + " m), got " + num(c.arena.height);
       }},
      {"arena.battery_wall_margin", "less than half of arena.width and of arena.height",
       [](const SurvivalConfig& c) -> std::string {
         const double limit = std::min(c.arena.width, c.arena.height) / 2.0;
         if (c.batteries.wall_margin < limit) return "";
         return "less than half the arena's smaller side (" + num(limit) + " m), got " + num(c.batteries.wall_margin);
       }},
      {"robots",
       "room for the robots: the discs of radius 2 x robot.body_radius around all but one of them cover at most "
       "half the area their centres can take",
       [](const SurvivalConfig& c) -> std::string {
         const double r = c.robot.body_radius;
         const double area = std::max(0.0, c.arena.width - 2.0 * r) * std::max(0.0, c.arena.height - 2.0 * r);
         const double excluded = (c.robots - 1) * std::numbers::pi * 4.0 * r * r;
         if (excluded <= kMaxExcludedFraction * area) return "";
         return "robots that fit the " + num(c.arena.width) + " x " + num(c.arena.height) +
                " m arena with room to spare (their bodies may exclude at most half the area), got " +
                std::to_string(c.robots) + " robots of radius " + num(r) + " m";
       }},
      {"arena.batteries",
       "room for every relocated pack: the discs the robots exclude (radius max(robot.body_radius + "
       "arena.battery_radius, arena.relocation_clearance, |robot.jaw| + arena.capture_distance)) and those of the "
       "other packs (radius 2 x arena.battery_radius) cover at most half the area inside arena.battery_wall_margin",
       [](const SurvivalConfig& c) -> std::string {
         if (c.batteries.count == 0) return "";
         const double area = pack_area(c);
         const double excluded = pack_excluded_area(c);
         if (excluded <= kMaxExcludedFraction * area) return "";
         // Name the key whose value makes the robots' discs that large, when one does.
         const double body = c.robot.body_radius + c.batteries.radius;
         const double jaw = norm(c.robot.jaw) + c.batteries.capture_distance;
         const double clearance = c.batteries.relocation_clearance;
         const std::string key = jaw >= body && jaw >= clearance && c.robots * std::numbers::pi * jaw * jaw > area / 4
                                     ? "@arena.capture_distance@"
                                 : clearance >= body && c.robots * std::numbers::pi * clearance * clearance > area / 4
                                     ? "@arena.relocation_clearance@"
                                     : "";
         return key + "room for every pack (the robots and the other packs may exclude at most half of the " +
                num(area) + " m^2 where a pack's centre can lie; a robot excludes a disc of radius " +
                num(pack_exclusion_radius(c)) + " m), got " + num(excluded) + " m^2 excluded";
       }},
      {"arena.step_seconds",
       "a wheel travels at most the body's diameter in one step: the fastest wheel speed of task.*_action_* x "
       "arena.step_seconds <= 2 x robot.body_radius",
       [](const SurvivalConfig& c) -> std::string {
         const auto [speed, action] = fastest_wheel(c);
         const double travel = speed * c.arena.step_seconds;
         if (travel <= 2.0 * c.robot.body_radius) return "";
         return "a step in which no wheel travels farther than the body's diameter (" +
                num(2.0 * c.robot.body_radius) + " m), got " + num(travel) + " m at " + num(speed) + " m/s (" +
                action + ")";
       }},
      {"vision.full_range_half_angle_deg", "less than vision.field_of_view_half_angle_deg",
       [](const SurvivalConfig& c) -> std::string {
         if (c.vision.full_range_half_angle < c.vision.field_of_view_half_angle) return "";
         return "less than vision.field_of_view_half_angle_deg (" +
                num(ConfigBinder::exact_degrees(c.vision.field_of_view_half_angle)) + "), got " +
                num(ConfigBinder::exact_degrees(c.vision.full_range_half_angle));
       }},
      range_at_least_edge("battery_range", &VisionConfig::battery_range),
      range_at_least_edge("tail_led_range", &VisionConfig::tail_led_range),
      range_at_least_edge("face_range", &VisionConfig::face_range),
  };
  return rules;
}

// Checks `config` whole: every key's range (by writing it through its description and reading it back, so that
// a config built in code is held to the same ranges as a file), then every rule. Throws ConfigError naming the
// first offending key.
inline void validate(const SurvivalConfig& config) {
  nlohmann::json j;
  {
    SurvivalConfig copy = config;
    auto writer = ConfigBinder::writer(j);
    describe(writer, copy);
  }
  {
    SurvivalConfig copy = config;
    auto reader = ConfigBinder::reader(j);
    describe(reader, copy);
  }
  for (const ConfigRule& rule : config_rules()) {
    std::string problem = rule.check(config);
    if (problem.empty()) continue;
    std::string key = rule.key;
    if (problem[0] == '@') {
      const std::size_t end = problem.find('@', 1);
      key = problem.substr(1, end - 1);
      problem = problem.substr(end + 1);
    }
    throw ConfigError(key, "expected " + problem);
  }
}

}  // namespace survival
