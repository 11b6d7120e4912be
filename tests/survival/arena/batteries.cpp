#include "survival/arena/batteries.hpp"

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

using survival::ArenaConfig;
using survival::BatteryConfig;
using survival::BatteryField;
using survival::Pose;
using survival::RobotGeometry;
using survival::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;
const RobotGeometry kGeometry{};  // body radius 0.11 m, jaw at (0.11, 0) in the robot frame
const ArenaConfig kArena{};       // 2.5 m x 2.5 m
// The hand-worked scenes below use a 0.05 m capture distance (a pack touching the jaw point); the default
// (0.11 m, pack radius + half the jaw's width) is checked separately.
const BatteryConfig kTestConfig{.capture_distance = 0.05};

double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }

// The jaw point computed here from the heading, independently of Pose::to_world: centre + 0.11 (cos, sin).
Vec2 jaw_of(const Pose& p) { return p.position + Vec2{std::cos(p.heading), std::sin(p.heading)} * 0.11; }

// Checks the documented meaning of "free" for pack k: centre >= 0.04 m from every wall, >= 0.11 + 0.04 m from
// every robot centre, > 0.05 m from every jaw, >= 2 * 0.04 m from every other pack.
void require_free(const BatteryField& field, int k, std::span<const Pose> robots, const ArenaConfig& arena) {
  const Vec2 p = field.position(k);
  REQUIRE(p.x >= 0.04);
  REQUIRE(p.x <= arena.width - 0.04);
  REQUIRE(p.y >= 0.04);
  REQUIRE(p.y <= arena.height - 0.04);
  for (const Pose& r : robots) {
    REQUIRE(distance(p, r.position) >= 0.15);
    REQUIRE(distance(p, jaw_of(r)) > 0.05);
  }
  for (int j = 0; j < field.count(); ++j)
    if (j != k) REQUIRE(distance(p, field.position(j)) >= 0.08);
}

// Puts every pack far from the test's robots (in a row along y = 2.3), so only the packs a test sets matter.
void park_all(BatteryField& field) {
  for (int k = 0; k < field.count(); ++k) field.set_position(k, {0.2 + 0.25 * k, 2.3});
}

}  // namespace

TEST_CASE("the defaults are the paper's eight packs") {
  const BatteryField field;
  CHECK(field.count() == 8);  // Section 3.2
  CHECK(field.config().capture_distance == 0.11);  // docs/MODEL.md: pack radius + 7 cm of half jaw width
  CHECK(field.positions().size() == 8);
}

TEST_CASE("place_all gives every pack a free position") {
  SECTION("2.5 m arena, 4 robots, 8 packs, many seeds") {
    for (std::uint64_t seed = 0; seed < 300; ++seed) {
      embevo::Rng rng(seed);
      std::array<Pose, 4> robots{};
      for (std::size_t i = 0; i < robots.size(); ++i)
        robots[i] = survival::random_free_pose(std::span<const Pose>(robots.data(), i), kGeometry, kArena, rng);
      BatteryField field(kTestConfig);
      field.place_all(robots, kGeometry, kArena, rng);
      for (int k = 0; k < field.count(); ++k) require_free(field, k, robots, kArena);
    }
  }
  SECTION("Section 5's 1.25 m x 1.75 m arena, 2 robots, 6 packs") {
    ArenaConfig small;
    small.width = 1.25;
    small.height = 1.75;
    BatteryConfig six;
    six.count = 6;
    for (std::uint64_t seed = 0; seed < 300; ++seed) {
      embevo::Rng rng(seed);
      std::array<Pose, 2> robots{};
      for (std::size_t i = 0; i < robots.size(); ++i)
        robots[i] = survival::random_free_pose(std::span<const Pose>(robots.data(), i), kGeometry, small, rng);
      BatteryField field(six);
      field.place_all(robots, kGeometry, small, rng);
      for (int k = 0; k < field.count(); ++k) require_free(field, k, robots, small);
    }
  }
  SECTION("a placement is reproducible from its seed") {
    embevo::Rng a(17);
    embevo::Rng b(17);
    BatteryField fa;
    BatteryField fb;
    fa.place_all({}, kGeometry, kArena, a);
    fb.place_all({}, kGeometry, kArena, b);
    for (int k = 0; k < fa.count(); ++k) {
      CHECK(fa.position(k).x == fb.position(k).x);
      CHECK(fa.position(k).y == fb.position(k).y);
    }
  }
}

TEST_CASE("a pack's new position is uniform over the arena inside the margin") {
  // One pack, no robots: uniform on [0.04, 2.46]^2, mean 1.25, sd 2.42 / sqrt(12) = 0.6986; over n = 20000
  // relocations the mean's sd is 0.00494. Allow 4 sd.
  BatteryConfig one;
  one.count = 1;
  BatteryField field(one);
  embevo::Rng rng(3);
  const int n = 20000;
  double sx = 0;
  double sy = 0;
  for (int i = 0; i < n; ++i) {
    field.relocate(0, {}, kGeometry, kArena, rng);
    sx += field.position(0).x;
    sy += field.position(0).y;
  }
  CHECK(sx / n == Approx(1.25).margin(4 * 0.00494));
  CHECK(sy / n == Approx(1.25).margin(4 * 0.00494));
}

TEST_CASE("a capture needs the magnet on and the pack at the jaw") {
  embevo::Rng rng(8);
  BatteryField field(kTestConfig);
  park_all(field);
  // Robot at (1, 1) facing +x: jaw at (1.11, 1). Pack 0 at (1.15, 1), 0.04 m from the jaw.
  const std::array<Pose, 1> robots{Pose{{1.0, 1.0}, 0.0}};
  const std::array<int, 1> order{0};
  std::array<int, 1> captures{-1};
  field.set_position(0, {1.15, 1.0});

  std::array<std::uint8_t, 1> magnet{0};
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 0);
  CHECK(captures[0] == 0);
  CHECK(field.position(0).x == 1.15);  // not moved

  magnet[0] = 1;
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
  CHECK(captures[0] == 1);
  CHECK(distance(field.position(0), {1.15, 1.0}) > 0.0);  // relocated at once...
  require_free(field, 0, robots, kArena);                  // ...to a free position
  for (int k = 1; k < field.count(); ++k) CHECK(field.position(k).y == 2.3);  // the others stay
  CHECK(field.count() == 8);

  // A pack 0.049 m from the robot's centre but behind it is 0.159 m from the jaw: no capture.
  field.set_position(0, {0.951, 1.0});
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 0);
  CHECK(captures[0] == 0);
}

TEST_CASE("the capture distance is measured from the jaw: just inside captures, just outside does not") {
  embevo::Rng rng(9);
  BatteryField field(kTestConfig);
  park_all(field);
  // Robot at (1, 1) facing +y: jaw at (1, 1.11). A 3-4-5 offset (0.03, 0.04) from the jaw has length 0.05.
  const std::array<Pose, 1> robots{Pose{{1.0, 1.0}, kPi / 2}};
  const std::array<std::uint8_t, 1> magnet{1};
  const std::array<int, 1> order{0};
  std::array<int, 1> captures{};
  const Vec2 jaw{1.0, 1.11};
  field.set_position(0, jaw + Vec2{0.03, 0.04} * (1.0 + 1e-6));  // 0.05000005 m: outside
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 0);
  CHECK(captures[0] == 0);
  field.set_position(0, jaw + Vec2{0.03, 0.04} * (1.0 - 1e-6));  // 0.04999995 m: inside
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
  CHECK(captures[0] == 1);
}

TEST_CASE("capture_half_angle: the pack must also lie within the window around the heading, seen from the centre") {
  embevo::Rng rng(19);
  BatteryConfig c;  // capture distance 0.11 m (the default) from the jaw at (1.11, 1)
  c.capture_half_angle = kPi / 6;  // 30 degrees
  BatteryField field(c);
  park_all(field);
  const std::array<Pose, 1> robots{Pose{{1.0, 1.0}, 0.0}};
  const std::array<std::uint8_t, 1> magnet{1};
  const std::array<int, 1> order{0};
  std::array<int, 1> captures{};
  // (1.11, 1.07): 0.07 m from the jaw, at atan(0.07 / 0.11) = 32.5 degrees from the heading: outside.
  field.set_position(0, {1.11, 1.07});
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 0);
  // (1.14, 1.07): 0.076 m from the jaw, at atan(0.07 / 0.14) = 26.6 degrees: inside.
  field.set_position(0, {1.14, 1.07});
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
  // Without a window (pi, the default) the first position is captured.
  BatteryField open(BatteryConfig{});
  park_all(open);
  open.set_position(0, {1.11, 1.07});
  CHECK(open.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
}

TEST_CASE("relocation_clearance keeps new packs at least that far from every robot's centre") {
  embevo::Rng rng(20);
  BatteryConfig c;
  c.relocation_clearance = 0.4;
  BatteryField field(c);
  const std::array<Pose, 4> robots{Pose{{0.5, 0.5}, 0.0}, Pose{{2.0, 0.5}, 1.0}, Pose{{0.5, 2.0}, 2.0},
                                   Pose{{1.25, 1.25}, 3.0}};
  field.place_all(robots, kGeometry, kArena, rng);
  double closest = 10.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int k = trial % field.count();
    field.relocate(k, robots, kGeometry, kArena, rng);
    for (const Pose& r : robots) closest = std::min(closest, distance(field.position(k), r.position));
  }
  CHECK(closest >= 0.4);
  CHECK(closest < 0.41);  // the rule binds: packs do come close to the limit
  c.relocation_clearance = -0.1;
  CHECK_THROWS_WITH(BatteryField(c), Catch::Contains("relocation_clearance"));
  c = BatteryConfig{};
  c.capture_half_angle = 0.0;
  CHECK_THROWS_WITH(BatteryField(c), Catch::Contains("capture_half_angle"));
}

TEST_CASE("of several packs at the jaw the closest is captured, one per robot per step") {
  embevo::Rng rng(10);
  BatteryField field(kTestConfig);
  park_all(field);
  const std::array<Pose, 1> robots{Pose{{1.0, 1.0}, 0.0}};  // jaw at (1.11, 1)
  const std::array<std::uint8_t, 1> magnet{1};
  const std::array<int, 1> order{0};
  std::array<int, 1> captures{};
  field.set_position(2, {1.14, 1.0});   // 0.03 m from the jaw
  field.set_position(5, {1.11, 1.02});  // 0.02 m from the jaw: the closer one
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
  CHECK(captures[0] == 1);
  CHECK(field.position(2).x == 1.14);  // still there
  CHECK(distance(field.position(5), {1.11, 1.02}) > 0.0);
  require_free(field, 5, robots, kArena);
  // The next step takes the other one.
  CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
  require_free(field, 2, robots, kArena);
}

TEST_CASE("one pack reached by two jaws in the same step goes to the robot first in the order") {
  // Robot 0 at (1, 1) facing +x (jaw (1.11, 1)); robot 1 at (1.26, 1) facing -x (jaw (1.15, 1)); 0.26 m apart.
  // The pack at (1.13, 1) is 0.02 m from both jaws. After the capture it relocates to a free position, which is
  // never within 0.05 m of a jaw, so the second robot finds nothing.
  const std::array<Pose, 2> robots{Pose{{1.0, 1.0}, 0.0}, Pose{{1.26, 1.0}, kPi}};
  const std::array<std::uint8_t, 2> magnet{1, 1};
  for (const auto& order : {std::array<int, 2>{0, 1}, std::array<int, 2>{1, 0}}) {
    embevo::Rng rng(11);
    BatteryField field(kTestConfig);
    park_all(field);
    field.set_position(4, {1.13, 1.0});
    std::array<int, 2> captures{};
    CHECK(field.capture(robots, magnet, captures, order, kGeometry, kArena, rng) == 1);
    CHECK(captures[static_cast<std::size_t>(order[0])] == 1);
    CHECK(captures[static_cast<std::size_t>(order[1])] == 0);
    require_free(field, 4, robots, kArena);
  }
}

TEST_CASE("over a long run the count stays constant and packs never overlap or leave the margin") {
  // 4 robots with random wheel commands and random magnets in the 2.5 m arena; captures relocate packs.
  embevo::Rng rng(2011);
  std::array<Pose, 4> robots{};
  for (std::size_t i = 0; i < robots.size(); ++i)
    robots[i] = survival::random_free_pose(std::span<const Pose>(robots.data(), i), kGeometry, kArena, rng);
  BatteryField field(kTestConfig);
  field.place_all(robots, kGeometry, kArena, rng);
  const std::array<survival::WheelCommand, 5> foraging{{{167, -167}, {250, 167}, {250, 250}, {167, 250}, {-167, 167}}};
  std::array<int, 4> order{0, 1, 2, 3};
  std::array<survival::WheelCommand, 4> commands{};
  std::array<std::uint8_t, 4> magnet{};
  std::array<int, 4> captures{};
  int total = 0;
  for (int step = 0; step < 20000; ++step) {
    for (auto& c : commands) c = foraging[embevo::uniform_below(rng, foraging.size())];
    for (auto& m : magnet) m = embevo::bernoulli(rng, 0.5) ? 1 : 0;
    embevo::shuffle(order.begin(), order.end(), rng);
    survival::move_robots(robots, commands, order, kGeometry, kArena);
    const auto before = field.positions();
    std::array<Vec2, 8> old{};
    std::copy(before.begin(), before.end(), old.begin());
    const int n = field.capture(robots, magnet, captures, order, kGeometry, kArena, rng);
    int moved = 0;
    int sum = 0;
    for (std::size_t r = 0; r < robots.size(); ++r) {
      REQUIRE((captures[r] == 0 || captures[r] == 1));
      if (captures[r] == 1) REQUIRE(magnet[r] == 1);
      sum += captures[r];
    }
    for (int k = 0; k < field.count(); ++k) {
      if (field.position(k).x != old[static_cast<std::size_t>(k)].x) {
        ++moved;
        require_free(field, k, robots, kArena);  // a relocated pack: free of robots, jaws and packs
      }
      const Vec2 p = field.position(k);
      REQUIRE(p.x >= 0.04);
      REQUIRE(p.x <= 2.46);
      REQUIRE(p.y >= 0.04);
      REQUIRE(p.y <= 2.46);
      for (int j = k + 1; j < field.count(); ++j) REQUIRE(distance(p, field.position(j)) >= 0.08);
    }
    REQUIRE(sum == n);
    REQUIRE(moved == n);
    REQUIRE(field.count() == 8);
    total += n;
  }
  INFO("captures in 20000 steps: " << total);
  CHECK(total > 100);
}

TEST_CASE("invalid battery parameters are rejected with a named error") {
  const auto rejects = [](BatteryConfig config, const char* name) {
    try {
      BatteryField field(config);
      FAIL("accepted an invalid " << name);
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains(name));
    }
  };
  BatteryConfig c;
  c.count = -1;
  rejects(c, "count");
  c = {};
  c.count = survival::kMaxBatteries + 1;
  rejects(c, "count");
  c = {};
  c.radius = 0.0;
  rejects(c, "radius");
  c = {};
  c.capture_distance = -0.05;
  rejects(c, "capture_distance");
  c = {};
  c.wall_margin = std::nan("");
  rejects(c, "wall_margin");
  c = {};
  c.max_placement_tries = 0;
  rejects(c, "max_placement_tries");

  embevo::Rng rng(1);
  c = {};
  c.wall_margin = 1.3;  // more than half of 2.5 m
  BatteryField wide(c);
  CHECK_THROWS_AS(wide.place_all({}, kGeometry, kArena, rng), std::invalid_argument);
  // 32 packs of radius 0.35 m cannot be kept 0.7 m apart with centres in [0.04, 2.46]^2: their disjoint discs
  // (0.385 m^2 each) would lie in the 3.12 m square around it (9.73 m^2), room for at most 25.
  c = {};
  c.count = 32;
  c.radius = 0.35;
  c.max_placement_tries = 2000;
  BatteryField crowded(c);
  CHECK_THROWS_AS(crowded.place_all({}, kGeometry, kArena, rng), std::runtime_error);
}

TEST_CASE("captures with the headings' (cos, sin) given are the same as from the poses") {
  // Random scenes with packs placed near the jaws: the same captures, the same relocations, the same draws.
  embevo::Rng scenes(77);
  int captures = 0;
  for (int k = 0; k < 500; ++k) {
    std::array<Pose, 4> robots{};
    for (std::size_t r = 0; r < robots.size(); ++r) {
      robots[r] = Pose{{0.4 + 0.5 * static_cast<double>(r), 1.25}, embevo::uniform_real(scenes, -kPi, kPi)};
    }
    std::array<Vec2, 4> directions{};
    for (std::size_t r = 0; r < robots.size(); ++r) directions[r] = robots[r].heading_direction();
    BatteryField given(kTestConfig);
    park_all(given);
    for (int j = 0; j < 4; ++j) {
      const Vec2 jaw = jaw_of(robots[static_cast<std::size_t>(j)]);
      given.set_position(j, jaw + Vec2{embevo::uniform_real(scenes, -0.06, 0.06),
                                       embevo::uniform_real(scenes, -0.06, 0.06)});
    }
    BatteryField computed = given;
    const std::array<std::uint8_t, 4> magnet{1, 1, 0, 1};
    const std::array<int, 4> order{2, 0, 3, 1};
    std::array<int, 4> out_given{};
    std::array<int, 4> out_computed{};
    embevo::Rng rng_given(static_cast<std::uint64_t>(k));
    embevo::Rng rng_computed(static_cast<std::uint64_t>(k));
    const int n_given = given.capture(robots, directions, magnet, out_given, order, kGeometry, kArena, rng_given);
    const int n_computed = computed.capture(robots, magnet, out_computed, order, kGeometry, kArena, rng_computed);
    REQUIRE(n_given == n_computed);
    REQUIRE(out_given == out_computed);
    for (int j = 0; j < given.count(); ++j) {
      REQUIRE(given.position(j).x == computed.position(j).x);
      REQUIRE(given.position(j).y == computed.position(j).y);
    }
    REQUIRE(rng_given() == rng_computed());
    captures += n_given;
  }
  CHECK(captures > 300);
}
