#include "survival/arena/vision.hpp"

#include <embevo/math/backend.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

using namespace survival;

namespace {

const RobotGeometry geometry{};

VisionConfig noise_free() {
  VisionConfig c;
  c.angle_noise_sd = 0.0;
  c.distance_noise_sd = 0.0;
  return c;
}

// The tail LED seen from every direction (180°, the second model), for scenes that need a robot's face and tail
// LED in view together: with the default 90° they never are.
VisionConfig tail_all_round(VisionConfig c = VisionConfig{}) {
  c.tail_led_visible_half_angle = degrees(180.0);
  return c;
}

// The observer of most scenes: at (1, 1) facing +x, so its camera is at (1.08, 1).
const Pose observer{{1.0, 1.0}, 0.0};

// The world point at `angle_deg` from the camera axis (positive to the left) and `distance` from the camera.
Vec2 seen_at(const Pose& o, double angle_deg, double distance) {
  const Vec2 camera = o.to_world(geometry.camera);
  const double a = o.heading + degrees(angle_deg);
  return {camera.x + distance * std::cos(a), camera.y + distance * std::sin(a)};
}

// A robot whose face (on its axis, 0.11 m ahead of its centre) is at `face`, with its heading `off_deg` away
// from the direction from its face to `viewpoint`.
Pose robot_with_face_at(Vec2 face, Vec2 viewpoint, double off_deg) {
  const Vec2 to_view = viewpoint - face;
  const double heading = std::atan2(to_view.y, to_view.x) + degrees(off_deg);
  return {face - Vec2{std::cos(heading), std::sin(heading)} * geometry.face.x, heading};
}

// A robot whose tail LED (on its axis, 0.10 m behind its centre) is at `tail`, heading `heading`.
Pose robot_with_tail_at(Vec2 tail, double heading) {
  return {tail + Vec2{std::cos(heading), std::sin(heading)} * (-geometry.tail_led.x), heading};
}

// A robot whose tail LED is at `tail` and whose rear direction (heading + 180°) is `off_deg` from the direction
// from the LED to `viewpoint`: 0 = the viewpoint straight behind it, 180 = straight ahead of it.
Pose robot_with_rear_towards(Vec2 tail, Vec2 viewpoint, double off_deg) {
  const Vec2 to_view = viewpoint - tail;
  return robot_with_tail_at(tail, std::atan2(to_view.y, to_view.x) + std::numbers::pi + degrees(off_deg));
}

// What robot 0 sees.
Percept see(std::span<const Pose> robots, std::span<const std::uint8_t> leds, std::span<const Vec2> batteries,
            const VisionConfig& c = noise_free(), std::uint64_t seed = 1) {
  embevo::Rng rng(seed);
  return perceive(0, robots, leds, batteries, geometry, c, rng);
}

// What robot 0 sees of one battery.
Sighting battery_seen(Vec2 battery, const VisionConfig& c = noise_free()) {
  const std::array<Pose, 1> robots{observer};
  const std::array<std::uint8_t, 1> leds{1};
  const std::array<Vec2, 1> batteries{battery};
  return see(robots, leds, batteries, c).battery;
}

// What robot 0 sees of robot 1 (LED on or off).
Percept robot_seen(const Pose& other, bool led_on, const VisionConfig& c = noise_free()) {
  const std::array<Pose, 2> robots{observer, other};
  const std::array<std::uint8_t, 2> leds{1, static_cast<std::uint8_t>(led_on ? 1 : 0)};
  return see(robots, leds, std::span<const Vec2>{}, c);
}

// Marsaglia's polar method written out here, independently of the code under test.
std::array<double, 2> polar_pair(embevo::Rng& rng) {
  for (;;) {
    const double u = 2.0 * embevo::uniform01(rng) - 1.0;
    const double v = 2.0 * embevo::uniform01(rng) - 1.0;
    const double s = u * u + v * v;
    if (s < 1.0 && s > 0.0) {
      const double f = std::sqrt(-2.0 * std::log(s) / s);
      return {u * f, v * f};
    }
  }
}

}  // namespace

TEST_CASE("detection_range: full range to 45°, linear falloff to 0.2 m at 75°, nothing beyond") {
  const VisionConfig c;
  CHECK(detection_range(0.0, 1.2, c) == Approx(1.2));
  CHECK(detection_range(degrees(30.0), 1.2, c) == Approx(1.2));
  CHECK(detection_range(degrees(45.0), 1.2, c) == Approx(1.2));
  CHECK(detection_range(degrees(60.0), 1.2, c) == Approx(0.7));        // 1.2 - 1.0 * 15/30
  CHECK(detection_range(degrees(70.0), 1.2, c) == Approx(1.2 - 25.0 / 30.0));  // 0.3667
  CHECK(detection_range(degrees(75.0), 1.2, c) == Approx(0.2));
  CHECK(detection_range(degrees(75.1), 1.2, c) == 0.0);
  CHECK(detection_range(degrees(60.0), 0.8, c) == Approx(0.5));        // faces: 0.8 - 0.6 * 15/30
  CHECK(detection_range(degrees(75.0), 0.8, c) == Approx(0.2));
  CHECK(detection_range(std::nan(""), 1.2, c) == 0.0);
}

TEST_CASE("look_at: angle from the camera axis, positive to the left, distance from the camera") {
  const VisionConfig c = noise_free();
  // Observer at (1, 1) facing north: camera at (1, 1.08); target (0.5, 1.58) is 0.5 forward, 0.5 to the left
  // (west): angle +45°, distance sqrt(0.5) = 0.70711.
  const Pose north{{1.0, 1.0}, std::numbers::pi / 2.0};
  const Sighting left = look_at(north, geometry, {0.5, 1.58}, 1.2, c);
  REQUIRE(left.visible);
  CHECK(left.angle == Approx(std::numbers::pi / 4.0));
  CHECK(left.distance == Approx(std::sqrt(0.5)));
  // (1.3, 1.48): 0.4 forward, 0.3 to the right (east): angle -atan(0.3/0.4) = -36.87°, distance 0.5.
  const Sighting right = look_at(north, geometry, {1.3, 1.48}, 1.2, c);
  REQUIRE(right.visible);
  CHECK(right.angle == Approx(-std::atan(0.75)));
  CHECK(right.distance == Approx(0.5));
  // Behind the camera: not visible, and then angle and distance are 0.
  const Sighting behind = look_at(north, geometry, {1.0, 0.5}, 1.2, c);
  CHECK_FALSE(behind.visible);
  CHECK(behind.angle == 0.0);
  CHECK(behind.distance == 0.0);
}

TEST_CASE("batteries: seen to 1.2 m within ±45°, and the range is measured from the camera") {
  for (const double side : {1.0, -1.0}) {
    CAPTURE(side);
    CHECK(battery_seen(seen_at(observer, 0.0, 1.199)).visible);
    CHECK_FALSE(battery_seen(seen_at(observer, 0.0, 1.201)).visible);
    CHECK(battery_seen(seen_at(observer, side * 30.0, 1.199)).visible);
    CHECK(battery_seen(seen_at(observer, side * 44.9, 1.19)).visible);
    // Just past 45° the range has started to fall: 1.2 - 1.0 * 0.5/30 = 1.1833 < 1.19.
    CHECK_FALSE(battery_seen(seen_at(observer, side * 45.5, 1.19)).visible);
  }
  // 1.25 m from the robot's centre is 1.17 m from its camera: visible.
  CHECK(battery_seen({1.0 + 1.25, 1.0}).visible);
}

TEST_CASE("batteries: the 45°-75° falloff and the ±75° field of view") {
  for (const double side : {1.0, -1.0}) {
    CAPTURE(side);
    // 60°: range 0.7 m.
    CHECK(battery_seen(seen_at(observer, side * 60.0, 0.69)).visible);
    CHECK_FALSE(battery_seen(seen_at(observer, side * 60.0, 0.71)).visible);
    // 70°: range 1.2 - 25/30 = 0.3667 m.
    CHECK(battery_seen(seen_at(observer, side * 70.0, 0.36)).visible);
    CHECK_FALSE(battery_seen(seen_at(observer, side * 70.0, 0.37)).visible);
    // 74.9°: range 1.2 - 29.9/30 = 0.2033 m.
    CHECK(battery_seen(seen_at(observer, side * 74.9, 0.20)).visible);
    CHECK_FALSE(battery_seen(seen_at(observer, side * 74.9, 0.21)).visible);
    // Past the field of view nothing is seen, however close.
    CHECK(battery_seen(seen_at(observer, side * 74.9, 0.05)).visible);
    CHECK_FALSE(battery_seen(seen_at(observer, side * 75.1, 0.05)).visible);
    CHECK_FALSE(battery_seen(seen_at(observer, side * 120.0, 0.05)).visible);
  }
}

TEST_CASE("visibility agrees with the reference rule (atan2, then detection_range) on random points") {
  // The fast path decides most targets in the 45°-75° band without atan2; it must decide exactly like the
  // rule "|angle| <= field of view and distance <= detection_range(|angle|)". Points within 1e-7 of a limit
  // are skipped (rounding may go either way there).
  VisionConfig wide = noise_free();  // a field of view over 90°: no bracket, always atan2
  wide.field_of_view_half_angle = degrees(100.0);
  VisionConfig narrow = noise_free();
  narrow.field_of_view_half_angle = degrees(60.0);
  narrow.full_range_half_angle = degrees(20.0);
  narrow.edge_range = 0.3;
  narrow.face_range = 0.5;
  VisionConfig no_full_cone = noise_free();
  no_full_cone.full_range_half_angle = 0.0;
  embevo::Rng rng(777);
  for (const VisionConfig& c : {noise_free(), wide, narrow, no_full_cone}) {
    for (const double central : {c.battery_range, c.face_range}) {
      CAPTURE(c.field_of_view_half_angle, c.full_range_half_angle, central);
      const Pose o{{1.0, 1.0}, embevo::uniform_real(rng, -3.0, 3.0)};
      const Vec2 camera = o.to_world(geometry.camera);
      int mismatches = 0;
      int in_band = 0;
      int visible = 0;
      for (int i = 0; i < 100000; ++i) {
        const Vec2 p = camera + Vec2{embevo::uniform_real(rng, -1.4, 1.4), embevo::uniform_real(rng, -1.4, 1.4)};
        const Vec2 local = o.to_local(p) - geometry.camera;
        const double d = local.norm();
        const double angle = std::abs(std::atan2(local.y, local.x));
        const double range = detection_range(angle, central, c);
        if (std::abs(angle - c.field_of_view_half_angle) < 1e-7 || std::abs(d - range) < 1e-7) continue;
        const bool expected = angle <= c.field_of_view_half_angle && d <= range;
        const Sighting s = look_at(o, geometry, p, central, c);
        if (s.visible != expected) ++mismatches;
        if (expected && angle > c.full_range_half_angle) ++in_band;
        if (s.visible) {
          ++visible;
          if (std::abs(s.distance - d) > 1e-12 || std::abs(std::abs(s.angle) - angle) > 1e-12) ++mismatches;
        }
      }
      CHECK(mismatches == 0);
      CHECK(in_band > 1000);  // the band was exercised
      CHECK(visible >= in_band);
    }
  }
}

TEST_CASE("the reported angle and distance of a noise-free sighting are the true ones") {
  const Sighting s = battery_seen(seen_at(observer, -62.0, 0.5));  // in the falloff band: range 0.633 m
  REQUIRE(s.visible);
  CHECK(s.angle == Approx(degrees(-62.0)));
  CHECK(s.distance == Approx(0.5));
  const Sighting t = battery_seen(seen_at(observer, 12.0, 0.9));
  REQUIRE(t.visible);
  CHECK(t.angle == Approx(degrees(12.0)));
  CHECK(t.distance == Approx(0.9));
}

TEST_CASE("tail LED: seen to 1.2 m when on, never when off") {
  const VisionConfig all_round = tail_all_round(noise_free());
  for (const double heading : {0.0, 2.0, -2.5}) {  // the other robot facing away, sideways, towards
    CAPTURE(heading);
    const Percept near = robot_seen(robot_with_tail_at(seen_at(observer, 0.0, 1.199), heading), true, all_round);
    CHECK(near.tail.visible);
    CHECK(near.tail.distance == Approx(1.199));
    CHECK_FALSE(
        robot_seen(robot_with_tail_at(seen_at(observer, 0.0, 1.201), heading), true, all_round).tail.visible);
    CHECK_FALSE(robot_seen(robot_with_tail_at(seen_at(observer, 0.0, 0.5), heading), false, all_round).tail.visible);
  }
  // With the default 90°: the robot facing away (heading 0, its rear towards the camera) shows it; facing the
  // camera (heading -2.5 rad: 37° off straight on) it does not.
  CHECK(robot_seen(robot_with_tail_at(seen_at(observer, 0.0, 1.199), 0.0), true).tail.visible);
  CHECK_FALSE(robot_seen(robot_with_tail_at(seen_at(observer, 0.0, 1.199), -2.5), true).tail.visible);
  // The same falloff as batteries: at -60° the range is 0.7 m.
  CHECK(robot_seen(robot_with_tail_at(seen_at(observer, -60.0, 0.69), 0.0), true).tail.visible);
  CHECK_FALSE(robot_seen(robot_with_tail_at(seen_at(observer, -60.0, 0.71), 0.0), true).tail.visible);
  CHECK_FALSE(robot_seen(robot_with_tail_at(seen_at(observer, 75.1, 0.1), 0.0), true).tail.visible);
}

TEST_CASE("face: seen to 0.8 m within ±45°, falling to 0.2 m at ±75°") {
  const Vec2 camera = observer.to_world(geometry.camera);
  const auto face_seen = [&](double angle_deg, double distance) {
    return robot_seen(robot_with_face_at(seen_at(observer, angle_deg, distance), camera, 0.0), false).face;
  };
  for (const double side : {1.0, -1.0}) {
    CAPTURE(side);
    const Sighting s = face_seen(side * 20.0, 0.799);
    REQUIRE(s.visible);
    CHECK(s.angle == Approx(degrees(side * 20.0)));
    CHECK(s.distance == Approx(0.799));
    CHECK_FALSE(face_seen(side * 20.0, 0.801).visible);
    CHECK(face_seen(side * 44.9, 0.79).visible);
    // 60°: range 0.8 - 0.6 * 15/30 = 0.5 m.
    CHECK(face_seen(side * 60.0, 0.49).visible);
    CHECK_FALSE(face_seen(side * 60.0, 0.51).visible);
    CHECK(face_seen(side * 74.9, 0.15).visible);
    CHECK_FALSE(face_seen(side * 75.1, 0.15).visible);
  }
}

TEST_CASE("face: seen only from in front of the other robot") {
  const Vec2 camera = observer.to_world(geometry.camera);
  const Vec2 face = seen_at(observer, 10.0, 0.5);
  for (const double side : {1.0, -1.0}) {
    CAPTURE(side);
    // Default 90°: the camera must be in front of the face's plane.
    CHECK(robot_seen(robot_with_face_at(face, camera, side * 89.0), false).face.visible);
    CHECK_FALSE(robot_seen(robot_with_face_at(face, camera, side * 91.0), false).face.visible);
    CHECK(face_visible_from(robot_with_face_at(face, camera, side * 89.0), geometry, camera, VisionConfig{}));
    CHECK_FALSE(face_visible_from(robot_with_face_at(face, camera, side * 91.0), geometry, camera, VisionConfig{}));
    // A narrower panel.
    VisionConfig narrow = noise_free();
    narrow.face_visible_half_angle = degrees(60.0);
    CHECK(robot_seen(robot_with_face_at(face, camera, side * 59.0), false, narrow).face.visible);
    CHECK_FALSE(robot_seen(robot_with_face_at(face, camera, side * 61.0), false, narrow).face.visible);
  }
  // Facing away: the tail LED is seen, the face is not.
  const Percept away = robot_seen(robot_with_face_at(face, camera, 180.0), true);
  CHECK_FALSE(away.face.visible);
  CHECK(away.tail.visible);
}

TEST_CASE("tail LED: seen only from behind by default, from every direction with 180 degrees") {
  const Vec2 camera = observer.to_world(geometry.camera);
  const Vec2 tail = seen_at(observer, -10.0, 0.9);
  CHECK(VisionConfig{}.tail_led_visible_half_angle == degrees(90.0));  // docs/RESULTS.md, the screen's pick
  for (const double side : {1.0, -1.0}) {
    CAPTURE(side);
    // Default 90°: only from behind the robot (the half-plane behind its rear).
    CHECK(robot_seen(robot_with_rear_towards(tail, camera, side * 0.0), true).tail.visible);
    CHECK(robot_seen(robot_with_rear_towards(tail, camera, side * 89.0), true).tail.visible);
    CHECK_FALSE(robot_seen(robot_with_rear_towards(tail, camera, side * 91.0), true).tail.visible);
    CHECK_FALSE(robot_seen(robot_with_rear_towards(tail, camera, side * 179.0), true).tail.visible);
    CHECK(tail_led_visible_from(robot_with_rear_towards(tail, camera, side * 89.0), geometry, camera,
                                VisionConfig{}));
    CHECK_FALSE(tail_led_visible_from(robot_with_rear_towards(tail, camera, side * 91.0), geometry, camera,
                                      VisionConfig{}));
    // 180° (the second model): from behind, from the side and from straight ahead (beyond the face's 0.8 m).
    const VisionConfig all_round = tail_all_round(noise_free());
    for (const double off : {0.0, 89.0, 91.0, 179.0}) {
      CAPTURE(off);
      CHECK(robot_seen(robot_with_rear_towards(tail, camera, side * off), true, all_round).tail.visible);
      CHECK(tail_led_visible_from(robot_with_rear_towards(tail, camera, side * off), geometry, camera, all_round));
    }
    // 135°: all but a 90° cone ahead of the robot.
    VisionConfig wide = noise_free();
    wide.tail_led_visible_half_angle = degrees(135.0);
    CHECK(robot_seen(robot_with_rear_towards(tail, camera, side * 134.0), true, wide).tail.visible);
    CHECK_FALSE(robot_seen(robot_with_rear_towards(tail, camera, side * 136.0), true, wide).tail.visible);
  }
  // The rule hides only the LED: a robot facing the camera at 0.5 m shows its face with the LED hidden.
  const Vec2 face = seen_at(observer, 10.0, 0.5);
  const Percept facing = robot_seen(robot_with_face_at(face, camera, 0.0), true);
  CHECK(facing.face.visible);
  CHECK_FALSE(facing.tail.visible);
  CHECK(robot_seen(robot_with_face_at(face, camera, 0.0), true, tail_all_round(noise_free())).tail.visible);
}

TEST_CASE("a robot never sees its own face or tail LED") {
  const std::array<Pose, 1> robots{observer};
  const std::array<std::uint8_t, 1> leds{1};
  const Percept p = see(robots, leds, std::span<const Vec2>{});
  CHECK_FALSE(p.face.visible);
  CHECK_FALSE(p.tail.visible);
  CHECK_FALSE(p.battery.visible);
  // Even with a body whose own points would be in view (a tail LED 0.22 m ahead of the camera, a face seen
  // from any side) nothing of its own is reported.
  RobotGeometry odd;
  odd.tail_led = {0.30, 0.0};
  VisionConfig all_round = noise_free();
  all_round.face_visible_half_angle = std::numbers::pi;
  embevo::Rng rng(1);
  const Percept q = perceive(0, std::span<const Pose>(robots), std::span<const std::uint8_t>(leds),
                             std::span<const Vec2>{}, odd, all_round, rng);
  CHECK_FALSE(q.face.visible);
  CHECK_FALSE(q.tail.visible);
  // The same body seen by another robot: both visible (the check above is not vacuous).
  const std::array<Pose, 2> pair{observer, Pose{seen_at(observer, 0.0, 0.5), 0.0}};
  const std::array<std::uint8_t, 2> both_on{1, 1};
  const Percept r = perceive(0, std::span<const Pose>(pair), std::span<const std::uint8_t>(both_on),
                             std::span<const Vec2>{}, odd, all_round, rng);
  CHECK(r.face.visible);
  CHECK(r.tail.visible);
}

TEST_CASE("the closest visible target of each kind is reported, chosen independently") {
  const std::array<Vec2, 5> batteries{
      seen_at(observer, 0.0, 0.9),     // visible, 0.9 m
      seen_at(observer, -20.0, 0.8),   // visible, 0.8 m: the closest visible
      seen_at(observer, 180.0, 0.3),   // closer, but behind
      seen_at(observer, 65.0, 0.6),    // closer, but past the 65° range 1.2 - 20/30 = 0.533 m
      seen_at(observer, 80.0, 0.1),    // closest, outside the field of view
  };
  const std::array<Pose, 1> alone{observer};
  const std::array<std::uint8_t, 1> led{1};
  const Sighting b = see(alone, led, batteries).battery;
  REQUIRE(b.visible);
  CHECK(b.angle == Approx(degrees(-20.0)));
  CHECK(b.distance == Approx(0.8));

  // Robot 1 shows its face at 0.6 m and its tail LED at 0.6 + 0.21 = 0.81 m; robot 2 shows its tail LED only,
  // at 0.7 m; robot 3's LED is off. Closest face: robot 1's; closest tail LED: robot 2's.
  const Vec2 camera = observer.to_world(geometry.camera);
  const std::array<Pose, 4> robots{observer, robot_with_face_at(seen_at(observer, 30.0, 0.6), camera, 0.0),
                                   robot_with_tail_at(seen_at(observer, -30.0, 0.7), -degrees(30.0)),
                                   robot_with_tail_at(seen_at(observer, 5.0, 0.3), degrees(5.0))};
  const std::array<std::uint8_t, 4> leds{1, 1, 1, 0};
  const Percept p = see(robots, leds, std::span<const Vec2>{});
  REQUIRE(p.face.visible);
  CHECK(p.face.angle == Approx(degrees(30.0)));
  CHECK(p.face.distance == Approx(0.6));
  REQUIRE(p.tail.visible);
  CHECK(p.tail.angle == Approx(degrees(-30.0)));
  CHECK(p.tail.distance == Approx(0.7));
}

TEST_CASE("no occlusion: a battery behind another robot is still seen") {
  const Vec2 battery = seen_at(observer, 0.0, 1.0);
  const std::array<Pose, 2> robots{observer, Pose{seen_at(observer, 0.0, 0.5), 0.0}};  // right in the line
  const std::array<std::uint8_t, 2> leds{1, 1};
  const std::array<Vec2, 1> batteries{battery};
  const Sighting b = see(robots, leds, batteries).battery;
  REQUIRE(b.visible);
  CHECK(b.distance == Approx(1.0));
}

TEST_CASE("occlusion: a robot body between the camera and a target hides it; its own body does not") {
  VisionConfig c = tail_all_round(noise_free());  // a face and a tail LED in view together
  c.occlusion = true;
  const std::array<std::uint8_t, 3> leds{1, 1, 1};
  SECTION("a battery behind a robot, and one under a robot, are hidden; one beside it is seen") {
    const std::array<Pose, 2> robots{observer, Pose{seen_at(observer, 0.0, 0.5), 0.0}};
    const std::array<Vec2, 1> behind{seen_at(observer, 0.0, 1.0)};
    CHECK_FALSE(see(robots, std::span(leds).first(2), behind, c).battery.visible);
    const std::array<Vec2, 1> under{seen_at(observer, 0.0, 0.55)};  // 5 cm from the blocker's centre
    CHECK_FALSE(see(robots, std::span(leds).first(2), under, c).battery.visible);
    // At 20° the line passes 1.0 sin 20° ... the blocker's centre is 0.5 m ahead: its distance to the line
    // of sight at 20° is 0.5 sin 20° = 0.171 m > r = 0.11, so the pack is seen.
    const std::array<Vec2, 1> beside{seen_at(observer, 20.0, 1.0)};
    CHECK(see(robots, std::span(leds).first(2), beside, c).battery.visible);
    // Without occlusion the hidden ones are seen.
    CHECK(see(robots, std::span(leds).first(2), behind).battery.visible);
  }
  SECTION("a robot's own body never hides its tail LED or its face; a third robot in between does") {
    // Robot 1 faces the observer from 0.6 m: its face and (over its own body) its tail LED are seen.
    const Vec2 face = seen_at(observer, 0.0, 0.6);
    const Pose other = robot_with_face_at(face, observer.to_world(geometry.camera), 0.0);
    const std::array<Pose, 2> two{observer, other};
    const Percept p = see(two, std::span(leds).first(2), std::span<const Vec2>{}, c);
    CHECK(p.face.visible);
    CHECK(p.tail.visible);
    // A third robot halfway hides both.
    const std::array<Pose, 3> three{observer, other, Pose{seen_at(observer, 0.0, 0.3), 1.0}};
    const Percept q = see(three, leds, std::span<const Vec2>{}, c);
    CHECK_FALSE((q.tail.visible && q.tail.distance > 0.5));  // robot 1's LED is hidden (robot 2's own may show)
    CHECK_FALSE((q.face.visible && q.face.distance > 0.5));
  }
}

TEST_CASE("geometric falloff: R (edge / R)^t between 45° and 75°") {
  VisionConfig c;
  c.falloff = RangeFalloff::geometric;
  CHECK(detection_range(degrees(45.0), 1.2, c) == Approx(1.2));
  CHECK(detection_range(degrees(60.0), 1.2, c) == Approx(std::sqrt(1.2 * 0.2)));  // t = 1/2: 0.4899 m
  CHECK(detection_range(degrees(75.0), 1.2, c) == Approx(0.2));
  CHECK(detection_range(degrees(52.5), 0.8, c) == Approx(0.8 * std::pow(0.25, 0.25)));
  CHECK(detection_range(degrees(75.1), 1.2, c) == 0.0);
  // The camera follows it: a battery at 60° and 0.6 m is seen with the linear falloff (0.7 m), not here.
  CHECK(battery_seen(seen_at(observer, 60.0, 0.6)).visible);
  VisionConfig g = noise_free();
  g.falloff = RangeFalloff::geometric;
  CHECK_FALSE(battery_seen(seen_at(observer, 60.0, 0.6), g).visible);
  CHECK(battery_seen(seen_at(observer, 60.0, 0.45), g).visible);
}

TEST_CASE("rotated observers: the frame follows the heading") {
  const VisionConfig c = noise_free();
  for (const double heading : {0.7, -2.4, 3.1}) {
    CAPTURE(heading);
    const Pose o{{1.2, 1.3}, heading};
    const Sighting s = look_at(o, geometry, seen_at(o, 33.0, 0.4), 1.2, c);
    REQUIRE(s.visible);
    CHECK(s.angle == Approx(degrees(33.0)));
    CHECK(s.distance == Approx(0.4));
    CHECK_FALSE(look_at(o, geometry, seen_at(o, 60.0, 0.71), 1.2, c).visible);
  }
}

TEST_CASE("noise: zero mean, sd 1° on angles and 2 cm on distances, independent (fixed seed)") {
  const VisionConfig c = tail_all_round();  // the paper's noise; the face and the tail LED in view together
  const Vec2 camera = observer.to_world(geometry.camera);
  const std::array<Pose, 2> robots{observer, robot_with_face_at(seen_at(observer, -15.0, 0.6), camera, 0.0)};
  const std::array<std::uint8_t, 2> leds{1, 1};  // robot 1's tail LED at 0.81 m, -15° seen from the face side
  const std::array<Vec2, 1> batteries{seen_at(observer, 20.0, 0.5)};
  // True values of the tail: 0.21 m behind the face along the line of sight.
  const double tail_distance = 0.6 + 0.11 + 0.10;

  embevo::Rng rng(20240611);
  const int n = 20000;
  struct Moments {
    double sum = 0.0, sum_sq = 0.0;
    void add(double v) { sum += v; sum_sq += v * v; }
    [[nodiscard]] double mean(int count) const { return sum / count; }
    [[nodiscard]] double sd(int count) const { return std::sqrt(sum_sq / count - mean(count) * mean(count)); }
  };
  Moments battery_angle, battery_distance, face_angle, face_distance, tail_angle, tail_distance_m;
  double cross = 0.0;
  for (int i = 0; i < n; ++i) {
    const Percept p = perceive(0, std::span<const Pose>(robots), std::span<const std::uint8_t>(leds),
                               std::span<const Vec2>(batteries), geometry, c, rng);
    REQUIRE(p.battery.visible);
    REQUIRE(p.face.visible);
    REQUIRE(p.tail.visible);
    battery_angle.add(p.battery.angle - degrees(20.0));
    battery_distance.add(p.battery.distance - 0.5);
    face_angle.add(p.face.angle - degrees(-15.0));
    face_distance.add(p.face.distance - 0.6);
    tail_angle.add(p.tail.angle - degrees(-15.0));
    tail_distance_m.add(p.tail.distance - tail_distance);
    cross += (p.battery.angle - degrees(20.0)) / degrees(1.0) * (p.battery.distance - 0.5) / 0.02;
  }
  // Means: within 4 standard errors, sd / sqrt(n) = sd / 141.4. SDs: within 3 % (the sample sd's standard
  // error is sd / sqrt(2n) = 0.5 %). Correlation: within 4 / sqrt(n) = 0.028.
  const double angle_sd = degrees(1.0);
  const double angle_tolerance = 4.0 * angle_sd / std::sqrt(n);
  const double distance_tolerance = 4.0 * 0.02 / std::sqrt(n);
  for (const Moments* m : {&battery_angle, &face_angle, &tail_angle}) {
    CHECK(m->mean(n) == Approx(0.0).margin(angle_tolerance));
    CHECK(m->sd(n) == Approx(angle_sd).epsilon(0.03));
  }
  for (const Moments* m : {&battery_distance, &face_distance, &tail_distance_m}) {
    CHECK(m->mean(n) == Approx(0.0).margin(distance_tolerance));
    CHECK(m->sd(n) == Approx(0.02).epsilon(0.03));
  }
  CHECK(cross / n == Approx(0.0).margin(4.0 / std::sqrt(n)));
}

TEST_CASE("noise: one polar pair per visible sighting, in the order battery, tail, face") {
  VisionConfig c = tail_all_round();  // the face and the tail LED in view together
  c.angle_noise_sd = degrees(2.0);
  c.distance_noise_sd = 0.05;
  const Vec2 camera = observer.to_world(geometry.camera);
  // Robot 1 faces the camera from 0.4 m at 25°; its tail LED is 0.21 m behind the face: 0.61 m at 25°.
  const std::array<Pose, 2> robots{observer, robot_with_face_at(seen_at(observer, 25.0, 0.4), camera, 0.0)};
  const std::array<Vec2, 1> batteries{seen_at(observer, -10.0, 0.7)};
  const auto run = [&](bool led_on, embevo::Rng& rng) {
    const std::array<std::uint8_t, 2> leds{1, static_cast<std::uint8_t>(led_on ? 1 : 0)};
    return perceive(0, std::span<const Pose>(robots), std::span<const std::uint8_t>(leds),
                    std::span<const Vec2>(batteries), geometry, c, rng);
  };
  SECTION("all three visible: battery, then tail, then face") {
    embevo::Rng rng(99);
    embevo::Rng expected_rng = rng;
    const Percept p = run(true, rng);
    const std::array<double, 2> first = polar_pair(expected_rng);
    const std::array<double, 2> second = polar_pair(expected_rng);
    const std::array<double, 2> third = polar_pair(expected_rng);
    CHECK(p.battery.angle == Approx(degrees(-10.0) + degrees(2.0) * first[0]));
    CHECK(p.battery.distance == Approx(0.7 + 0.05 * first[1]));
    CHECK(p.tail.angle == Approx(degrees(25.0) + degrees(2.0) * second[0]));
    CHECK(p.tail.distance == Approx(0.61 + 0.05 * second[1]));
    CHECK(p.face.angle == Approx(degrees(25.0) + degrees(2.0) * third[0]));
    CHECK(p.face.distance == Approx(0.4 + 0.05 * third[1]));
    CHECK(rng == expected_rng);  // nothing else drawn
  }
  SECTION("tail LED off: no draw for the tail") {
    embevo::Rng rng(99);
    embevo::Rng expected_rng = rng;
    const Percept p = run(false, rng);
    const std::array<double, 2> first = polar_pair(expected_rng);
    const std::array<double, 2> second = polar_pair(expected_rng);
    CHECK(p.battery.angle == Approx(degrees(-10.0) + degrees(2.0) * first[0]));
    CHECK(p.battery.distance == Approx(0.7 + 0.05 * first[1]));
    CHECK_FALSE(p.tail.visible);
    CHECK(p.tail.angle == 0.0);
    CHECK(p.face.angle == Approx(degrees(25.0) + degrees(2.0) * second[0]));
    CHECK(p.face.distance == Approx(0.4 + 0.05 * second[1]));
    CHECK(rng == expected_rng);
  }
}

TEST_CASE("standard_normal_pair: two independent standard normals (fixed seed)") {
  embevo::Rng rng(31337);
  const int n = 100000;
  double s1 = 0, s2 = 0, q1 = 0, q2 = 0, cross = 0;
  for (int i = 0; i < n; ++i) {
    const auto [a, b] = detail::standard_normal_pair(rng);
    s1 += a;
    s2 += b;
    q1 += a * a;
    q2 += b * b;
    cross += a * b;
  }
  // Standard errors: mean 1/sqrt(n) = 0.0032, variance sqrt(2/n) = 0.0045, product 0.0032; 4 of each.
  CHECK(s1 / n == Approx(0.0).margin(0.013));
  CHECK(s2 / n == Approx(0.0).margin(0.013));
  CHECK(q1 / n == Approx(1.0).margin(0.018));
  CHECK(q2 / n == Approx(1.0).margin(0.018));
  CHECK(cross / n == Approx(0.0).margin(0.013));
}

TEST_CASE("Vision: validated configuration; its perceive equals the free function's for poses and bodies") {
  const VisionConfig c;
  const Vision vision(c);
  const Vec2 camera = observer.to_world(geometry.camera);
  const std::array<Pose, 3> robots{observer, robot_with_face_at(seen_at(observer, 40.0, 0.5), camera, 10.0),
                                   robot_with_rear_towards(seen_at(observer, -50.0, 0.6), camera, 10.0)};
  const std::array<std::uint8_t, 3> leds{1, 1, 1};
  const std::array<Vec2, 3> batteries{seen_at(observer, 3.0, 1.1), seen_at(observer, -70.0, 0.3), Vec2{2.4, 0.1}};
  std::array<BodyPoints, 3> bodies{};
  for (std::size_t r = 0; r < robots.size(); ++r) bodies[r] = body_points(robots[r], geometry);
  embevo::Rng a(5), b(5), d(5);
  const Percept free_p = perceive(0, std::span<const Pose>(robots), std::span<const std::uint8_t>(leds),
                                  std::span<const Vec2>(batteries), geometry, c, a);
  const Percept pose_p = vision.perceive(0, std::span<const Pose>(robots), std::span<const std::uint8_t>(leds),
                                         std::span<const Vec2>(batteries), geometry, b);
  const Percept body_p = vision.perceive(0, std::span<const BodyPoints>(bodies), std::span<const std::uint8_t>(leds),
                                         std::span<const Vec2>(batteries), geometry, d);
  for (const Percept* p : {&pose_p, &body_p}) {
    CHECK(p->battery.visible == free_p.battery.visible);
    CHECK(p->battery.angle == free_p.battery.angle);
    CHECK(p->battery.distance == free_p.battery.distance);
    CHECK(p->tail.visible == free_p.tail.visible);
    CHECK(p->tail.angle == free_p.tail.angle);
    CHECK(p->face.visible == free_p.face.visible);
    CHECK(p->face.distance == free_p.face.distance);
  }
  // The scene's own truth: the 0.3 m battery at -70° (range 0.367 m) is the closest; the face and tail LED are
  // visible.
  CHECK(free_p.battery.visible);
  CHECK(free_p.battery.distance == Approx(0.3).margin(0.1));
  CHECK(free_p.face.visible);
  CHECK(free_p.tail.visible);
}

TEST_CASE("body_points: world positions of the camera, face and tail LED") {
  const BodyPoints b = body_points(Pose{{1.0, 2.0}, std::numbers::pi / 2.0}, geometry);  // facing north
  CHECK(b.heading_direction.x == Approx(0.0).margin(1e-12));
  CHECK(b.heading_direction.y == Approx(1.0));
  CHECK(b.camera.x == Approx(1.0));
  CHECK(b.camera.y == Approx(2.08));
  CHECK(b.face.y == Approx(2.11));
  CHECK(b.tail_led.y == Approx(1.90));
}

TEST_CASE("invalid vision configurations are rejected, naming the parameter") {
  const auto message_of = [](const VisionConfig& c) {
    try {
      const Vision v(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(message_of(VisionConfig{}) == "accepted");
  VisionConfig c;
  c.full_range_half_angle = degrees(80.0);
  CHECK(message_of(c).find("full_range_half_angle") != std::string::npos);
  c = VisionConfig{};
  c.field_of_view_half_angle = 0.0;
  CHECK(message_of(c).find("field_of_view_half_angle") != std::string::npos);
  c = VisionConfig{};
  c.face_range = 0.1;  // below edge_range
  CHECK(message_of(c).find("face_range") != std::string::npos);
  c = VisionConfig{};
  c.edge_range = -1.0;
  CHECK(message_of(c).find("edge_range") != std::string::npos);
  c = VisionConfig{};
  c.angle_noise_sd = -0.1;
  CHECK(message_of(c).find("angle_noise_sd") != std::string::npos);
  c = VisionConfig{};
  c.distance_noise_sd = std::nan("");
  CHECK(message_of(c).find("distance_noise_sd") != std::string::npos);
  c = VisionConfig{};
  c.face_visible_half_angle = 4.0;
  CHECK(message_of(c).find("face_visible_half_angle") != std::string::npos);
  c = VisionConfig{};
  c.tail_led_visible_half_angle = -0.1;
  CHECK(message_of(c).find("tail_led_visible_half_angle") != std::string::npos);
  c.tail_led_visible_half_angle = 4.0;
  CHECK(message_of(c).find("tail_led_visible_half_angle") != std::string::npos);
  c = VisionConfig{};
  c.battery_range = std::numeric_limits<double>::infinity();
  CHECK(message_of(c).find("battery_range") != std::string::npos);
}

TEST_CASE("body_points from a given heading vector are the body points of the pose") {
  embevo::Rng rng(3);
  for (int k = 0; k < 100; ++k) {
    const survival::Pose p{{embevo::uniform_real(rng, 0.2, 2.3), embevo::uniform_real(rng, 0.2, 2.3)},
                           embevo::uniform_real(rng, -std::numbers::pi, std::numbers::pi)};
    const survival::RobotGeometry g{};
    const survival::BodyPoints direct = survival::body_points(p, g);
    const auto sc = embevo::DefaultMath::sincos(p.heading);  // the pose's own sine and cosine (docs/math.md)
    const survival::BodyPoints given = survival::body_points(p, {sc.cos, sc.sin}, g);
    for (const auto& [a, b] : {std::pair{direct.camera, given.camera}, std::pair{direct.face, given.face},
                               std::pair{direct.tail_led, given.tail_led},
                               std::pair{direct.heading_direction, given.heading_direction}}) {
      CHECK(a.x == b.x);
      CHECK(a.y == b.y);
    }
    // And the heading vector is (cos, sin) of the heading: the camera is 8 cm ahead of the centre.
    CHECK(direct.camera.x == Approx(p.position.x + 0.08 * std::cos(p.heading)).margin(1e-15));
    CHECK(direct.camera.y == Approx(p.position.y + 0.08 * std::sin(p.heading)).margin(1e-15));
  }
}
