#include "survival/arena/kinematics.hpp"

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using survival::integrate_differential_drive;
using survival::integrate_differential_drive_fraction;
using survival::Pose;
using survival::StepArc;
using survival::Vec2;
using survival::WheelCommand;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kWheelBase = 0.12;  // m, RobotGeometry's default
constexpr double kStep = 0.24;       // s, Section 3.3

// The textbook closed form of a constant-twist arc through its centre of rotation, written independently of the
// code's chord form: p(t) = p0 + (v/w)(sin(th0 + w t) - sin th0, cos th0 - cos(th0 + w t)).
Vec2 closed_form_arc(const Pose& start, double v, double w, double t) {
  const double radius = v / w;
  const double th = start.heading + w * t;
  return {start.position.x + radius * (std::sin(th) - std::sin(start.heading)),
          start.position.y + radius * (std::cos(start.heading) - std::cos(th))};
}

}  // namespace

TEST_CASE("body_twist converts mm/s wheel speeds to v and omega") {
  // (167, 250): v = (0.167 + 0.250) / 2 = 0.2085 m/s; omega = (0.250 - 0.167) / 0.12 = 0.083 / 0.12 = 0.691667 rad/s.
  const auto t = survival::body_twist({167, 250}, kWheelBase);
  CHECK(t.linear == Approx(0.2085).margin(1e-15));
  CHECK(t.angular == Approx(0.083 / 0.12).margin(1e-14));
  // (167, -167): v = 0, omega = (-0.167 - 0.167) / 0.12 = -2.783333 rad/s (clockwise: a right turn).
  const auto spin = survival::body_twist({167, -167}, kWheelBase);
  CHECK(spin.linear == 0.0);
  CHECK(spin.angular == Approx(-0.334 / 0.12).margin(1e-14));
}

TEST_CASE("an arc step (167, 250) ends where the closed form puts it") {
  // v = 0.2085 m/s, omega = 0.691667 rad/s, R = v / omega = 0.2085 / 0.691667 = 0.301446 m,
  // dtheta = omega * 0.24 = 0.166 rad. From the origin facing +x, the centre of rotation is (0, R):
  //   x = R sin(0.166)       = 0.301446 * 0.165238 = 0.0498105 m
  //   y = R (1 - cos(0.166)) = 0.301446 * 0.013746 = 0.0041438 m
  const Pose end = integrate_differential_drive({{0, 0}, 0}, {167, 250}, kWheelBase, kStep);
  CHECK(end.position.x == Approx(0.0498105).margin(1e-7));
  CHECK(end.position.y == Approx(0.0041438).margin(1e-7));
  CHECK(end.heading == Approx(0.166).margin(1e-14));
  const Vec2 exact = closed_form_arc({{0, 0}, 0}, 0.2085, 0.083 / 0.12, kStep);
  CHECK(end.position.x == Approx(exact.x).margin(1e-15));
  CHECK(end.position.y == Approx(exact.y).margin(1e-15));

  // The same arc from (1, 1) facing +y is the one above rotated by 90 degrees: (1 - 0.0041438, 1 + 0.0498105).
  const Pose up = integrate_differential_drive({{1, 1}, kPi / 2}, {167, 250}, kWheelBase, kStep);
  CHECK(up.position.x == Approx(1 - 0.0041438).margin(1e-7));
  CHECK(up.position.y == Approx(1 + 0.0498105).margin(1e-7));
  CHECK(up.heading == Approx(kPi / 2 + 0.166).margin(1e-14));

  // (250, 167) mirrors it: a right turn, y = -0.0041438, dtheta = -0.166.
  const Pose right = integrate_differential_drive({{0, 0}, 0}, {250, 167}, kWheelBase, kStep);
  CHECK(right.position.x == Approx(0.0498105).margin(1e-7));
  CHECK(right.position.y == Approx(-0.0041438).margin(1e-7));
  CHECK(right.heading == Approx(-0.166).margin(1e-14));
}

TEST_CASE("equal wheel speeds drive straight: (250, 250) goes 6 cm ahead") {
  // 0.25 m/s * 0.24 s = 0.06 m along the heading; at 135 degrees that is (-0.06/sqrt2, +0.06/sqrt2).
  const Pose end = integrate_differential_drive({{1, 1}, 3 * kPi / 4}, {250, 250}, kWheelBase, kStep);
  CHECK(end.position.x == Approx(1 - 0.06 / std::sqrt(2.0)).margin(1e-15));
  CHECK(end.position.y == Approx(1 + 0.06 / std::sqrt(2.0)).margin(1e-15));
  CHECK(end.heading == Approx(3 * kPi / 4).margin(1e-15));
}

TEST_CASE("opposite wheel speeds turn in place") {
  // (167, -167): dtheta = -(0.334 / 0.12) * 0.24 = -0.668 rad; the centre does not move at all.
  const Pose start{{0.7, 1.9}, 0.3};
  const Pose end = integrate_differential_drive(start, {167, -167}, kWheelBase, kStep);
  CHECK(end.position.x == start.position.x);
  CHECK(end.position.y == start.position.y);
  CHECK(end.heading == Approx(0.3 - 0.668).margin(1e-14));
  const Pose left = integrate_differential_drive(start, {-167, 167}, kWheelBase, kStep);
  CHECK(left.position.x == start.position.x);
  CHECK(left.heading == Approx(0.3 + 0.668).margin(1e-14));
  CHECK_FALSE(StepArc(start, {167, -167}, kWheelBase, kStep).translates());
}

TEST_CASE("driving backwards") {
  // (-167, -167): -0.167 m/s * 0.24 s = -0.04008 m, i.e. 4.008 cm behind, heading unchanged.
  const Pose end = integrate_differential_drive({{1, 1}, 0}, {-167, -167}, kWheelBase, kStep);
  CHECK(end.position.x == Approx(1 - 0.04008).margin(1e-15));
  CHECK(end.position.y == Approx(1).margin(1e-15));
  CHECK(end.heading == 0.0);
  // Reversing both wheels retraces an arc: (250, 167) then (-250, -167) returns to the start.
  const Pose start{{1.2, 0.8}, -2.0};
  const Pose there = integrate_differential_drive(start, {250, 167}, kWheelBase, kStep);
  const Pose back = integrate_differential_drive(there, {-250, -167}, kWheelBase, kStep);
  CHECK(back.position.x == Approx(start.position.x).margin(1e-15));
  CHECK(back.position.y == Approx(start.position.y).margin(1e-15));
  CHECK(back.heading == Approx(start.heading).margin(1e-15));
}

TEST_CASE("a partial step is the point of the arc reached at f dt") {
  // Half of the (167, 250) step: dtheta = 0.083 rad,
  //   x = R sin(0.083) = 0.301446 * 0.082905 = 0.0249913 m,
  //   y = R (1 - cos(0.083)) = 0.301446 * 0.0034425 = 0.0010377 m.
  const Pose start{{0, 0}, 0};
  const Pose half = integrate_differential_drive_fraction(start, {167, 250}, kWheelBase, kStep, 0.5);
  CHECK(half.position.x == Approx(0.0249913).margin(1e-7));
  CHECK(half.position.y == Approx(0.0010377).margin(1e-7));
  CHECK(half.heading == Approx(0.083).margin(1e-15));

  const Pose at0 = integrate_differential_drive_fraction({{0.4, 0.6}, 1.0}, {250, 167}, kWheelBase, kStep, 0.0);
  CHECK(at0.position.x == 0.4);
  CHECK(at0.position.y == 0.6);
  CHECK(at0.heading == 1.0);

  // A fraction f of dt is a step of duration f dt, and two half steps make a whole one (constant twist).
  const WheelCommand commands[] = {{167, 250}, {250, 167}, {-167, 167}, {-167, -167}, {250, 250}, {-250, 40}};
  for (const auto& c : commands) {
    const Pose s{{1.1, 0.9}, 2.5};
    for (const double f : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
      const Pose a = integrate_differential_drive_fraction(s, c, kWheelBase, kStep, f);
      const Pose b = integrate_differential_drive(s, c, kWheelBase, f * kStep);
      CHECK(a.position.x == Approx(b.position.x).margin(1e-15));
      CHECK(a.position.y == Approx(b.position.y).margin(1e-15));
      CHECK(a.heading == Approx(b.heading).margin(1e-15));
    }
    const Pose whole = integrate_differential_drive(s, c, kWheelBase, kStep);
    const Pose twice = integrate_differential_drive(integrate_differential_drive(s, c, kWheelBase, kStep / 2), c,
                                                    kWheelBase, kStep / 2);
    CHECK(twice.position.x == Approx(whole.position.x).margin(1e-15));
    CHECK(twice.position.y == Approx(whole.position.y).margin(1e-15));
    CHECK(twice.heading == Approx(whole.heading).margin(1e-14));
  }
}

TEST_CASE("headings wrap to (-pi, pi]") {
  // 3.0 + 0.668 = 3.668 > pi  ->  3.668 - 2 pi = -2.615185.
  const Pose a = integrate_differential_drive({{1, 1}, 3.0}, {-167, 167}, kWheelBase, kStep);
  CHECK(a.heading == Approx(3.668 - 2 * kPi).margin(1e-14));
  // -3.0 - 0.668 = -3.668 <= -pi  ->  -3.668 + 2 pi = 2.615185.
  const Pose b = integrate_differential_drive({{1, 1}, -3.0}, {167, -167}, kWheelBase, kStep);
  CHECK(b.heading == Approx(-3.668 + 2 * kPi).margin(1e-14));
  // Many random steps from random headings all stay in (-pi, pi].
  embevo::Rng rng(7);
  for (int i = 0; i < 10000; ++i) {
    const double h = embevo::uniform_real(rng, -kPi, kPi);
    const WheelCommand c{embevo::uniform_real(rng, -1000, 1000), embevo::uniform_real(rng, -1000, 1000)};
    const double heading = integrate_differential_drive({{0, 0}, h}, c, kWheelBase, kStep).heading;
    REQUIRE(heading > -kPi);
    REQUIRE(heading <= kPi);
  }
}

TEST_CASE("a nearly straight step keeps full precision") {
  // (250, 250 + 1e-6) mm/s: omega = 1e-9 / 0.12 rad/s, dtheta = 2e-9 rad, v dt = 0.06 m (to 1e-8 relative).
  // The arc: x = (v dt) sinc(dtheta) = 0.06 (1 - 7e-19), y = (v dt) (1 - cos dtheta) / dtheta = 0.06 * dtheta / 2
  //        = 6e-11 m. The closed form through R = 3e7 m would lose y entirely (R * 1e-16 = 3e-9 m of rounding).
  // `diff` is the represented speed difference (exact by Sterbenz's lemma), about 1e-6 to 3e-8 relative.
  const double right = 250 + 1e-6;
  const double diff = right - 250;
  const double dtheta = diff * 1e-3 / 0.12 * kStep;
  const double distance = 0.5 * (250 + right) * 1e-3 * kStep;
  const Pose end = integrate_differential_drive({{0, 0}, 0}, {250, right}, kWheelBase, kStep);
  CHECK(end.position.x == Approx(distance).margin(1e-16));
  CHECK(end.position.y == Approx(distance * dtheta / 2).epsilon(1e-9));
  CHECK(end.heading == Approx(dtheta).epsilon(1e-9));

  // Either side of the straight-line bound (|dtheta| = 1e-9) the step matches the straight line to its sagitta:
  // the sideways offset y = (v dt) dtheta / 2 is kept on both sides (the chord still turns by dtheta / 2).
  for (const double turn : {0.999e-9, 1.001e-9}) {
    const double omega = turn / kStep;               // rad/s
    const double diff_mm = omega * kWheelBase * 1e3;  // right - left
    const WheelCommand c{250 - diff_mm / 2, 250 + diff_mm / 2};
    const double actual_turn = (c.right - c.left) * 1e-3 / kWheelBase * kStep;
    const Pose p = integrate_differential_drive({{0, 0}, 0}, c, kWheelBase, kStep);
    CHECK(p.position.x == Approx(0.06).margin(1e-15));
    CHECK(p.position.y == Approx(0.06 * actual_turn / 2).epsilon(1e-6));
  }
  // A gentle arc (R ~ 300 m), where the closed form is still accurate (rounding ~ R * 1e-16 = 3e-14 m).
  const double omega = 2e-4 / kStep;
  const double diff_mm = omega * kWheelBase * 1e3;
  const Pose s{{0.3, 0.4}, 0.7};
  const Pose p = integrate_differential_drive(s, {250 - diff_mm / 2, 250 + diff_mm / 2}, kWheelBase, kStep);
  const Vec2 exact = closed_form_arc(s, 0.25, omega, kStep);
  CHECK(p.position.x == Approx(exact.x).margin(1e-12));
  CHECK(p.position.y == Approx(exact.y).margin(1e-12));
}

TEST_CASE("every point of a step lies on its circle, tangent to the heading (random commands)") {
  // Constant twist: the centre stays at distance |R| = |v / omega| from C = p0 + R (-sin th0, cos th0), and the
  // velocity direction (the heading) is perpendicular to p - C.
  embevo::Rng rng(99);
  for (int i = 0; i < 2000; ++i) {
    const Pose s{{embevo::uniform_real(rng, 0, 2.5), embevo::uniform_real(rng, 0, 2.5)},
                 embevo::uniform_real(rng, -kPi, kPi)};
    const WheelCommand c{embevo::uniform_real(rng, -300, 300), embevo::uniform_real(rng, -300, 300)};
    const auto twist = survival::body_twist(c, kWheelBase);
    if (std::abs(twist.angular) < 1e-3) continue;
    const double radius = twist.linear / twist.angular;
    const Vec2 centre = s.position + Vec2{-std::sin(s.heading), std::cos(s.heading)} * radius;
    const StepArc arc(s, c, kWheelBase, kStep);
    const double f = embevo::uniform01(rng);
    const Pose p = arc.at(f);
    const Vec2 radial = p.position - centre;
    REQUIRE(radial.norm() == Approx(std::abs(radius)).margin(1e-12));
    REQUIRE(radial.dot({std::cos(p.heading), std::sin(p.heading)}) == Approx(0.0).margin(1e-12));
    REQUIRE(p.heading == Approx(survival::wrap_angle(s.heading + twist.angular * f * kStep)).margin(1e-14));
  }
}

TEST_CASE("CommandArc holds a command's arc whatever the pose, and StepArc built from it is the same arc") {
  // (167, 250) mm/s on b = 0.12 m for 0.24 s: v = 0.2085 m/s, omega = 0.083 / 0.12 rad/s.
  const survival::CommandArc arc({167, 250}, kWheelBase, kStep);
  CHECK(arc.distance == Approx(0.2085 * 0.24).epsilon(1e-15));
  CHECK(arc.turn == Approx(0.083 / 0.12 * 0.24).epsilon(1e-15));  // 0.166 rad
  CHECK_FALSE(arc.straight);
  CHECK(arc.twice_radius == Approx(2.0 * 0.2085 / (0.083 / 0.12)).epsilon(1e-14));
  CHECK(arc.cos_half_turn == std::cos(0.5 * arc.turn));
  CHECK(arc.sin_half_turn == std::sin(0.5 * arc.turn));

  const survival::CommandArc straight({250, 250}, kWheelBase, kStep);
  CHECK(straight.straight);
  CHECK(straight.turn == 0.0);
  CHECK(straight.twice_radius == 0.0);
  CHECK(straight.cos_half_turn == 1.0);
  CHECK(straight.sin_half_turn == 0.0);

  // From a precomputed CommandArc and heading direction, every point of the step is bit for bit the same.
  embevo::Rng rng(42);
  const WheelCommand commands[] = {{167, 250}, {250, 250}, {-167, 167}, {250, 167}, {-250, -250}, {0, 0}};
  for (int k = 0; k < 200; ++k) {
    const Pose start{{embevo::uniform_real(rng, 0.2, 2.3), embevo::uniform_real(rng, 0.2, 2.3)},
                     embevo::uniform_real(rng, -kPi, kPi)};
    const WheelCommand c = commands[k % 6];
    const StepArc direct(start, c, kWheelBase, kStep);
    const StepArc cached(start, start.heading_direction(), survival::CommandArc(c, kWheelBase, kStep));
    for (const double f : {0.0, 0.25, 0.5, 1.0}) {
      CHECK(cached.position_at(f).x == direct.position_at(f).x);
      CHECK(cached.position_at(f).y == direct.position_at(f).y);
      CHECK(cached.heading_at(f) == direct.heading_at(f));
    }
  }
}

TEST_CASE("BisectionScales: level k's factor is 0.5 / cos(theta / 2^(k+1)) for a first span theta") {
  // Hand-computed: theta = pi/2 gives cos(pi/4) = sqrt(1/2) at level 0, so 0.5 / sqrt(1/2) = sqrt(2) / 2.
  const survival::BisectionScales right_angle(std::cos(kPi / 2));
  CHECK(right_angle.scale[0] == Approx(std::sqrt(2.0) / 2.0).epsilon(1e-15));
  // cos(pi/8) = sqrt(2 + sqrt 2) / 2 at level 1.
  CHECK(right_angle.scale[1] == Approx(1.0 / std::sqrt(2.0 + std::sqrt(2.0))).epsilon(1e-15));
  // Every level against the closed form, for first spans among them the half turn of (167, 250) on 0.12 m.
  for (const double theta : {kPi / 2, 0.166 / 2, 0.5, 2.0}) {
    const survival::BisectionScales scales(std::cos(theta));
    for (int k = 0; k < survival::kMaxBisectionLevels; ++k) {
      CHECK(scales.scale[static_cast<std::size_t>(k)] ==
            Approx(0.5 / std::cos(theta / std::ldexp(1.0, k + 1))).epsilon(1e-13));
    }
  }
  // A straight move (first span 0): 0.5 at every level, exactly, as the half-angle recurrence gives from 1.
  const survival::BisectionScales straight;
  const survival::BisectionScales from_one(1.0);
  for (std::size_t k = 0; k < straight.scale.size(); ++k) {
    CHECK(straight.scale[k] == 0.5);
    CHECK(from_one.scale[k] == 0.5);
  }
  // A CommandArc holds the factors of its half turn; the straight line's are the straight move's.
  const survival::CommandArc arc({167, 250}, kWheelBase, kStep);
  CHECK(arc.bisection.scale == survival::BisectionScales(arc.cos_half_turn).scale);
  CHECK(survival::CommandArc::straight_line(0.05).bisection.scale == straight.scale);
}
