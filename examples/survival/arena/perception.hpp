// From the camera's sightings to what the learners and the selector see:
//  - the three "not visible" states of Section 3.3 ("(1) if a target was visible at an angle < 0° in the last
//    three time steps; (2) if a target was visible at an angle > 0° in the last three time steps; and (3) if a
//    target has not been visible for more than three time steps"), numbered 0, 1, 2 here;
//  - the module states of Section 3.3, normalized "(s + 75°)/150° for angle states, and 1 - s/d_max for
//    distance states, where d_max was set to 1.2 m for batteries and tail LEDs, and 0.8 m for faces";
//    foraging (s1 angle, s2 distance to the closest battery) and mating (s1 face / tail LED selector, s2 angle,
//    s3 distance);
//  - the selector network's input x1..x5 of Section 3.4.
// docs/MODEL.md ("Not-visible memory", "Module states", "Selector input") gives the reason for every choice.
#pragma once

#include "survival/arena/geometry.hpp"
#include "survival/arena/vision.hpp"

#include <embevo/features/feature_state.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace survival {

// The special (not visible) states, as FeatureState::special indices (the paper's (1), (2), (3)).
namespace not_visible {
inline constexpr int seen_at_negative_angle = 0;  // seen to the right (angle < 0) within the memory length
inline constexpr int seen_at_non_negative_angle = 1;  // seen at angle >= 0 within the memory length
inline constexpr int not_seen = 2;  // not seen for more than the memory length, or never
inline constexpr int count = 3;
}  // namespace not_visible

// The mating state's selector s1 (paper: 1 when a face is visible, otherwise 2).
namespace mating_selector {
inline constexpr int face = 0;
inline constexpr int tail_led = 1;
inline constexpr int count = 2;
}  // namespace mating_selector

// Where a target was last seen, for the three not-visible states. update() once per step with the step's
// sighting (visible or not), for every memory, whichever module is selected: the state of a module that is
// switched to must be current (Algorithm 3, line 4).
class TargetMemory {
 public:
  static constexpr int paper_memory_length = 3;  // "in the last three time steps"

  explicit TargetMemory(int memory_length = paper_memory_length)
      : memory_length_(checked(memory_length)), steps_unseen_(memory_length_ + 1) {}

  // Records this step's sighting. The side is the reported (noisy) angle's: < 0 is the paper's (1); everything
  // else, exactly 0 included, is (2).
  void update(const Sighting& s) noexcept {
    if (s.visible) {
      assert(std::isfinite(s.angle));
      steps_unseen_ = 0;
      side_ = s.angle < 0.0 ? not_visible::seen_at_negative_angle : not_visible::seen_at_non_negative_angle;
    } else if (steps_unseen_ <= memory_length_) {
      ++steps_unseen_;  // saturates at memory_length + 1
    }
  }

  // The special state for when the target is not visible now: the side it was last seen on if that was at most
  // memory_length steps ago, else not_seen. (While the target is visible this is the side of the current
  // sighting; the encoders then use the continuous state instead.)
  [[nodiscard]] int special_state() const noexcept {
    return steps_unseen_ <= memory_length_ ? side_ : not_visible::not_seen;
  }

  // Forget everything: the target counts as never seen.
  void reset() noexcept { steps_unseen_ = memory_length_ + 1; }

  [[nodiscard]] int memory_length() const noexcept { return memory_length_; }
  // Steps since the target was last visible (0: visible at the last update), saturated at memory_length + 1.
  [[nodiscard]] int steps_unseen() const noexcept { return steps_unseen_; }

 private:
  static int checked(int memory_length) {
    if (memory_length < 0) {
      throw std::invalid_argument("TargetMemory memory_length: expected >= 0 steps, got " +
                                  std::to_string(memory_length));
    }
    return memory_length;
  }

  int memory_length_;
  int steps_unseen_;
  int side_ = not_visible::not_seen;
};

// Which sighting the mating module's state encodes when both a face and a tail LED are in view (Section 3.3:
// "s1 ... set to 1 if the face of another robot was visible, otherwise ... 2"; "the closest ... tail LED, or
// face").
enum class MatingTargetRule {
  face_first,  // a visible face, whatever the tail LEDs (s1 as printed)
  nearest,     // the nearer of the closest face and the closest tail LED (a tie: the face)
};

// The target of the mating module: the closest face when one is visible (or, by `rule`, when it is no farther
// than the closest tail LED), else the closest tail LED. mating_state encodes it and the robot memory follows it.
[[nodiscard]] inline const Sighting& mating_target(const Sighting& face, const Sighting& tail,
                                                   MatingTargetRule rule = MatingTargetRule::face_first) noexcept {
  if (rule == MatingTargetRule::nearest && face.visible && tail.visible) {
    return tail.distance < face.distance ? tail : face;
  }
  return face.visible ? face : tail;
}

// The two memories a robot keeps: of batteries (foraging) and of other robots (mating).
struct PerceptionMemory {
  TargetMemory battery;
  TargetMemory robot;

  void update(const Percept& p, MatingTargetRule rule = MatingTargetRule::face_first) noexcept {
    battery.update(p.battery);
    robot.update(mating_target(p.face, p.tail, rule));
  }
  void reset() noexcept {
    battery.reset();
    robot.reset();
  }
};

// How the selector's x3..x5 normalize a visible target's distance (EncoderConfig::selector_distance).
enum class SelectorDistance { as_states, proportional };

// The normalization constants of Section 3.3; defaults are the paper's values.
struct EncoderConfig {
  double angle_half_range = degrees(75.0);  // rad: angles map as (s + 75°) / 150°
  double battery_distance_max = 1.2;        // m: d_max for batteries
  double tail_led_distance_max = 1.2;       // m: d_max for tail LEDs
  double face_distance_max = 0.8;           // m: d_max for faces
  MatingTargetRule mating_target = MatingTargetRule::face_first;
  // Section 3.4's x3..x5 for a target seen farther than its d_max (noise, or a camera range above d_max):
  // false: its distance clamps to 0 (as the module states do); true: it reads -1, as a target not visible.
  bool selector_beyond_range_not_visible = false;
  // Section 3.4's "normalized distance" x3..x5 of a visible target: as_states, 1 - d / d_max as in the module
  // states of Section 3.3 (near 1, far 0, so -1 reads as "beyond far"); proportional, d / d_max (near 0, far 1).
  SelectorDistance selector_distance = SelectorDistance::as_states;
};

// Throws std::invalid_argument naming the first parameter that is out of its valid range.
inline void validate(const EncoderConfig& c) {
  const auto check = [](const char* name, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw std::invalid_argument(std::string("EncoderConfig.") + name + ": expected a finite value > 0, got " +
                                  std::to_string(value));
    }
  };
  check("angle_half_range", c.angle_half_range);
  check("battery_distance_max", c.battery_distance_max);
  check("tail_led_distance_max", c.tail_led_distance_max);
  check("face_distance_max", c.face_distance_max);
  if (c.mating_target != MatingTargetRule::face_first && c.mating_target != MatingTargetRule::nearest) {
    throw std::invalid_argument("EncoderConfig.mating_target: expected MatingTargetRule::face_first or ::nearest");
  }
  if (c.selector_distance != SelectorDistance::as_states && c.selector_distance != SelectorDistance::proportional) {
    throw std::invalid_argument(
        "EncoderConfig.selector_distance: expected SelectorDistance::as_states or ::proportional");
  }
}

// (s + 75°) / 150°, clamped to [0, 1] (noise can carry a reported angle just past ±75°).
[[nodiscard]] inline double normalized_angle(double angle, const EncoderConfig& c = {}) noexcept {
  assert(std::isfinite(angle));
  return std::clamp((angle + c.angle_half_range) / (2.0 * c.angle_half_range), 0.0, 1.0);
}

// 1 - s / d_max, clamped to [0, 1] (noise can carry a reported distance below 0 or just past d_max).
[[nodiscard]] inline double normalized_distance(double distance, double distance_max) noexcept {
  assert(std::isfinite(distance) && distance_max > 0.0);
  return std::clamp(1.0 - distance / distance_max, 0.0, 1.0);
}

// The foraging module's state (Section 3.3): (normalized angle, normalized distance) to the closest battery, or
// the battery memory's not-visible state.
[[nodiscard]] inline embevo::FeatureState<2> foraging_state(const Sighting& battery,
                                                            const TargetMemory& battery_memory,
                                                            const EncoderConfig& c = {}) noexcept {
  if (!battery.visible) return embevo::FeatureState<2>::special_state(battery_memory.special_state());
  return embevo::FeatureState<2>::continuous(
      {normalized_angle(battery.angle, c), normalized_distance(battery.distance, c.battery_distance_max)});
}

// The mating module's state (Section 3.3): selector face (paper s1 = 1) with the closest face's normalized
// angle and distance (d_max 0.8 m) when a face is visible (and, with MatingTargetRule::nearest, no farther than
// the closest tail LED); else selector tail_led (s1 = 2) with the closest tail LED's (d_max 1.2 m); when neither
// is visible, the robot memory's not-visible state.
[[nodiscard]] inline embevo::FeatureState<2> mating_state(const Sighting& face, const Sighting& tail,
                                                          const TargetMemory& robot_memory,
                                                          const EncoderConfig& c = {}) noexcept {
  if (face.visible && &mating_target(face, tail, c.mating_target) == &face) {
    return embevo::FeatureState<2>::continuous(
        {normalized_angle(face.angle, c), normalized_distance(face.distance, c.face_distance_max)},
        mating_selector::face);
  }
  if (tail.visible) {
    return embevo::FeatureState<2>::continuous(
        {normalized_angle(tail.angle, c), normalized_distance(tail.distance, c.tail_led_distance_max)},
        mating_selector::tail_led);
  }
  return embevo::FeatureState<2>::special_state(robot_memory.special_state());
}

// The selector network's input x (Section 3.4).
using NetworkInput = Eigen::Matrix<double, 5, 1>;

// x1 = 1 (bias), x2 = E / E_max, x3..x5 = normalized distance (by default as in the module states, see
// EncoderConfig::selector_distance) to the closest battery, tail LED and face, each -1 when not visible.
// E / E_max is not clamped: the energy is the agent's business.
[[nodiscard]] inline NetworkInput network_input(const Percept& p, double energy, double max_energy,
                                                const EncoderConfig& c = {}) noexcept {
  assert(max_energy > 0.0 && std::isfinite(energy));
  const auto distance_or_minus_one = [&c](const Sighting& s, double distance_max) {
    if (!s.visible || (c.selector_beyond_range_not_visible && s.distance > distance_max)) return -1.0;
    const double near_one = normalized_distance(s.distance, distance_max);
    return c.selector_distance == SelectorDistance::as_states ? near_one : 1.0 - near_one;
  };
  NetworkInput x;
  x << 1.0, energy / max_energy, distance_or_minus_one(p.battery, c.battery_distance_max),
      distance_or_minus_one(p.tail, c.tail_led_distance_max), distance_or_minus_one(p.face, c.face_distance_max);
  return x;
}

}  // namespace survival
