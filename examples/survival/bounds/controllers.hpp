// Hand-written controllers for the survival arena: how many captures and matings a 1200-step lifetime allows
// at all, for a given reading of the model (docs/RESULTS.md, "Bounds"). They use the paper's action sets
// (Section 3.3: five foraging actions with the magnet on, seven mating actions, action 0 = (0, 0) initiates) and
// no learning. Two kinds:
//  - oracles, which know every pose and pack: the best a controller of these actions can hope for;
//  - camera controllers, which see only what the robot's camera reports (the learners' inputs), with or without
//    memory, with or without an escape when blocked: the class of policies a learner can express.
// Every controller is a small value type, made from the task's action sets, with
//   Choice choose(const Arena& arena, int robot, const RobotStatus& status, embevo::Rng& rng);
// called once per robot and step before the arena moves; it may keep state of its own per robot. The camera
// controllers read the actions by their meaning in the paper's order (forage::spin_right ...).
#pragma once

#include "survival/arena/arena.hpp"
#include "survival/arena/kinematics.hpp"
#include "survival/arena/mating.hpp"
#include "survival/arena/motion.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/task/survival_agent.hpp"

#include <embevo/math/backend.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>

namespace survival::bounds {

// The paper's foraging actions (Section 3.3), by index into TaskConfig::foraging_actions.
namespace forage {
inline constexpr int spin_right = 0;   // (167, -167)
inline constexpr int veer_right = 1;   // (250, 167)
inline constexpr int ahead = 2;        // (250, 250)
inline constexpr int veer_left = 3;    // (167, 250)
inline constexpr int spin_left = 4;    // (-167, 167)
inline constexpr int count = 5;
}  // namespace forage

// What a controller does with robot r in one step: an action of the foraging module (magnet on) or of the
// mating module (magnet off; mating action 0 initiates).
struct Choice {
  bool mating = false;
  int action = forage::ahead;
};

// The robot's own state that a controller may use besides the arena: its energy and its cooldown.
struct RobotStatus {
  double energy = 0.0;
  bool cooling = false;  // in its post-mating cooldown (no mating behaviour, Section 3.3)
};

// Uniformly random foraging actions.
struct RandomForager {
  Choice choose(const Arena&, int, const RobotStatus&, embevo::Rng& rng) const {
    return {false, static_cast<int>(embevo::uniform_below(rng, forage::count))};
  }
};

namespace detail {

// The pose after one free step of `command` (no obstacles).
inline Pose after_step(const Pose& p, const WheelPair& command, const ArenaSetup& s) {
  return integrate_differential_drive(p, WheelCommand{command[0], command[1]}, s.robot.wheel_base,
                                      s.arena.step_seconds);
}

// Steering towards a target seen at `angle` (rad, positive to the left) with the five foraging actions:
// straight ahead within +-8 deg, a gentle turn to 30 deg, a turn in place beyond.
inline int steer(double angle) {
  const double a = angle * 180.0 / std::numbers::pi;
  if (a > 30.0) return forage::spin_left;
  if (a > 8.0) return forage::veer_left;
  if (a < -30.0) return forage::spin_right;
  if (a < -8.0) return forage::veer_right;
  return forage::ahead;
}

}  // namespace detail

// Knows every pack and robot: heads for the nearest pack that no other robot's jaw is nearer to (else the
// nearest pack), wherever it lies, seen or not. It looks one step ahead: of the five actions it takes the one
// whose free end pose leaves the fewest steps to the pack, counted as the jaw's distance over the straight
// action's step plus the jaw's bearing over the turn in place's step. (A fixed steering rule by angle orbits
// packs that lie inside its gentle turn's circle, more so the shorter the wheel base.) A robot that did not
// move in its last step although its action translates turns in place for three steps (an escape from a
// deadlock at a wall or another robot).
class OracleForager {
 public:
  explicit OracleForager(const TaskConfig& task = {}) : actions_(task.foraging_actions) {}

  // The pack robot r heads for.
  [[nodiscard]] static Vec2 target(const Arena& arena, int r) {
    const ArenaSetup& s = arena.setup();
    const auto poses = arena.poses();
    const Vec2 jaw = poses[static_cast<std::size_t>(r)].to_world(s.robot.jaw);
    Vec2 nearest{};
    Vec2 unclaimed{};
    double best = std::numeric_limits<double>::infinity();
    double best_unclaimed = std::numeric_limits<double>::infinity();
    for (const Vec2 b : arena.batteries().positions()) {
      const double d = (b - jaw).norm_squared();
      if (d < best) {
        best = d;
        nearest = b;
      }
      bool mine = true;
      for (std::size_t q = 0; q < poses.size(); ++q) {
        if (static_cast<int>(q) != r && (b - poses[q].to_world(s.robot.jaw)).norm_squared() < d) mine = false;
      }
      if (mine && d < best_unclaimed) {
        best_unclaimed = d;
        unclaimed = b;
      }
    }
    return best_unclaimed < std::numeric_limits<double>::infinity() ? unclaimed : nearest;
  }

  Choice choose(const Arena& arena, int r, const RobotStatus&, embevo::Rng&) {
    const auto i = static_cast<std::size_t>(r);
    const Pose& me = arena.poses()[i];
    const bool stuck = started_[i] && moving_[i] && (me.position - last_[i]).norm_squared() < 1e-12;
    started_[i] = true;
    last_[i] = me.position;
    if (stuck) escaping_[i] = 3;
    int action = forage::ahead;
    if (escaping_[i] > 0) {
      --escaping_[i];
      action = forage::spin_left;
    } else {
      action = best_action(arena, me, target(arena, r));
    }
    moving_[i] = action != forage::spin_right && action != forage::spin_left;
    return {false, action};
  }

  // Steps from `pose` to `pack`: the jaw's distance over the straight action's step length plus its bearing
  // over the turn in place's angle per step.
  [[nodiscard]] double steps_to(const Pose& pose, Vec2 pack, const ArenaSetup& s) const {
    const Vec2 jaw = pose.to_world(s.robot.jaw);
    const Vec2 to = pack - jaw;
    const double bearing = std::abs(wrap_angle(embevo::DefaultMath::atan2(to.y, to.x) - pose.heading));
    const WheelPair& straight = actions_[forage::ahead];
    const WheelPair& spin = actions_[forage::spin_left];
    const double step_length = std::abs(straight[0] + straight[1]) / 2.0 * kMetresPerMillimetre * s.arena.step_seconds;
    const double step_turn =
        std::abs(spin[1] - spin[0]) * kMetresPerMillimetre / s.robot.wheel_base * s.arena.step_seconds;
    return to.norm() / step_length + bearing / step_turn;
  }

 private:
  [[nodiscard]] int best_action(const Arena& arena, const Pose& me, Vec2 pack) const {
    const ArenaSetup& s = arena.setup();
    int best = forage::ahead;
    double fewest = std::numeric_limits<double>::infinity();
    for (int a = 0; a < forage::count; ++a) {
      const double left = steps_to(detail::after_step(me, actions_[static_cast<std::size_t>(a)], s), pack, s);
      if (left < fewest) {
        fewest = left;
        best = a;
      }
    }
    return best;
  }

  std::array<WheelPair, 5> actions_;
  std::array<Vec2, kMaxRobots> last_{};
  std::array<bool, kMaxRobots> started_{};
  std::array<bool, kMaxRobots> moving_{};
  std::array<int, kMaxRobots> escaping_{};
};

// Steers by the camera's closest pack. With `memory`, a pack lost from view is looked for on the side it was
// last seen (the robot's not-visible memory, Section 3.3), and with none in memory it drives ahead; without,
// it turns left in place whenever it sees no pack (what a memoryless state-to-action map does). With
// `escape`, a robot that did not move in its last step turns in place for `escape_steps` steps. A fraction
// `random_fraction` of its actions is uniformly random.
class CameraForager {
 public:
  CameraForager(bool memory, bool escape, double random_fraction)
      : memory_(memory), escape_(escape), random_fraction_(random_fraction) {}

  Choice choose(const Arena& arena, int r, const RobotStatus&, embevo::Rng& rng) {
    const auto i = static_cast<std::size_t>(r);
    const Pose& me = arena.poses()[i];
    const bool stuck = seen_[i] && (me.position - last_[i]).norm_squared() < 1e-12 && last_moved_[i];
    last_[i] = me.position;
    seen_[i] = true;
    if (escape_ && stuck) escaping_[i] = kEscapeSteps;
    int action = forage::ahead;
    if (escaping_[i] > 0) {
      --escaping_[i];
      action = forage::spin_left;
    } else if (random_fraction_ > 0.0 && embevo::bernoulli(rng, random_fraction_)) {
      action = static_cast<int>(embevo::uniform_below(rng, forage::count));
    } else {
      action = steer_by_camera(arena, r);
    }
    last_moved_[i] = action != forage::spin_right && action != forage::spin_left;
    return {false, action};
  }

 private:
  static constexpr int kEscapeSteps = 3;  // three turns in place of 38 deg: facing away from the obstacle

  [[nodiscard]] int steer_by_camera(const Arena& arena, int r) const {
    const Sighting& b = arena.percept(r).battery;
    if (b.visible) return detail::steer(b.angle);
    if (!memory_) return forage::spin_left;
    switch (arena.battery_memory(r).special_state()) {
      case not_visible::seen_at_negative_angle: return forage::spin_right;
      case not_visible::seen_at_non_negative_angle: return forage::spin_left;
      default: return forage::ahead;
    }
  }

  bool memory_;
  bool escape_;
  double random_fraction_;
  std::array<Vec2, kMaxRobots> last_{};
  std::array<bool, kMaxRobots> seen_{};
  std::array<bool, kMaxRobots> last_moved_{};
  std::array<int, kMaxRobots> escaping_{};
};

// Knows every pose: out of its cooldown (and with energy to spare) it seeks the nearest other robot that can
// answer, turning and driving so that each lies in the other's infrared cone, and initiates (mating action 0)
// whenever both already are; in its cooldown, or low on energy, it forages as the oracle forager does (a
// capture also ends the cooldown, Section 3.3).
class OracleMater {
 public:
  explicit OracleMater(const TaskConfig& task = {}, double forage_below_energy = 150.0)
      : forager_(task), actions_(task.mating_actions), forage_below_(forage_below_energy) {}


  Choice choose(const Arena& arena, int r, const RobotStatus& status, embevo::Rng& rng) {
    if (status.cooling || status.energy < forage_below_) return forager_.choose(arena, r, status, rng);
    const ArenaSetup& s = arena.setup();
    const auto poses = arena.poses();
    const Pose& me = poses[static_cast<std::size_t>(r)];
    int partner = -1;
    double nearest = std::numeric_limits<double>::infinity();
    for (int q = 0; q < arena.num_robots(); ++q) {
      if (q == r || !arena.tail_led_on(q)) continue;  // a lit LED: an agent out of its cooldown
      const double d = (poses[static_cast<std::size_t>(q)].position - me.position).norm_squared();
      if (d < nearest) {
        nearest = d;
        partner = q;
      }
    }
    if (partner < 0) return forager_.choose(arena, r, status, rng);
    const Pose& other = poses[static_cast<std::size_t>(partner)];
    if (mutually_in_range(me, other, s)) return {true, kMatingAction};
    // The movement that brings the pair closest to mutual range: my cone's angle to its port, then the
    // distance beyond 0.8 of the range.
    int action = 1;
    double best = std::numeric_limits<double>::infinity();
    for (int a = 1; a < kMatingActions; ++a) {
      const Pose next = detail::after_step(me, actions_[static_cast<std::size_t>(a)], s);
      const double c = cost(next, other, s);
      if (c < best) {
        best = c;
        action = a;
      }
    }
    return {true, action};
  }

 private:
  static bool mutually_in_range(const Pose& a, const Pose& b, const ArenaSetup& s) {
    return in_infrared_range(a, b, s.robot, s.infrared) && in_infrared_range(b, a, s.robot, s.infrared);
  }

  static double cost(const Pose& me, const Pose& other, const ArenaSetup& s) {
    const Vec2 port = me.to_world(s.robot.ir_port);
    const Vec2 to = other.to_world(s.robot.ir_port) - port;
    const double bearing = std::abs(wrap_angle(embevo::DefaultMath::atan2(to.y, to.x) - me.heading));
    const double beyond = std::max(0.0, to.norm() - 0.8 * s.infrared.range);
    return bearing + 4.0 * beyond;
  }

  OracleForager forager_;
  std::array<WheelPair, kMatingActions> actions_;
  double forage_below_;
};

// The controllers by name, for the bounds program.
using AnyController = std::variant<RandomForager, OracleForager, CameraForager, OracleMater>;

struct NamedController {
  const char* name;
  const char* description;
};

inline constexpr std::array<NamedController, 7> kControllers{{
    {"oracle_forager", "knows every pack and robot, steers to the nearest it is nearest to, escapes when stuck"},
    {"camera_escape", "steers by the camera's closest pack, memory of its side, escapes when stuck"},
    {"camera", "the same without the escape"},
    {"memoryless_random30", "camera now -> action, no memory, 30 % random actions"},
    {"memoryless", "camera now -> action, no memory, never random"},
    {"random", "uniformly random foraging actions"},
    {"oracle_mater", "knows every pose: mates when it can, forages in its cooldown"},
}};

// The controller of a name of kControllers; throws std::invalid_argument for another name.
inline AnyController make_controller(const std::string& name, const TaskConfig& task) {
  if (name == "oracle_forager") return OracleForager(task);
  if (name == "camera_escape") return CameraForager(true, true, 0.0);
  if (name == "camera") return CameraForager(true, false, 0.0);
  if (name == "memoryless_random30") return CameraForager(false, false, 0.3);
  if (name == "memoryless") return CameraForager(false, false, 0.0);
  if (name == "random") return RandomForager{};
  if (name == "oracle_mater") return OracleMater(task);
  std::string known;
  for (const auto& c : kControllers) known += (known.empty() ? "" : ", ") + std::string(c.name);
  throw std::invalid_argument("unknown controller \"" + name + "\" (known: " + known + ")");
}

}  // namespace survival::bounds
