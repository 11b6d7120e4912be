#include "survival/arena/perception.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

using namespace survival;

namespace {

Sighting seen(double angle_deg, double distance) { return {true, degrees(angle_deg), distance}; }
const Sighting unseen{};

}  // namespace

TEST_CASE("TargetMemory: seen at a negative angle, then 1, 2, 3 unseen steps -> state 0, the 4th -> state 2") {
  TargetMemory m;
  CHECK(m.memory_length() == 3);
  CHECK(m.special_state() == not_visible::not_seen);  // never seen
  m.update(seen(-10.0, 0.5));
  CHECK(m.steps_unseen() == 0);
  for (int k = 1; k <= 3; ++k) {
    m.update(unseen);
    CAPTURE(k);
    CHECK(m.steps_unseen() == k);
    CHECK(m.special_state() == not_visible::seen_at_negative_angle);
  }
  m.update(unseen);
  CHECK(m.special_state() == not_visible::not_seen);
  for (int k = 0; k < 100; ++k) m.update(unseen);  // saturates, stays lost
  CHECK(m.special_state() == not_visible::not_seen);
  CHECK(m.steps_unseen() == 4);
}

TEST_CASE("TargetMemory: seen at a positive angle, then 1, 2, 3 unseen steps -> state 1, the 4th -> state 2") {
  TargetMemory m;
  m.update(seen(10.0, 0.5));
  for (int k = 1; k <= 3; ++k) {
    m.update(unseen);
    CAPTURE(k);
    CHECK(m.special_state() == not_visible::seen_at_non_negative_angle);
  }
  m.update(unseen);
  CHECK(m.special_state() == not_visible::not_seen);
}

TEST_CASE("TargetMemory: the last sighting decides the side; exactly 0° counts as the non-negative side") {
  TargetMemory m;
  m.update(seen(-10.0, 0.5));
  m.update(seen(10.0, 0.5));
  m.update(unseen);
  CHECK(m.special_state() == 1);
  m.update(seen(-0.5, 0.5));
  m.update(unseen);
  CHECK(m.special_state() == 0);
  m.update(seen(0.0, 0.5));
  m.update(unseen);
  CHECK(m.special_state() == 1);
  // A new sighting restarts the count: 2 unseen, seen, 3 unseen -> still remembered.
  m.update(unseen);
  m.update(seen(-5.0, 0.5));
  for (int k = 0; k < 3; ++k) m.update(unseen);
  CHECK(m.special_state() == 0);
  m.reset();
  CHECK(m.special_state() == not_visible::not_seen);
}

TEST_CASE("TargetMemory: the memory length is a parameter") {
  TargetMemory one(1);
  one.update(seen(-20.0, 0.3));
  one.update(unseen);
  CHECK(one.special_state() == 0);
  one.update(unseen);
  CHECK(one.special_state() == 2);
  TargetMemory zero(0);
  zero.update(seen(20.0, 0.3));
  zero.update(unseen);
  CHECK(zero.special_state() == 2);
  CHECK_THROWS_AS(TargetMemory(-1), std::invalid_argument);
  try {
    TargetMemory bad(-1);
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("memory_length") != std::string::npos);
  }
}

TEST_CASE("normalization: (s + 75°)/150° and 1 - d/d_max, clamped to [0, 1]") {
  const EncoderConfig c;
  CHECK(normalized_angle(degrees(-75.0), c) == Approx(0.0).margin(1e-12));
  CHECK(normalized_angle(0.0, c) == Approx(0.5));
  CHECK(normalized_angle(degrees(15.0), c) == Approx(0.6));   // 90/150
  CHECK(normalized_angle(degrees(-30.0), c) == Approx(0.3));  // 45/150
  CHECK(normalized_angle(degrees(75.0), c) == Approx(1.0));
  CHECK(normalized_angle(degrees(76.0), c) == 1.0);    // noise past the field of view
  CHECK(normalized_angle(degrees(-76.0), c) == 0.0);
  CHECK(normalized_distance(0.6, 1.2) == Approx(0.5));
  CHECK(normalized_distance(0.2, 0.8) == Approx(0.75));
  CHECK(normalized_distance(-0.01, 1.2) == 1.0);      // noise below 0 m
  CHECK(normalized_distance(1.25, 1.2) == 0.0);       // noise past d_max
}

TEST_CASE("foraging_state: normalized (angle, distance) to the battery, else the memory's special state") {
  TargetMemory memory;
  const Sighting battery = seen(15.0, 0.6);
  memory.update(battery);
  const embevo::FeatureState<2> s = foraging_state(battery, memory);
  CHECK_FALSE(s.is_special());
  CHECK(s.selector == 0);
  CHECK(s.x[0] == Approx(0.6));  // (15 + 75) / 150
  CHECK(s.x[1] == Approx(0.5));  // 1 - 0.6 / 1.2
  memory.update(unseen);
  const embevo::FeatureState<2> just_lost = foraging_state(unseen, memory);
  CHECK(just_lost.special == not_visible::seen_at_non_negative_angle);
  for (int k = 0; k < 3; ++k) memory.update(unseen);
  CHECK(foraging_state(unseen, memory).special == not_visible::not_seen);
}

TEST_CASE("mating_state: the face first (selector 0, d_max 0.8), else the tail LED (selector 1, d_max 1.2)") {
  TargetMemory memory;
  const Sighting face = seen(-30.0, 0.4);
  const Sighting tail = seen(45.0, 0.3);

  const embevo::FeatureState<2> both = mating_state(face, tail, memory);
  CHECK(both.selector == mating_selector::face);
  CHECK_FALSE(both.is_special());
  CHECK(both.x[0] == Approx(0.3));  // (-30 + 75) / 150
  CHECK(both.x[1] == Approx(0.5));  // 1 - 0.4 / 0.8

  const embevo::FeatureState<2> tail_only = mating_state(unseen, tail, memory);
  CHECK(tail_only.selector == mating_selector::tail_led);
  CHECK(tail_only.x[0] == Approx(0.8));   // (45 + 75) / 150
  CHECK(tail_only.x[1] == Approx(0.75));  // 1 - 0.3 / 1.2

  memory.update(mating_target(face, tail));  // the face: at -30°
  memory.update(unseen);
  CHECK(mating_state(unseen, unseen, memory).special == not_visible::seen_at_negative_angle);
}

TEST_CASE("mating memory: updated by the face when visible, else by the tail LED") {
  PerceptionMemory memory;
  Percept p;
  p.face = seen(-20.0, 0.5);
  p.tail = seen(30.0, 0.9);
  p.battery = seen(40.0, 1.0);
  memory.update(p);
  CHECK(memory.robot.special_state() == 0);    // the face's side, not the tail LED's
  CHECK(memory.battery.special_state() == 1);
  p.face = unseen;
  memory.update(p);
  CHECK(memory.robot.special_state() == 1);    // now the tail LED's
  CHECK(&mating_target(p.face, p.tail) == &p.tail);
  memory.update(Percept{});
  memory.update(Percept{});
  memory.update(Percept{});
  CHECK(memory.robot.special_state() == 1);
  memory.update(Percept{});
  CHECK(memory.robot.special_state() == 2);
  CHECK(memory.battery.special_state() == 2);
  memory.reset();
  CHECK(memory.robot.steps_unseen() == 4);
}

TEST_CASE("MatingTargetRule::nearest: the nearer of the closest face and tail LED is the mating target") {
  const Sighting face{true, degrees(10.0), 0.7};
  const Sighting tail{true, degrees(-20.0), 0.3};
  TargetMemory memory;
  EncoderConfig nearest;
  nearest.mating_target = MatingTargetRule::nearest;
  // Face first (the default): the face, though farther.
  const auto s = mating_state(face, tail, memory);
  CHECK(s.selector == mating_selector::face);
  // Nearest: the tail LED, with its d_max of 1.2 m.
  const auto n = mating_state(face, tail, memory, nearest);
  CHECK(n.selector == mating_selector::tail_led);
  CHECK(n.x[0] == Approx((-20.0 + 75.0) / 150.0));
  CHECK(n.x[1] == Approx(1.0 - 0.3 / 1.2));
  CHECK(&mating_target(face, tail, MatingTargetRule::nearest) == &tail);
  // A tie goes to the face; so does a nearer face.
  const Sighting tie{true, 0.0, 0.7};
  CHECK(mating_state(face, tie, memory, nearest).selector == mating_selector::face);
  CHECK(mating_state(Sighting{true, 0.0, 0.2}, tail, memory, nearest).selector == mating_selector::face);
  // The robot memory follows the same target: the tail's negative side.
  PerceptionMemory m;
  m.update(Percept{{}, tail, face}, MatingTargetRule::nearest);
  m.update(Percept{}, MatingTargetRule::nearest);
  CHECK(m.robot.special_state() == not_visible::seen_at_negative_angle);
}

TEST_CASE("selector_beyond_range_not_visible: a target seen beyond its d_max reads -1 in x3..x5") {
  Percept p;
  p.battery = {true, 0.0, 1.25};  // past d_max = 1.2 (noise)
  p.face = {true, 0.0, 0.5};
  EncoderConfig c;
  CHECK(network_input(p, 250.0, 500.0, c)[2] == 0.0);  // clamped
  c.selector_beyond_range_not_visible = true;
  const auto x = network_input(p, 250.0, 500.0, c);
  CHECK(x[2] == -1.0);
  CHECK(x[3] == -1.0);  // not visible at all
  CHECK(x[4] == Approx(1.0 - 0.5 / 0.8));
}

TEST_CASE("selector_distance proportional: x3..x5 read d / d_max (near 0, far 1), -1 when not visible") {
  Percept p;
  p.battery = {true, 0.0, 0.3};  // 0.3 / 1.2 = 0.25
  p.face = {true, 0.0, 0.6};     // 0.6 / 0.8 = 0.75
  EncoderConfig c;
  c.selector_distance = SelectorDistance::proportional;
  const auto x = network_input(p, 250.0, 500.0, c);
  CHECK(x[0] == 1.0);
  CHECK(x[1] == 0.5);
  CHECK(x[2] == Approx(0.25));
  CHECK(x[3] == -1.0);  // the tail LED is not visible: -1 under either normalization
  CHECK(x[4] == Approx(0.75));
  // Noise past the range ends clamps to [0, 1] as before: a negative distance reads 0, one past d_max 1.
  p.battery = {true, 0.0, -0.01};
  p.face = {true, 0.0, 0.85};
  const auto clamped = network_input(p, 250.0, 500.0, c);
  CHECK(clamped[2] == 0.0);
  CHECK(clamped[4] == 1.0);
  // The module states keep 1 - d / d_max whatever the selector reads.
  const TargetMemory memory;
  CHECK(foraging_state(Sighting{true, 0.0, 0.3}, memory, c).x[1] == Approx(0.75));
}

TEST_CASE("network_input: x = (1, E/E_max, battery, tail LED, face distances), -1 when not visible") {
  Percept p;
  p.battery = seen(15.0, 0.6);
  p.face = seen(-30.0, 0.4);
  const NetworkInput x = network_input(p, 400.0, 500.0);
  CHECK(x(0) == 1.0);
  CHECK(x(1) == Approx(0.8));   // 400 / 500
  CHECK(x(2) == Approx(0.5));   // 1 - 0.6 / 1.2
  CHECK(x(3) == -1.0);          // no tail LED
  CHECK(x(4) == Approx(0.5));   // 1 - 0.4 / 0.8
  p.tail = seen(10.0, 0.9);
  p.battery = Sighting{};
  const NetworkInput y = network_input(p, 250.0, 500.0);
  CHECK(y(1) == Approx(0.5));
  CHECK(y(2) == -1.0);
  CHECK(y(3) == Approx(0.25));  // 1 - 0.9 / 1.2
}

TEST_CASE("end to end: a hand-placed scene through vision, memory and encoders") {
  const RobotGeometry geometry;
  VisionConfig exact;
  exact.angle_noise_sd = 0.0;
  exact.distance_noise_sd = 0.0;
  // Observer at (1, 1) facing +x: camera at (1.08, 1). A battery at 0.6 m, 15° left: (1.08 + 0.6 cos 15°,
  // 1 + 0.6 sin 15°) = (1.65956, 1.15529). Robot 1 at (1.70, 0.80) facing -x: face at (1.59, 0.80), i.e. 0.51 m
  // ahead and 0.20 m right of the camera: distance sqrt(0.51^2 + 0.2^2) = 0.54781, angle -atan(0.2/0.51) =
  // -21.41°; the face looks along -x, at the camera's side: visible. Its tail LED is off.
  const std::array<Pose, 2> robots{Pose{{1.0, 1.0}, 0.0}, Pose{{1.70, 0.80}, std::numbers::pi}};
  const std::array<std::uint8_t, 2> leds{1, 0};
  const std::array<Vec2, 1> batteries{Vec2{1.08 + 0.6 * std::cos(degrees(15.0)), 1.0 + 0.6 * std::sin(degrees(15.0))}};
  embevo::Rng rng(3);
  const Percept p = perceive(0, std::span<const Pose>(robots), std::span<const std::uint8_t>(leds),
                             std::span<const Vec2>(batteries), geometry, exact, rng);
  PerceptionMemory memory;
  memory.update(p);
  const embevo::FeatureState<2> forage = foraging_state(p.battery, memory.battery);
  CHECK(forage.x[0] == Approx(0.6));
  CHECK(forage.x[1] == Approx(0.5));
  const embevo::FeatureState<2> mate = mating_state(p.face, p.tail, memory.robot);
  CHECK(mate.selector == mating_selector::face);
  const double face_angle = -std::atan(0.2 / 0.51);
  const double face_distance = std::sqrt(0.51 * 0.51 + 0.2 * 0.2);
  CHECK(mate.x[0] == Approx((face_angle + degrees(75.0)) / degrees(150.0)));  // 0.35727
  CHECK(mate.x[1] == Approx(1.0 - face_distance / 0.8));                      // 0.31524
  const NetworkInput x = network_input(p, 500.0, 500.0);
  CHECK(x(1) == 1.0);
  CHECK(x(2) == Approx(0.5));
  CHECK(x(3) == -1.0);
  CHECK(x(4) == Approx(0.31524).epsilon(1e-4));
}

TEST_CASE("invalid encoder configurations are rejected, naming the parameter") {
  validate(EncoderConfig{});
  EncoderConfig c;
  c.face_distance_max = 0.0;
  try {
    validate(c);
    FAIL("accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("face_distance_max") != std::string::npos);
  }
  c = EncoderConfig{};
  c.angle_half_range = -1.0;
  CHECK_THROWS_WITH(validate(c), Catch::Matchers::Contains("angle_half_range"));
}
