// Differential-drive kinematics of the Cyber Rodent (Sections 3.1 and 3.3): an action is a pair of wheel speeds
// in mm/s (the paper's action sets, Section 3.3), held for one 240 ms learning step. With both wheel speeds
// constant the body twist is constant, so the robot's centre follows a circular arc (a straight line when the
// wheels turn equally, a turn in place when they turn oppositely). This header integrates that arc exactly.
//
//   v = (l + r) / 2,   omega = (r - l) / b          (l, r in m/s; b the wheel base; omega > 0 turns left)
//   theta(t) = theta0 + omega t
//   p(t)     = p0 + 2 (v / omega) sin(omega t / 2) (cos(theta0 + omega t / 2), sin(theta0 + omega t / 2))
//
// This chord form (length 2 R sin(half the turn), direction the mean heading) is the closed-form arc
// p0 + (v/omega)(sin theta(t) - sin theta0, cos theta0 - cos theta(t)) without its cancellation: it keeps full
// relative precision for any omega != 0. Below |omega dt| = 1e-9 the chord length is taken as v t (relative error
// (omega t / 2)^2 / 6 < 1e-19), so a straight line (omega = 0) is the same formula; a turn in place has v = 0.
#pragma once

#include "survival/arena/geometry.hpp"

#include <embevo/math/backend.hpp>

#include <array>
#include <cassert>
#include <cmath>
#include <numbers>

namespace survival {

// Wheel speeds in mm/s, the unit of the paper's action sets (Section 3.3), e.g. {250, 167}.
struct WheelCommand {
  double left = 0;
  double right = 0;
};

inline constexpr double kMetresPerMillimetre = 1e-3;

// The body twist of a command: forward speed v (m/s) and turn rate omega (rad/s, counter-clockwise positive).
struct BodyTwist {
  double linear = 0.0;
  double angular = 0.0;
};

// The wheel-speed difference is taken before the unit conversion, so nearly equal speeds keep omega's precision.
[[nodiscard]] constexpr BodyTwist body_twist(WheelCommand command, double wheel_base_m) noexcept {
  return {0.5 * (command.left + command.right) * kMetresPerMillimetre,
          (command.right - command.left) * kMetresPerMillimetre / wheel_base_m};
}

namespace detail {

// Below this |omega dt| a step's chord length is v t: it differs from 2 R sin(omega t / 2) by a relative
// (omega t / 2)^2 / 6 < 1e-19, and 2 R = 2 v / omega would overflow as omega -> 0.
inline constexpr double kStraightTurn = 1e-9;

// theta0 + delta wrapped to (-pi, pi]; a single step turns by far less than a revolution, so the fmod in
// wrap_angle is needed only when the sum leaves the interval.
[[nodiscard]] inline double add_angle(double theta0, double delta) noexcept {
  const double h = theta0 + delta;
  if (h > std::numbers::pi || h <= -std::numbers::pi) return wrap_angle(h);
  return h;
}

}  // namespace detail

// The most levels the collision search's bisection may take (ArenaConfig::contact_bisection_iterations).
inline constexpr int kMaxBisectionLevels = 64;

// The bisection of motion.hpp's collision search tracks the chord direction at its probes without trigonometry:
// an interval's midpoint direction is the sum of its ends' times 0.5 / cos(span / 2), span the angle between the
// ends, and the halves' span cosine follows the half-angle formula cos(span / 2) = sqrt((1 + cos span) / 2).
struct BisectionLevel {
  double cos_span;  // cos(span / 2): the span cosine of the two halves
  double scale;     // 0.5 / cos(span / 2): the midpoint direction is the ends' sum times this
};

// One level down from an interval whose span has cosine `cos_span`.
[[nodiscard]] inline BisectionLevel next_bisection_level(double cos_span) noexcept {
  const double half = std::sqrt(0.5 * (1.0 + cos_span));
  return {half, 0.5 / half};
}

// The factors of every level therefore depend on the first span's cosine alone: for a search over a whole step
// (first span: the step's half turn) they are computed here once per action, which takes a square root and a
// division per level off the search's critical path.
struct BisectionScales {
  std::array<double, kMaxBisectionLevels> scale;

  // First span 0 (a straight move): sqrt((1 + 1) / 2) = 1 exactly, so 0.5 at every level.
  BisectionScales() noexcept { scale.fill(0.5); }
  explicit BisectionScales(double cos_first_span) noexcept {
    double cos_span = cos_first_span;
    for (double& s : scale) {
      const BisectionLevel level = next_bisection_level(cos_span);
      cos_span = level.cos_span;
      s = level.scale;
    }
  }
};

// What one command does in one step whatever the pose: the arc's length and turn, and the cosine and sine of
// half the turn (the chord's direction relative to the start heading at the step's end). A robot's actions are
// a small set, so the world computes these once per action instead of once per step.
struct CommandArc {
  double distance = 0.0;        // v dt (m), negative when driving backwards
  double turn = 0.0;            // omega dt (rad), not wrapped
  double twice_radius = 0.0;    // 2 v / omega, the chord's length per unit sin(half turn); 0 when straight
  bool straight = true;         // |omega dt| < kStraightTurn: chord length v t
  double cos_half_turn = 1.0;   // cos(turn / 2)
  double sin_half_turn = 0.0;   // sin(turn / 2)
  BisectionScales bisection{};  // from cos_half_turn: the collision search over the whole step

  CommandArc() = default;
  CommandArc(WheelCommand command, double wheel_base_m, double dt_s) noexcept {
    assert(std::isfinite(command.left) && std::isfinite(command.right));
    assert(wheel_base_m > 0.0 && dt_s >= 0.0);
    const BodyTwist twist = body_twist(command, wheel_base_m);
    distance = twist.linear * dt_s;
    turn = twist.angular * dt_s;
    straight = std::abs(turn) < detail::kStraightTurn;
    twice_radius = straight ? 0.0 : 2.0 * distance / turn;
    const auto sc = embevo::DefaultMath::sincos(0.5 * turn);
    cos_half_turn = sc.cos;
    sin_half_turn = sc.sin;
    bisection = BisectionScales(cos_half_turn);
  }

  // A straight move of `distance_m` along the start heading, whatever the wheels (the slide of motion.hpp).
  [[nodiscard]] static CommandArc straight_line(double distance_m) noexcept {
    CommandArc arc;
    arc.distance = distance_m;
    return arc;
  }
};

// One step's arc: a start pose and a command held for dt. Evaluates the pose at any fraction f in [0, 1] of the
// step (the collision resolution bisects on f) at the cost of one sine/cosine pair: the start heading's sine and
// cosine, and 2 v / omega, are computed once here (or given: the start heading's unit vector and the command's
// CommandArc, which the survival world computes once per step and once per action).
class StepArc {
 public:
  StepArc(const Pose& start, WheelCommand command, double wheel_base_m, double dt_s) noexcept
      : StepArc(start, start.heading_direction(), CommandArc(command, wheel_base_m, dt_s)) {}

  // start_direction: (cos, sin) of start.heading.
  StepArc(const Pose& start, Vec2 start_direction, const CommandArc& arc) noexcept
      : start_(start),
        cos0_(start_direction.x),
        sin0_(start_direction.y),
        distance_(arc.distance),
        turn_(arc.turn),
        twice_radius_(arc.twice_radius),
        straight_(arc.straight) {}

  // Centre position after the fraction f of the step.
  [[nodiscard]] Vec2 position_at(double f) const noexcept {
    const auto sc = embevo::DefaultMath::sincos(half_turn_at(f));
    return position_at(f, sc.cos, sc.sin);
  }

  // The same, given the cosine and sine of half_turn_at(f) (the collision search tracks them without trig).
  [[nodiscard]] Vec2 position_at(double f, double cos_half, double sin_half) const noexcept {
    assert(f >= 0.0 && f <= 1.0);
    const double chord = straight_ ? distance_ * f : twice_radius_ * sin_half;
    // The chord points along theta0 + half: rotate (cos_half, sin_half) by theta0.
    return {start_.position.x + chord * (cos0_ * cos_half - sin0_ * sin_half),
            start_.position.y + chord * (sin0_ * cos_half + cos0_ * sin_half)};
  }

  // Half the heading change after the fraction f: the chord to p(f) points along theta0 + half_turn_at(f).
  [[nodiscard]] double half_turn_at(double f) const noexcept { return 0.5 * turn_ * f; }

  // Heading after the fraction f of the step, wrapped to (-pi, pi].
  [[nodiscard]] double heading_at(double f) const noexcept { return detail::add_angle(start_.heading, turn_ * f); }

  [[nodiscard]] Pose at(double f) const noexcept { return {position_at(f), heading_at(f)}; }

  [[nodiscard]] const Pose& start() const noexcept { return start_; }
  [[nodiscard]] double cos_start() const noexcept { return cos0_; }
  [[nodiscard]] double sin_start() const noexcept { return sin0_; }
  // Signed arc length of the whole step, v dt (m); negative when driving backwards.
  [[nodiscard]] double distance() const noexcept { return distance_; }
  // Heading change of the whole step, omega dt (rad), not wrapped.
  [[nodiscard]] double turn() const noexcept { return turn_; }
  // False for a turn in place (l = -r): the centre does not move, so the body's footprint never changes.
  [[nodiscard]] bool translates() const noexcept { return distance_ != 0.0; }

 private:
  Pose start_;
  double cos0_;
  double sin0_;
  double distance_;
  double turn_;
  double twice_radius_;  // 2 v / omega, the chord's length per unit sin(half turn)
  bool straight_;        // |omega dt| < kStraightTurn: chord length v t
};

// The pose after holding `command` for dt_s seconds from `pose` (exact arc, heading in (-pi, pi]).
[[nodiscard]] inline Pose integrate_differential_drive(const Pose& pose, WheelCommand command, double wheel_base_m,
                                                       double dt_s) noexcept {
  return StepArc(pose, command, wheel_base_m, dt_s).at(1.0);
}

// The pose after the fraction f in [0, 1] of a step of dt_s seconds: the point of the step's arc reached at f dt.
[[nodiscard]] inline Pose integrate_differential_drive_fraction(const Pose& pose, WheelCommand command,
                                                                double wheel_base_m, double dt_s,
                                                                double fraction) noexcept {
  return StepArc(pose, command, wheel_base_m, dt_s).at(fraction);
}

}  // namespace survival
