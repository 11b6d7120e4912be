// Plane geometry of the survival arena (Section 3.2): vectors, robot poses and the Cyber Rodent's body layout.
// World frame: x to the right, y up, origin at the arena's lower-left corner, metres. Robot frame: x forward,
// y to the robot's left. Headings in radians, counter-clockwise from the world x axis.
#pragma once

#include <embevo/math/backend.hpp>

#include <cmath>
#include <numbers>

namespace survival {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const noexcept { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const noexcept { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const noexcept { return {x * s, y * s}; }
  constexpr Vec2& operator+=(Vec2 o) noexcept { x += o.x; y += o.y; return *this; }
  [[nodiscard]] constexpr double dot(Vec2 o) const noexcept { return x * o.x + y * o.y; }
  [[nodiscard]] constexpr double norm_squared() const noexcept { return x * x + y * y; }
  [[nodiscard]] double norm() const noexcept { return std::sqrt(norm_squared()); }
};

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) noexcept {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a > std::numbers::pi) a -= two_pi;
  if (a <= -std::numbers::pi) a += two_pi;
  return a;
}

constexpr double degrees(double deg) noexcept { return deg * std::numbers::pi / 180.0; }

struct Pose {
  Vec2 position;
  double heading = 0.0;

  // A point given in this robot's frame (forward, left), in world coordinates.
  [[nodiscard]] Vec2 to_world(Vec2 local) const noexcept { return to_world(local, heading_direction()); }
  // The same with the heading's unit vector (cos, sin) given: the hot loop computes it once per step.
  [[nodiscard]] Vec2 to_world(Vec2 local, Vec2 direction) const noexcept {
    const double c = direction.x;
    const double s = direction.y;
    return {position.x + c * local.x - s * local.y, position.y + s * local.x + c * local.y};
  }
  // (cos heading, sin heading).
  [[nodiscard]] Vec2 heading_direction() const noexcept {
    const auto sc = embevo::DefaultMath::sincos(heading);  // DefaultMath: libm's, or portable (docs/math.md)
    return {sc.cos, sc.sin};
  }
  // A world point in this robot's frame.
  [[nodiscard]] Vec2 to_local(Vec2 world) const noexcept {
    const Vec2 d = world - position;
    const Vec2 u = heading_direction();
    return {u.x * d.x + u.y * d.y, -u.y * d.x + u.x * d.y};
  }
};

// The Cyber Rodent as the arena models it (docs/MODEL.md gives the reasons). The body is a disc: 22 cm long
// (Section 3.1), and a disc keeps collision exact and cheap. Points are in the robot frame (forward, left).
struct RobotGeometry {
  double body_radius = 0.11;        // m: 22 cm long
  double wheel_base = 0.09;         // m: distance between the two wheels (the screen's pick; first model 0.12)
  Vec2 camera{0.08, 0.0};           // front camera; vision angles and distances are measured from here
  Vec2 jaw{0.11, 0.0};              // magnetic jaw at the nose, where battery packs latch
  Vec2 ir_port{0.10, -0.02};        // infrared port, slightly ahead of the camera and right of centre
  Vec2 face{0.11, 0.0};             // the red face: the front of the robot
  Vec2 tail_led{-0.10, 0.0};        // the green tail LED on top of the rear
};

}  // namespace survival
