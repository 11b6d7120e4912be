// Genotype exchange over the infrared port (Section 3.2: "the maximum range of the infrared communication was
// set to 1 m and the angle range was set to [-30°, 30°] (calculated from the position of the infrared port).
// For a mating to be successful, at least one of the robots had to initiate the infrared communication and
// both of the robots had to be within each others mating range, both before and after the virtual agents
// controlling the robots executed the actions"; Section 3.3: the mating action (0, 0) initiates, "If another
// robot was within the range of the infrared communication, then it would always answer the mating
// invitation, even if the virtual agent controlling the other robot was executing the foraging behavior",
// and "After a successful mating, a virtual agent could not execute the mating behavior again until it had
// captured a battery pack, or until 50 time steps had passed. During this time the tail LED was turned off.")
// docs/model_sensing.md gives the reason for every choice.
#pragma once

#include "survival/arena/geometry.hpp"
#include "survival/arena/vision.hpp"

#include <embevo/random/distributions.hpp>

#include <array>
#include <cassert>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

namespace survival {

// The infrared link's cone, measured from the IR port along the robot's heading; defaults are the paper's.
struct InfraredConfig {
  double range = 1.0;                 // m: port to port
  double half_angle = degrees(30.0);  // rad: from the heading, seen from the port
};

// Throws std::invalid_argument naming the first parameter that is out of its valid range.
inline void validate(const InfraredConfig& c) {
  if (!(std::isfinite(c.range) && c.range > 0.0)) {
    throw std::invalid_argument("InfraredConfig.range: expected a finite value > 0 m, got " +
                                std::to_string(c.range));
  }
  if (!(c.half_angle >= 0.0 && c.half_angle <= std::numbers::pi)) {
    throw std::invalid_argument("InfraredConfig.half_angle: expected a value in [0, pi] rad, got " +
                                std::to_string(c.half_angle));
  }
}

namespace detail {

// A robot's IR port in the world and its heading's unit vector.
struct InfraredPort {
  Vec2 position;
  Vec2 direction;
};

// `direction`: (cos, sin) of pose.heading.
inline InfraredPort infrared_port(const Pose& pose, Vec2 direction, const RobotGeometry& geometry) noexcept {
  const Frame body{pose.position, direction.x, direction.y};
  return {pose.position + body.rotate(geometry.ir_port), direction};
}
inline InfraredPort infrared_port(const Pose& pose, const RobotGeometry& geometry) noexcept {
  return infrared_port(pose, pose.heading_direction(), geometry);
}

// Whether `to` lies in `from`'s cone: port-to-port distance <= range and angle from from's heading <= half
// angle (a port on top of the other counts as inside).
inline bool in_cone(const InfraredPort& from, Vec2 to, double range_squared, const AngleBound& half_angle) noexcept {
  const Vec2 d = to - from.position;
  const double d2 = d.norm_squared();
  return d2 <= range_squared && half_angle.admits(d.dot(from.direction), d2);
}

// Both robots inside each other's cone.
inline bool mutually_in_range(const InfraredPort& a, const InfraredPort& b, double range_squared,
                              const AngleBound& half_angle) noexcept {
  return in_cone(a, b.position, range_squared, half_angle) && in_cone(b, a.position, range_squared, half_angle);
}

// Most robots resolve_matings handles (its fixed buffers of IR ports).
inline constexpr std::size_t kMaxMatingRobots = 16;

}  // namespace detail

// Whether `to`'s IR port is inside `from`'s infrared cone (Section 3.2): the distance between the two ports is
// at most range and the direction from from's port to to's port is within half_angle of from's heading.
[[nodiscard]] inline bool in_infrared_range(const Pose& from, const Pose& to, const RobotGeometry& geometry,
                                            const InfraredConfig& c) noexcept {
  return detail::in_cone(detail::infrared_port(from, geometry), detail::infrared_port(to, geometry).position,
                         c.range * c.range, detail::AngleBound(c.half_angle));
}

// Decides this step's successful matings (Sections 3.2, 3.3). before: the poses at the start of the step;
// after: the poses once every robot executed its action. initiates[r]: robot r's agent executed the mating
// action (0, 0). receptive[r]: robot r has an agent that is not in its post-mating cooldown; a robot that is
// not receptive neither initiates nor answers. Rules:
//  - an initiator invites; every receptive robot inside its infrared range answers, whatever its agent does;
//  - a mating succeeds only if both robots are inside each other's range both before and after the actions;
//  - each robot mates at most once per step; initiators are taken in a uniformly random order (rng), each
//    pairing with its closest eligible robot (port-to-port distance before the actions, an exact tie: the
//    lower index); two robots initiating towards each other make one mating.
// Writes partner[r] = the partner robot, or -1. rng is drawn once per choice of the next initiator when more
// than one remains, and not at all otherwise. No allocation.
template <embevo::RandomEngine64 G>
void resolve_matings(std::span<const Pose> before, std::span<const Pose> after,
                     std::span<const std::uint8_t> initiates, std::span<const std::uint8_t> receptive,
                     std::span<int> partner, const RobotGeometry& geometry, const InfraredConfig& c,
                     G& rng) noexcept {
  resolve_matings(before, after, {}, {}, initiates, receptive, partner, geometry, c, rng);
}

// The same with the heading unit vectors (cos, sin) of the poses before and after given (one per robot each;
// empty: computed here). At most detail::kMaxMatingRobots robots.
template <embevo::RandomEngine64 G>
void resolve_matings(std::span<const Pose> before, std::span<const Pose> after,
                     std::span<const Vec2> before_directions, std::span<const Vec2> after_directions,
                     std::span<const std::uint8_t> initiates, std::span<const std::uint8_t> receptive,
                     std::span<int> partner, const RobotGeometry& geometry, const InfraredConfig& c,
                     G& rng) noexcept {
  const std::size_t n = before.size();
  assert(after.size() == n && initiates.size() == n && receptive.size() == n && partner.size() == n);
  assert(before_directions.empty() || before_directions.size() == n);
  assert(after_directions.empty() || after_directions.size() == n);
  assert(n <= detail::kMaxMatingRobots);
  constexpr int unpaired = -1;
  constexpr int gave_up = -2;  // an initiator that found no eligible partner (temporary mark)
  for (int& p : partner) p = unpaired;

  const auto waiting = [&](std::size_t r) { return initiates[r] && receptive[r] && partner[r] == unpaired; };
  bool any_initiator = false;
  for (std::size_t r = 0; r < n; ++r) any_initiator |= waiting(r);
  if (!any_initiator) return;  // most steps: no port, no cone computed

  // Every robot's port before and after, and the cone, computed once.
  std::array<detail::InfraredPort, detail::kMaxMatingRobots> ports_before;
  std::array<detail::InfraredPort, detail::kMaxMatingRobots> ports_after;
  for (std::size_t r = 0; r < n; ++r) {
    ports_before[r] = before_directions.empty() ? detail::infrared_port(before[r], geometry)
                                                : detail::infrared_port(before[r], before_directions[r], geometry);
    ports_after[r] = after_directions.empty() ? detail::infrared_port(after[r], geometry)
                                              : detail::infrared_port(after[r], after_directions[r], geometry);
  }
  const double range_squared = c.range * c.range;
  const detail::AngleBound half_angle(c.half_angle);

  for (;;) {
    std::uint64_t remaining = 0;
    for (std::size_t r = 0; r < n; ++r) remaining += waiting(r) ? 1 : 0;
    if (remaining == 0) break;
    // The next initiator, uniform among those still waiting: the same law as a random permutation of all
    // initiators in which those already paired as partners are skipped.
    std::uint64_t pick = remaining > 1 ? embevo::uniform_below(rng, remaining) : 0;
    std::size_t initiator = 0;
    for (std::size_t r = 0; r < n; ++r) {
      if (!waiting(r)) continue;
      if (pick == 0) {
        initiator = r;
        break;
      }
      --pick;
    }

    const detail::InfraredPort& port = ports_before[initiator];
    double best_distance_squared = std::numeric_limits<double>::infinity();
    int best = gave_up;
    for (std::size_t q = 0; q < n; ++q) {
      if (q == initiator || !receptive[q] || partner[q] != unpaired) continue;
      if (!detail::mutually_in_range(ports_before[initiator], ports_before[q], range_squared, half_angle) ||
          !detail::mutually_in_range(ports_after[initiator], ports_after[q], range_squared, half_angle)) {
        continue;
      }
      const double d2 = (ports_before[q].position - port.position).norm_squared();
      if (d2 < best_distance_squared) {
        best_distance_squared = d2;
        best = static_cast<int>(q);
      }
    }
    partner[initiator] = best;
    if (best >= 0) partner[static_cast<std::size_t>(best)] = static_cast<int>(initiator);
  }
  for (int& p : partner) {
    if (p == gave_up) p = unpaired;
  }
}

// The post-mating cooldown of one virtual agent (Section 3.3): after a successful mating the agent cannot
// execute the mating behaviour, does not answer invitations, and its robot's tail LED is off, until it
// captures a battery or `steps` of its own control steps have passed. Counted in the agent's steps: the world
// calls end_of_step (or tick / on_battery_captured / start in that order) only for the controlling agent, so
// a cooldown that is running when a time-sharing ends resumes with the agent's next time-sharing.
class MatingCooldown {
 public:
  static constexpr int paper_steps = 50;

  explicit MatingCooldown(int steps = paper_steps) : steps_(checked(steps)) {}

  // A successful mating this step: the cooldown covers the agent's next `steps` steps.
  void start() noexcept { remaining_ = steps_; }
  // One of the agent's steps has ended.
  void tick() noexcept {
    if (remaining_ > 0) --remaining_;
  }
  // The agent captured a battery: the cooldown ends.
  void on_battery_captured() noexcept { remaining_ = 0; }
  // The three in their order, at the end of each step of the controlling agent. A mating and a capture in the
  // same step (an answering robot that was foraging) leave the cooldown running: the capture was not after
  // the mating.
  void end_of_step(bool mated, bool captured_battery) noexcept {
    tick();
    if (captured_battery) on_battery_captured();
    if (mated) start();
  }
  // `steps` steps have passed without this agent in control (the cooldown counted in the world's steps).
  void advance(int steps) noexcept {
    assert(steps >= 0);
    remaining_ = steps >= remaining_ ? 0 : remaining_ - steps;
  }
  // Whether the cooldown is on for the step about to be taken: no mating behaviour, no answering, LED off.
  [[nodiscard]] bool active() const noexcept { return remaining_ > 0; }
  void reset() noexcept { remaining_ = 0; }

  [[nodiscard]] int steps() const noexcept { return steps_; }
  [[nodiscard]] int remaining() const noexcept { return remaining_; }

 private:
  static int checked(int steps) {
    if (steps < 0) throw std::invalid_argument("MatingCooldown steps: expected >= 0, got " + std::to_string(steps));
    return steps;
  }

  int steps_;
  int remaining_ = 0;
};

}  // namespace survival
