#include "survival/arena/mating.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace survival;

namespace {

const RobotGeometry geometry{};  // IR port at (0.10, -0.02): ahead of the camera (0.08, 0) and to the right
const InfraredConfig ir{};
constexpr double pi = std::numbers::pi;

// A robot heading `heading` whose IR port is at `port`.
Pose with_port_at(Vec2 port, double heading) {
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  const Vec2 offset{c * geometry.ir_port.x - s * geometry.ir_port.y, s * geometry.ir_port.x + c * geometry.ir_port.y};
  return {port - offset, heading};
}

// A robot at `position` turned towards `target`.
Pose facing(Vec2 position, Vec2 target) {
  const Vec2 d = target - position;
  return {position, std::atan2(d.y, d.x)};
}

struct Scene {
  std::vector<Pose> before;
  std::vector<Pose> after;
  std::vector<std::uint8_t> initiates;
  std::vector<std::uint8_t> receptive;
};

// A scene in which nobody moves.
Scene still(std::vector<Pose> poses, std::vector<std::uint8_t> initiates, std::vector<std::uint8_t> receptive) {
  return {poses, poses, std::move(initiates), std::move(receptive)};
}

std::vector<int> resolve(const Scene& s, std::uint64_t seed = 1) {
  std::vector<int> partner(s.before.size(), 99);
  embevo::Rng rng(seed);
  resolve_matings(std::span<const Pose>(s.before), std::span<const Pose>(s.after),
                  std::span<const std::uint8_t>(s.initiates), std::span<const std::uint8_t>(s.receptive),
                  std::span<int>(partner), geometry, ir, rng);
  return partner;
}

using Partners = std::vector<int>;

// Face to face on the line y = 1.25: A's port (1.10, 1.23), B's port (1.40, 1.27); 0.3027 m apart, each 7.6°
// off the other's heading.
const Pose a{{1.0, 1.25}, 0.0};
const Pose b{{1.5, 1.25}, pi};

}  // namespace

TEST_CASE("infrared range: 1 m between the ports, measured from the port") {
  const Pose from{{0.0, 0.0}, 0.0};  // port at (0.10, -0.02)
  const Vec2 port{0.10, -0.02};
  CHECK(in_infrared_range(from, with_port_at(port + Vec2{0.999, 0.0}, pi), geometry, ir));
  CHECK_FALSE(in_infrared_range(from, with_port_at(port + Vec2{1.001, 0.0}, pi), geometry, ir));
  // 0.99 m from the port is (1.09, -0.02): sqrt(1.01^2 + 0.02^2) = 1.0102 m from the camera. A camera-centred
  // range would say out; the port-centred one says in.
  CHECK(in_infrared_range(from, with_port_at(port + Vec2{0.99, 0.0}, pi), geometry, ir));
}

TEST_CASE("infrared range: ±30° from the heading, measured from the off-centre port") {
  const Pose from{{0.0, 0.0}, 0.0};
  const Vec2 port{0.10, -0.02};
  const auto along = [&](double angle_deg, double distance) {
    return with_port_at(port + Vec2{std::cos(degrees(angle_deg)), std::sin(degrees(angle_deg))} * distance, pi);
  };
  CHECK(in_infrared_range(from, along(29.9, 0.5), geometry, ir));
  CHECK_FALSE(in_infrared_range(from, along(30.1, 0.5), geometry, ir));
  CHECK(in_infrared_range(from, along(-29.9, 0.5), geometry, ir));
  CHECK_FALSE(in_infrared_range(from, along(-30.1, 0.5), geometry, ir));
  // -29.5° from the port is (0.53518, -0.26621); seen from the camera (0.08, 0) that is atan(0.26621/0.45518)
  // = 30.32° to the right: camera-centred says out, the port says in.
  CHECK(in_infrared_range(from, along(-29.5, 0.5), geometry, ir));
  // +30.5° from the port is (0.53082, 0.23377); from the camera atan(0.23377/0.45082) = 27.41°: camera-centred
  // says in, the port says out.
  CHECK_FALSE(in_infrared_range(from, along(30.5, 0.5), geometry, ir));
  // The same placement rotated with the robot.
  const Pose turned{{1.0, 1.0}, 2.0};
  const Vec2 turned_port = turned.to_world(geometry.ir_port);
  const auto turned_along = [&](double angle_deg, double distance) {
    const double a = 2.0 + degrees(angle_deg);
    return with_port_at(turned_port + Vec2{std::cos(a), std::sin(a)} * distance, 0.0);
  };
  CHECK(in_infrared_range(turned, turned_along(-29.5, 0.5), geometry, ir));
  CHECK_FALSE(in_infrared_range(turned, turned_along(30.5, 0.5), geometry, ir));
  CHECK_FALSE(in_infrared_range(turned, turned_along(0.0, 1.01), geometry, ir));
}

TEST_CASE("infrared range is directional") {
  const Pose away{{1.5, 1.25}, 0.0};  // in A's cone, but turned away from A
  CHECK(in_infrared_range(a, away, geometry, ir));
  CHECK_FALSE(in_infrared_range(away, a, geometry, ir));
  CHECK(in_infrared_range(a, b, geometry, ir));
  CHECK(in_infrared_range(b, a, geometry, ir));
}

TEST_CASE("mating: the initiator's partner answers even when it does not initiate (foraging)") {
  CHECK(resolve(still({a, b}, {1, 0}, {1, 1})) == Partners{1, 0});
  CHECK(resolve(still({a, b}, {0, 1}, {1, 1})) == Partners{1, 0});
  CHECK(resolve(still({a, b}, {0, 0}, {1, 1})) == Partners{-1, -1});  // nobody initiates
}

TEST_CASE("mating: a robot that is not receptive neither answers nor initiates") {
  CHECK(resolve(still({a, b}, {1, 0}, {1, 0})) == Partners{-1, -1});  // partner idle or cooling down
  CHECK(resolve(still({a, b}, {1, 0}, {0, 1})) == Partners{-1, -1});  // initiator cooling down
  CHECK(resolve(still({a, b}, {1, 1}, {0, 1})) == Partners{-1, -1});
}

TEST_CASE("mating: two robots initiating towards each other make one mating") {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    CHECK(resolve(still({a, b}, {1, 1}, {1, 1}), seed) == Partners{1, 0});
  }
}

TEST_CASE("mating: the range rule, port to port") {
  // B at (2.19, 1.25): ports (1.10, 1.23) and (2.09, 1.27), sqrt(0.99^2 + 0.04^2) = 0.9908 m: in.
  CHECK(resolve(still({a, Pose{{2.19, 1.25}, pi}}, {1, 0}, {1, 1})) == Partners{1, 0});
  // B at (2.20, 1.25): sqrt(1.00^2 + 0.04^2) = 1.0008 m: out.
  CHECK(resolve(still({a, Pose{{2.20, 1.25}, pi}}, {1, 0}, {1, 1})) == Partners{-1, -1});
}

TEST_CASE("mating: the angle rule, both ways") {
  // A turned 20° left: its port (1.10081, 1.26541), B's port 19.1° right of A's heading: in both cones.
  CHECK(resolve(still({Pose{a.position, degrees(20.0)}, b}, {1, 0}, {1, 1})) == Partners{1, 0});
  // A turned 40° left: its port (1.08946, 1.29896), B's port 45.3° right of A's heading: B is out of A's
  // cone though A is in B's. No mating, whoever initiates.
  const Pose a40{a.position, degrees(40.0)};
  REQUIRE(in_infrared_range(b, a40, geometry, ir));
  REQUIRE_FALSE(in_infrared_range(a40, b, geometry, ir));
  CHECK(resolve(still({a40, b}, {1, 0}, {1, 1})) == Partners{-1, -1});
  CHECK(resolve(still({a40, b}, {0, 1}, {1, 1})) == Partners{-1, -1});
}

TEST_CASE("mating: in range both before and after the actions") {
  const Pose b_far{{2.3, 1.25}, pi};  // ports 1.20 m apart
  const Pose a40{a.position, degrees(40.0)};
  CHECK(resolve(Scene{{a, b}, {a, b}, {1, 0}, {1, 1}}) == Partners{1, 0});
  CHECK(resolve(Scene{{a, b}, {a, b_far}, {1, 0}, {1, 1}}) == Partners{-1, -1});  // B drove away
  CHECK(resolve(Scene{{a, b_far}, {a, b}, {1, 0}, {1, 1}}) == Partners{-1, -1});  // B arrived
  CHECK(resolve(Scene{{a, b}, {a40, b}, {0, 1}, {1, 1}}) == Partners{-1, -1});    // A turned away
  CHECK(resolve(Scene{{a40, b}, {a, b}, {0, 1}, {1, 1}}) == Partners{-1, -1});    // A turned in
}

TEST_CASE("mating: an initiator with several eligible partners takes the closest") {
  // C at (1.75, 1.50) facing A's port: its port (1.64998, 1.48011) is 0.6042 m from A's, 24.4° left of A's
  // heading, and A's port is 2.0° off C's heading: eligible, but farther than B (0.3027 m).
  const Pose c = facing({1.75, 1.50}, {1.10, 1.23});
  REQUIRE(in_infrared_range(a, c, geometry, ir));
  REQUIRE(in_infrared_range(c, a, geometry, ir));
  CHECK(resolve(still({a, b, c}, {1, 0, 0}, {1, 1, 1})) == Partners{1, 0, -1});
  CHECK(resolve(still({a, c, b}, {1, 0, 0}, {1, 1, 1})) == Partners{2, -1, 0});  // order of indices irrelevant
  CHECK(resolve(still({a, b, c}, {1, 0, 0}, {1, 0, 1})) == Partners{2, -1, 0});  // B not receptive: C
}

TEST_CASE("mating: each robot mates at most once per step; competing initiators are ordered at random") {
  // B at (1.6, 1.25) facing -x, port (1.50, 1.27). A at (1.0, 1.05) and C at (1.0, 1.45) both face B's port;
  // each is in B's cone (26.3° and 17.1°) and B in theirs (2.6° and 2.7°); A and C are not in each other's
  // cones. A and C both initiate: exactly one of them gets B.
  const Vec2 b_port{1.50, 1.27};
  const Pose bm{{1.6, 1.25}, pi};
  const Pose am = facing({1.0, 1.05}, b_port);
  const Pose cm = facing({1.0, 1.45}, b_port);
  REQUIRE_FALSE(in_infrared_range(am, cm, geometry, ir));
  const Scene scene = still({am, bm, cm}, {1, 0, 1}, {1, 1, 1});
  int a_wins = 0;
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    const Partners p = resolve(scene, static_cast<std::uint64_t>(t) + 1000);
    const bool a_got_b = p == Partners{1, 0, -1};
    const bool c_got_b = p == Partners{-1, 2, 1};
    REQUIRE((a_got_b || c_got_b));
    a_wins += a_got_b ? 1 : 0;
  }
  // No initiator favoured: 1/2 each; the standard error over 4000 trials is 0.0079, tolerance 0.04 (5 of them).
  CHECK(static_cast<double>(a_wins) / trials == Approx(0.5).margin(0.04));
  // B initiating alone takes the closer of the two: C (0.4319 m port to port) rather than A (0.4467 m).
  CHECK(resolve(still({am, bm, cm}, {0, 1, 0}, {1, 1, 1})) == Partners{-1, 2, 1});
}

TEST_CASE("mating: separate pairs mate in the same step") {
  const Pose c{{1.0, 0.3}, 0.0};
  const Pose d{{1.5, 0.3}, pi};
  CHECK(resolve(still({a, b, c, d}, {1, 1, 1, 1}, {1, 1, 1, 1})) == Partners{1, 0, 3, 2});
  CHECK(resolve(still({a, b, c, d}, {1, 0, 0, 1}, {1, 1, 1, 1})) == Partners{1, 0, 3, 2});
}

TEST_CASE("mating: the rng is drawn only to choose among several waiting initiators") {
  std::vector<int> partner(2, 0);
  const std::vector<Pose> poses{a, b};
  const std::vector<std::uint8_t> one{1, 0}, receptive{1, 1};
  embevo::Rng rng(8);
  const embevo::Rng untouched = rng;
  resolve_matings(std::span<const Pose>(poses), std::span<const Pose>(poses), std::span<const std::uint8_t>(one),
                  std::span<const std::uint8_t>(receptive), std::span<int>(partner), geometry, ir, rng);
  CHECK(partner == Partners{1, 0});
  CHECK(rng == untouched);
}

TEST_CASE("invalid infrared configurations are rejected, naming the parameter") {
  validate(InfraredConfig{});
  CHECK_THROWS_WITH(validate(InfraredConfig{0.0, degrees(30.0)}), Catch::Matchers::Contains("range"));
  CHECK_THROWS_WITH(validate(InfraredConfig{1.0, -0.1}), Catch::Matchers::Contains("half_angle"));
  CHECK_THROWS_AS(validate(InfraredConfig{std::nan(""), 0.5}), std::invalid_argument);
}

TEST_CASE("MatingCooldown: 50 of the agent's steps after a mating") {
  MatingCooldown cooldown;
  CHECK(cooldown.steps() == 50);
  CHECK_FALSE(cooldown.active());
  cooldown.end_of_step(true, false);  // mated at step t
  int active_steps = 0;
  for (int step = 1; step <= 60; ++step) {  // steps t+1, t+2, ...
    if (cooldown.active()) {
      ++active_steps;
      CHECK(step <= 50);
    }
    cooldown.end_of_step(false, false);
  }
  CHECK(active_steps == 50);  // steps t+1 .. t+50
  CHECK(cooldown.remaining() == 0);
}

TEST_CASE("MatingCooldown: a battery capture ends it; a capture in the mating step does not") {
  MatingCooldown cooldown;
  cooldown.end_of_step(true, false);
  for (int k = 0; k < 10; ++k) cooldown.end_of_step(false, false);
  CHECK(cooldown.active());
  CHECK(cooldown.remaining() == 40);
  cooldown.end_of_step(false, true);
  CHECK_FALSE(cooldown.active());
  cooldown.end_of_step(true, true);  // answered while foraging and captured in the same step
  CHECK(cooldown.active());
  CHECK(cooldown.remaining() == 50);
  cooldown.on_battery_captured();
  CHECK_FALSE(cooldown.active());
}

TEST_CASE("MatingCooldown: the primitive calls and the step count as a parameter") {
  MatingCooldown cooldown(3);
  cooldown.tick();  // ticking an inactive cooldown does nothing
  CHECK(cooldown.remaining() == 0);
  cooldown.start();
  CHECK(cooldown.remaining() == 3);
  cooldown.tick();
  cooldown.tick();
  CHECK(cooldown.active());
  cooldown.tick();
  CHECK_FALSE(cooldown.active());
  cooldown.start();
  cooldown.reset();
  CHECK_FALSE(cooldown.active());
  CHECK_FALSE(MatingCooldown(0).active());
  CHECK_THROWS_WITH(MatingCooldown(-1), Catch::Matchers::Contains("steps"));
}

TEST_CASE("mating: with the headings' (cos, sin) given, the outcome and the draws are the same") {
  // Random crowded scenes of 4 robots (within 1.2 m of each other, so many pairs are in range) with random
  // initiators and receptiveness: resolving from precomputed heading vectors gives the same partners and
  // leaves the rng in the same state as computing them from the poses.
  embevo::Rng scenes(2024);
  int matings = 0;
  for (int k = 0; k < 2000; ++k) {
    Scene s;
    for (int r = 0; r < 4; ++r) {
      // Turned roughly towards the scene's centre, so that many pairs face each other.
      const Vec2 position{embevo::uniform_real(scenes, 1.0, 1.8), embevo::uniform_real(scenes, 1.0, 1.8)};
      const Pose p{position, std::atan2(1.4 - position.y, 1.4 - position.x) + embevo::uniform_real(scenes, -0.7, 0.7)};
      s.before.push_back(p);
      s.after.push_back(Pose{p.position + Vec2{0.01, -0.01}, p.heading + 0.05});
      s.initiates.push_back(embevo::bernoulli(scenes, 0.5) ? 1 : 0);
      s.receptive.push_back(embevo::bernoulli(scenes, 0.8) ? 1 : 0);
    }
    std::vector<Vec2> before_directions;
    std::vector<Vec2> after_directions;
    for (int r = 0; r < 4; ++r) {
      before_directions.push_back(s.before[static_cast<std::size_t>(r)].heading_direction());
      after_directions.push_back(s.after[static_cast<std::size_t>(r)].heading_direction());
    }
    std::vector<int> given(4, 99);
    embevo::Rng rng_given(static_cast<std::uint64_t>(k));
    resolve_matings(std::span<const Pose>(s.before), std::span<const Pose>(s.after),
                    std::span<const Vec2>(before_directions), std::span<const Vec2>(after_directions),
                    std::span<const std::uint8_t>(s.initiates), std::span<const std::uint8_t>(s.receptive),
                    std::span<int>(given), geometry, ir, rng_given);
    REQUIRE(given == resolve(s, static_cast<std::uint64_t>(k)));
    embevo::Rng rng_computed(static_cast<std::uint64_t>(k));
    std::vector<int> computed(4, 99);
    resolve_matings(std::span<const Pose>(s.before), std::span<const Pose>(s.after),
                    std::span<const std::uint8_t>(s.initiates), std::span<const std::uint8_t>(s.receptive),
                    std::span<int>(computed), geometry, ir, rng_computed);
    REQUIRE(rng_given() == rng_computed());
    for (const int p : given) matings += p >= 0 ? 1 : 0;
  }
  CHECK(matings > 400);  // the scenes do produce matings (2 per mating): the comparison is not vacuous
}

TEST_CASE("MatingCooldown::advance: steps passed without control count down the cooldown, saturating at 0") {
  survival::MatingCooldown c(50);
  c.start();
  c.advance(0);
  CHECK(c.remaining() == 50);
  c.advance(20);
  CHECK(c.remaining() == 30);
  CHECK(c.active());
  c.advance(30);
  CHECK(c.remaining() == 0);
  CHECK_FALSE(c.active());
  c.start();
  c.advance(1000);
  CHECK(c.remaining() == 0);
}
