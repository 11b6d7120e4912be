// The Cyber Rodent's camera as the simulator models it (Section 3.1 "field of view ... approximately
// [-75°, 75°] ... within [-45°, 45°] ... batteries and tail LED up to approximately 1.2 m, the red face up to
// 0.8 m ... for the angles ±75° ... only up to approximately 0.2 m"; Section 3.2 "Gaussian noise ... standard
// deviation of 1° for all angle states, and ... 2 cm for all distance states").
//
// Angles are measured from the camera axis (the robot's heading), positive to the LEFT (counter-clockwise);
// distances from the camera to the target point. docs/MODEL.md ("Vision") gives the reason for every choice.
#pragma once

#include "survival/arena/geometry.hpp"

#include <embevo/math/backend.hpp>
#include <embevo/random/distributions.hpp>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

namespace survival {

// How the detection range falls from the full range at 45° to edge_range at 75° (Section 3.1 gives only the
// two anchors and "decreases rapidly").
enum class RangeFalloff {
  linear,     // linear in the angle
  geometric,  // exponential in the angle: R (edge / R)^t, t the fraction of the band (falls fastest near 45°)
};

// Every constant of the simulated camera; defaults are the paper's values.
struct VisionConfig {
  double field_of_view_half_angle = degrees(75.0);  // rad: nothing is seen beyond ±75° (Section 3.1)
  double full_range_half_angle = degrees(45.0);     // rad: within ±45° the full ranges below apply
  double battery_range = 1.2;                       // m: blue battery LED, within ±45°
  double tail_led_range = 1.2;                      // m: green tail LED, within ±45°
  double face_range = 0.8;                          // m: red face, within ±45°
  double edge_range = 0.2;                          // m: range of every target kind at ±75°
  // The face is a flat front panel: the observer's camera must lie within this angle of the observed robot's
  // heading, seen from the face. 90° = anywhere in front of the face's plane.
  double face_visible_half_angle = degrees(90.0);
  // The tail LED sits on top of the rear: the observer's camera must lie within this angle of the observed
  // robot's rear direction (its heading + 180°), seen from the LED. 90° (the default, chosen by the screen of
  // docs/RESULTS.md) = only from behind the robot, as if its front hid the LED; 180° (the second model) = from
  // every direction, the idealized simulator of §5.
  double tail_led_visible_half_angle = degrees(90.0);
  double angle_noise_sd = degrees(1.0);  // rad: Gaussian noise on every reported angle (Section 3.2)
  double distance_noise_sd = 0.02;       // m: Gaussian noise on every reported distance (Section 3.2)
  RangeFalloff falloff = RangeFalloff::linear;
  // Whether robot bodies hide what lies behind (or under) them: a target is not seen when the line from the
  // camera to it crosses the body disc of a robot other than the observer and the target's own robot.
  bool occlusion = false;
};

// Throws std::invalid_argument naming the first parameter that is out of its valid range.
inline void validate(const VisionConfig& c) {
  const auto fail = [](const char* name, const char* expected, double value) {
    throw std::invalid_argument(std::string("VisionConfig.") + name + ": expected " + expected + ", got " +
                                std::to_string(value));
  };
  const auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!(c.field_of_view_half_angle > 0.0 && c.field_of_view_half_angle <= std::numbers::pi))
    fail("field_of_view_half_angle", "a value in (0, pi] rad", c.field_of_view_half_angle);
  if (!(c.full_range_half_angle >= 0.0 && c.full_range_half_angle < c.field_of_view_half_angle))
    fail("full_range_half_angle", "a value in [0, field_of_view_half_angle) rad", c.full_range_half_angle);
  if (!finite_positive(c.edge_range)) fail("edge_range", "a finite value > 0 m", c.edge_range);
  if (!(finite_positive(c.battery_range) && c.battery_range >= c.edge_range))
    fail("battery_range", "a finite value >= edge_range", c.battery_range);
  if (!(finite_positive(c.tail_led_range) && c.tail_led_range >= c.edge_range))
    fail("tail_led_range", "a finite value >= edge_range", c.tail_led_range);
  if (!(finite_positive(c.face_range) && c.face_range >= c.edge_range))
    fail("face_range", "a finite value >= edge_range", c.face_range);
  if (!(c.face_visible_half_angle >= 0.0 && c.face_visible_half_angle <= std::numbers::pi))
    fail("face_visible_half_angle", "a value in [0, pi] rad", c.face_visible_half_angle);
  if (!(c.tail_led_visible_half_angle >= 0.0 && c.tail_led_visible_half_angle <= std::numbers::pi))
    fail("tail_led_visible_half_angle", "a value in [0, pi] rad", c.tail_led_visible_half_angle);
  if (!(std::isfinite(c.angle_noise_sd) && c.angle_noise_sd >= 0.0))
    fail("angle_noise_sd", "a finite value >= 0 rad", c.angle_noise_sd);
  if (!(std::isfinite(c.distance_noise_sd) && c.distance_noise_sd >= 0.0))
    fail("distance_noise_sd", "a finite value >= 0 m", c.distance_noise_sd);
  if (c.falloff != RangeFalloff::linear && c.falloff != RangeFalloff::geometric)
    fail("falloff", "RangeFalloff::linear or ::geometric", static_cast<double>(c.falloff));
}

// One target as the camera reports it. When not visible, angle and distance are 0.
struct Sighting {
  bool visible = false;
  double angle = 0.0;     // rad from the camera axis, positive to the left
  double distance = 0.0;  // m from the camera to the target point
};

// The closest visible battery, tail LED and face of another robot (each chosen independently).
struct Percept {
  Sighting battery;
  Sighting tail;
  Sighting face;
};

namespace detail {

// "The angle between a vector and an axis is at most A", decided without trigonometry or square roots from
// the vector's projection p on the axis and its squared norm n2: p >= sqrt(n2) cos A, squared.
struct AngleBound {
  double cosine;
  double cosine_squared;

  explicit AngleBound(double half_angle) noexcept
      : cosine(embevo::DefaultMath::cos(half_angle)), cosine_squared(cosine * cosine) {}

  [[nodiscard]] bool admits(double projection, double norm_squared) const noexcept {
    // Non-short-circuit & and |: the signs of random scenes are unpredictable branches, a set-and-combine is not.
    const double rhs = norm_squared * cosine_squared;
    return cosine >= 0.0 ? (projection >= 0.0) & (projection * projection >= rhs)
                         : (projection >= 0.0) | (projection * projection <= rhs);
  }
};

// The configuration's angles as bounds, computed once.
struct VisionCosines {
  AngleBound field_of_view;
  AngleBound full_range;
  AngleBound face_visible;
  AngleBound tail_led_visible;
  bool tail_led_all_round;    // tail_led_visible_half_angle >= pi: no test at all (not even a rounded one)
  double inverse_band_width;  // 1 / (field_of_view_half_angle - full_range_half_angle)
};

inline VisionCosines vision_cosines(const VisionConfig& c) noexcept {
  return {AngleBound(c.field_of_view_half_angle),
          AngleBound(c.full_range_half_angle),
          AngleBound(c.face_visible_half_angle),
          AngleBound(c.tail_led_visible_half_angle),
          c.tail_led_visible_half_angle >= std::numbers::pi,
          1.0 / (c.field_of_view_half_angle - c.full_range_half_angle)};
}

// detection_range with 1 / (field_of_view_half_angle - full_range_half_angle) given.
inline double detection_range(double abs_angle, double central_range, const VisionConfig& c,
                              double inverse_band_width) noexcept {
  if (!(abs_angle <= c.field_of_view_half_angle)) return 0.0;
  if (abs_angle <= c.full_range_half_angle) return central_range;
  const double t = (abs_angle - c.full_range_half_angle) * inverse_band_width;
  if (c.falloff == RangeFalloff::geometric) {
    return central_range * embevo::DefaultMath::pow(c.edge_range / central_range, t);
  }
  return central_range + (c.edge_range - central_range) * t;
}

// Whether the segment from `from` to `to` passes through the open disc of radius `radius` around `centre`.
inline bool segment_crosses_disc(Vec2 from, Vec2 to, Vec2 centre, double radius) noexcept {
  const Vec2 d = to - from;
  const double length2 = d.norm_squared();
  double u = length2 > 0.0 ? (centre - from).dot(d) / length2 : 0.0;
  u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
  return (from + d * u - centre).norm_squared() < radius * radius;
}

// A frame given by its origin and the cosine / sine of its heading.
struct Frame {
  Vec2 origin;
  double cos_heading;
  double sin_heading;

  [[nodiscard]] Vec2 rotate(Vec2 local) const noexcept {
    return {cos_heading * local.x - sin_heading * local.y, sin_heading * local.x + cos_heading * local.y};
  }
  [[nodiscard]] Vec2 to_local(Vec2 world) const noexcept {
    const Vec2 d = world - origin;
    return {cos_heading * d.x + sin_heading * d.y, -sin_heading * d.x + cos_heading * d.y};
  }
};

// Whether `viewpoint` lies within face_visible_half_angle of the heading `heading_dir` (unit vector), seen
// from the face at `face_world`.
inline bool face_turned_towards(Vec2 face_world, Vec2 heading_dir, Vec2 viewpoint,
                                const AngleBound& face_visible) noexcept {
  const Vec2 to_viewpoint = viewpoint - face_world;
  return face_visible.admits(to_viewpoint.dot(heading_dir), to_viewpoint.norm_squared());
}

// Whether `viewpoint` lies within tail_led_visible_half_angle of the rear direction −`heading_dir`, seen from
// the tail LED at `led_world` (always, for a half angle of 180°).
inline bool tail_led_turned_towards(Vec2 led_world, Vec2 heading_dir, Vec2 viewpoint,
                                    const VisionCosines& k) noexcept {
  const Vec2 rear{-heading_dir.x, -heading_dir.y};
  return k.tail_led_all_round || face_turned_towards(led_world, rear, viewpoint, k.tail_led_visible);
}

// Two independent standard normal variates from one accepted point of Marsaglia's polar method: a sighting
// needs exactly two (angle and distance), so no variate is discarded.
template <embevo::RandomEngine64 G>
std::pair<double, double> standard_normal_pair(G& rng) noexcept {
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * embevo::uniform01(rng) - 1.0;
    v = 2.0 * embevo::uniform01(rng) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * embevo::DefaultMath::log(s) / s);
  return {u * f, v * f};
}

// The closest visible candidate of one kind found so far, kept in the camera frame until the end.
class Closest {
 public:
  explicit Closest(double central_range) noexcept
      : central_range_(central_range), limit_(central_range * central_range) {}

  // Keeps the target at `local_target` (camera frame: x along the axis, y to the left) when it is visible and
  // no farther than the best so far (so a tie keeps the later one). Visible: within the field of view and no
  // farther than detection_range(|angle|); the angle is computed only in the 45°-75° falloff band.
  void offer(Vec2 local_target, const VisionConfig& c, const VisionCosines& k) noexcept {
    const double d2 = local_target.norm_squared();
    // One branch for the common rejections (out of range, farther than the best, outside the field of view):
    // in random scenes these outcomes are unpredictable, so they are combined without short-circuits.
    if (!((d2 <= limit_) & k.field_of_view.admits(local_target.x, d2))) return;
    double abs_angle = -1.0;
    if (!(k.full_range.admits(local_target.x, d2) | (d2 <= c.edge_range * c.edge_range))) {
      // The falloff band, where the range depends on the angle. (Bracketing the angle from its cosine to
      // skip this atan2 was measured slower: the extra square root, division and branches cost more.)
      abs_angle = embevo::DefaultMath::atan2(std::abs(local_target.y), local_target.x);
      const double range = detection_range(abs_angle, central_range_, c, k.inverse_band_width);
      if (!(d2 <= range * range)) return;
    }
    limit_ = d2;
    local_ = local_target;
    abs_angle_ = abs_angle;
    found_ = true;
  }

  // The true (noise-free) sighting of the closest visible candidate.
  [[nodiscard]] Sighting sighting() const noexcept {
    if (!found_) return {};
    const double angle =
        abs_angle_ >= 0.0 ? std::copysign(abs_angle_, local_.y) : embevo::DefaultMath::atan2(local_.y, local_.x);
    return {true, angle, std::sqrt(limit_)};
  }

 private:
  double central_range_;
  double limit_;  // squared distance a new target must not exceed: central_range^2, then the best so far
  Vec2 local_{};
  double abs_angle_ = -1.0;  // >= 0 when offer computed it
  bool found_ = false;
};

// Adds the Section 3.2 noise to a visible sighting (one normal pair: angle, then distance).
template <embevo::RandomEngine64 G>
void add_noise(Sighting& s, const VisionConfig& c, G& rng) noexcept {
  if (!s.visible) return;
  const auto [z_angle, z_distance] = standard_normal_pair(rng);
  s.angle += c.angle_noise_sd * z_angle;
  s.distance += c.distance_noise_sd * z_distance;
}

}  // namespace detail

// How far a target is detected at |angle| from the camera axis (Section 3.1): the full (central) range up to
// full_range_half_angle, then linear in angle down to edge_range at field_of_view_half_angle, and 0 beyond.
[[nodiscard]] inline double detection_range(double abs_angle_rad, double central_range,
                                            const VisionConfig& c) noexcept {
  return detail::detection_range(abs_angle_rad, central_range, c,
                                 1.0 / (c.field_of_view_half_angle - c.full_range_half_angle));
}

// The world positions a robot's body shows to the cameras of the others, and its own camera frame: computed
// once per robot and step (one sine and cosine) and shared by every observer.
struct BodyPoints {
  Vec2 position;
  Vec2 heading_direction;  // unit vector (cos heading, sin heading)
  Vec2 camera;
  Vec2 face;
  Vec2 tail_led;
};

// `direction`: (cos, sin) of pose.heading, when the caller has it already.
[[nodiscard]] inline BodyPoints body_points(const Pose& pose, Vec2 direction, const RobotGeometry& geometry) noexcept {
  const detail::Frame body{pose.position, direction.x, direction.y};
  return {pose.position, direction, pose.position + body.rotate(geometry.camera),
          pose.position + body.rotate(geometry.face), pose.position + body.rotate(geometry.tail_led)};
}
[[nodiscard]] inline BodyPoints body_points(const Pose& pose, const RobotGeometry& geometry) noexcept {
  return body_points(pose, pose.heading_direction(), geometry);
}

namespace detail {

// Robots given by pose: BodyPoints computed on demand (one sine and cosine each).
struct BodiesFromPoses {
  std::span<const Pose> robots;
  const RobotGeometry* geometry;

  [[nodiscard]] std::size_t size() const noexcept { return robots.size(); }
  [[nodiscard]] Vec2 position(std::size_t r) const noexcept { return robots[r].position; }
  [[nodiscard]] BodyPoints body(std::size_t r) const noexcept { return body_points(robots[r], *geometry); }
};

// Robots given by their BodyPoints for this step.
struct GivenBodies {
  std::span<const BodyPoints> bodies;

  [[nodiscard]] std::size_t size() const noexcept { return bodies.size(); }
  [[nodiscard]] Vec2 position(std::size_t r) const noexcept { return bodies[r].position; }
  [[nodiscard]] BodyPoints body(std::size_t r) const noexcept { return bodies[r]; }
};

// Perception shared by the Pose and the BodyPoints entry points. A robot's BodyPoints are asked for only when
// its centre is close enough to the camera to show something.
template <class Bodies, embevo::RandomEngine64 G>
Percept perceive_from(int self, const Bodies& robots, std::span<const std::uint8_t> tail_led_on,
                      std::span<const Vec2> batteries, const RobotGeometry& geometry, const VisionConfig& c,
                      const VisionCosines& k, G& rng) noexcept {
  const std::size_t robot_count = robots.size();
  assert(self >= 0 && static_cast<std::size_t>(self) < robot_count);
  assert(tail_led_on.size() == robot_count);
  const BodyPoints me = robots.body(static_cast<std::size_t>(self));
  assert(std::isfinite(me.camera.x) && std::isfinite(me.camera.y) && std::isfinite(me.heading_direction.x));
  const Frame camera{me.camera, me.heading_direction.x, me.heading_direction.y};

  // With occlusion, a target is hidden by the body of any robot but the observer and the target's owner
  // (owner: the robot index, or -1 for a battery pack).
  const auto hidden = [&](Vec2 target, std::size_t owner) {
    if (!c.occlusion) return false;
    for (std::size_t q = 0; q < robot_count; ++q) {
      if (q == static_cast<std::size_t>(self) || q == owner) continue;
      if (segment_crosses_disc(camera.origin, target, robots.position(q), geometry.body_radius)) return true;
    }
    return false;
  };
  constexpr std::size_t no_owner = ~std::size_t{0};

  Closest battery(c.battery_range);
  for (const Vec2 b : batteries) {
    if (!hidden(b, no_owner)) battery.offer(camera.to_local(b), c, k);
  }

  // A robot whose centre is farther than this from the camera can show neither its tail LED nor its face.
  const double tail_reach = c.tail_led_range + geometry.tail_led.norm();
  const double face_reach = c.face_range + geometry.face.norm();
  const double reach = tail_reach > face_reach ? tail_reach : face_reach;
  Closest tail(c.tail_led_range);
  Closest face(c.face_range);
  for (std::size_t r = 0; r < robot_count; ++r) {
    if (r == static_cast<std::size_t>(self)) continue;
    if ((robots.position(r) - camera.origin).norm_squared() > reach * reach) continue;
    const BodyPoints other = robots.body(r);
    if (tail_led_on[r] && tail_led_turned_towards(other.tail_led, other.heading_direction, camera.origin, k) &&
        !hidden(other.tail_led, r)) {
      tail.offer(camera.to_local(other.tail_led), c, k);
    }
    if (face_turned_towards(other.face, other.heading_direction, camera.origin, k.face_visible) &&
        !hidden(other.face, r)) {
      face.offer(camera.to_local(other.face), c, k);
    }
  }

  Percept p{battery.sighting(), tail.sighting(), face.sighting()};
  add_noise(p.battery, c, rng);
  add_noise(p.tail, c, rng);
  add_noise(p.face, c, rng);
  return p;
}

}  // namespace detail

// The camera model with its configuration validated (std::invalid_argument at construction) and the
// cosines of its angles computed once: the entry point for the simulation's hot path.
class Vision {
 public:
  explicit Vision(const VisionConfig& config = {})
      : config_(validated(config)), cosines_(detail::vision_cosines(config)) {}

  [[nodiscard]] const VisionConfig& config() const noexcept { return config_; }

  // What robot `self` sees, given every robot's BodyPoints for this step (see the free perceive below).
  template <embevo::RandomEngine64 G>
  [[nodiscard]] Percept perceive(int self, std::span<const BodyPoints> bodies,
                                 std::span<const std::uint8_t> tail_led_on, std::span<const Vec2> batteries,
                                 const RobotGeometry& geometry, G& rng) const noexcept {
    return detail::perceive_from(self, detail::GivenBodies{bodies}, tail_led_on, batteries, geometry, config_,
                                 cosines_, rng);
  }

  // The same from poses: computes the BodyPoints of the robots that are close enough.
  template <embevo::RandomEngine64 G>
  [[nodiscard]] Percept perceive(int self, std::span<const Pose> robots, std::span<const std::uint8_t> tail_led_on,
                                 std::span<const Vec2> batteries, const RobotGeometry& geometry,
                                 G& rng) const noexcept {
    return detail::perceive_from(self, detail::BodiesFromPoses{robots, &geometry}, tail_led_on, batteries, geometry,
                                 config_, cosines_, rng);
  }

 private:
  static const VisionConfig& validated(const VisionConfig& c) {
    validate(c);
    return c;
  }

  VisionConfig config_;
  detail::VisionCosines cosines_;
};

// The noise-free sighting of one target point (a battery, or a tail LED) by the observer's camera: visible when
// within the field of view and no farther than detection_range(|angle|, central_range). The face's extra
// condition (seen from the front only) is face_visible_from's, the tail LED's tail_led_visible_from's.
[[nodiscard]] inline Sighting look_at(const Pose& observer, const RobotGeometry& geometry, Vec2 target_world,
                                      double central_range, const VisionConfig& c) noexcept {
  const BodyPoints me = body_points(observer, geometry);
  const detail::Frame camera{me.camera, me.heading_direction.x, me.heading_direction.y};
  detail::Closest closest(central_range);
  closest.offer(camera.to_local(target_world), c, detail::vision_cosines(c));
  return closest.sighting();
}

// Whether the tail LED of `observed` can be seen from `viewpoint` (a camera position in the world): from within
// tail_led_visible_half_angle of the observed robot's rear direction (from everywhere by default).
[[nodiscard]] inline bool tail_led_visible_from(const Pose& observed, const RobotGeometry& geometry, Vec2 viewpoint,
                                                const VisionConfig& c) noexcept {
  const BodyPoints other = body_points(observed, geometry);
  return detail::tail_led_turned_towards(other.tail_led, other.heading_direction, viewpoint, detail::vision_cosines(c));
}

// Whether the face of `observed` is turned towards `viewpoint` (a camera position in the world): the face is
// a flat panel, visible only from within face_visible_half_angle of the observed robot's heading.
[[nodiscard]] inline bool face_visible_from(const Pose& observed, const RobotGeometry& geometry, Vec2 viewpoint,
                                            const VisionConfig& c) noexcept {
  const BodyPoints other = body_points(observed, geometry);
  return detail::face_turned_towards(other.face, other.heading_direction, viewpoint,
                                     detail::AngleBound(c.face_visible_half_angle));
}

// What robot `self` sees (Sections 3.1, 3.2): the closest visible battery, tail LED (of a robot whose LED is on and,
// unless the LED is visible all round, whose rear is turned towards the camera) and face (of a robot turned towards
// the camera), each closest by true distance (an exact tie: the higher index); then Gaussian noise is added to the
// angle and the distance of each visible one, one normal pair per sighting in the order battery, tail, face. Noise
// may carry a reported angle past ±75° or a distance below 0: the encoders clamp. Occlusion only with
// VisionConfig::occlusion. No allocation; atan2 only for the chosen targets and for candidates in the 45°-75°
// falloff band. The configuration is not validated here and its cosines are recomputed per call: the simulation's
// hot path uses Vision.
template <embevo::RandomEngine64 G>
[[nodiscard]] Percept perceive(int self, std::span<const Pose> robots, std::span<const std::uint8_t> tail_led_on,
                               std::span<const Vec2> batteries, const RobotGeometry& geometry, const VisionConfig& c,
                               G& rng) noexcept {
  return detail::perceive_from(self, detail::BodiesFromPoses{robots, &geometry}, tail_led_on, batteries, geometry, c,
                               detail::vision_cosines(c), rng);
}

}  // namespace survival
