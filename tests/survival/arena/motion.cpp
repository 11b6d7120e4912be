#include "survival/arena/motion.hpp"

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <vector>

using survival::ArenaConfig;
using survival::move_robot;
using survival::move_robots;
using survival::Pose;
using survival::RobotGeometry;
using survival::Vec2;
using survival::WheelCommand;

namespace {

constexpr double kPi = std::numbers::pi;
// The hand-computed cases below use the first model's wheel base and stop-at-contact (the defaults are 0.09 m
// and sliding contacts; the sliding cases set their model themselves).
const RobotGeometry kGeometry = [] {
  RobotGeometry g;  // r = 0.11 m
  g.wheel_base = 0.12;
  return g;
}();
const ArenaConfig kArena = [] {
  ArenaConfig a;  // 2.5 m x 2.5 m, 0.24 s
  a.contacts = survival::ContactModel::stop;
  return a;
}();
constexpr double kR = 0.11;

// The union of the paper's two action sets (Section 3.3), in mm/s.
constexpr std::array<WheelCommand, 7> kActions{
    {{167, -167}, {250, 167}, {250, 250}, {167, 250}, {-167, 167}, {0, 0}, {-167, -167}}};

double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }

// Smallest gap to any wall (negative if outside) of a disc of radius kR.
double wall_gap(Vec2 p, const ArenaConfig& arena) {
  return std::min({p.x - kR, arena.width - kR - p.x, p.y - kR, arena.height - kR - p.y});
}

}  // namespace

TEST_CASE("a robot driving straight into a wall stops at contact") {
  // Start 3 cm short of contact (centre 0.11 + 0.03 from the wall), drive (250, 250) for 6 cm: it stops after
  // 3 cm, i.e. at fraction 0.03 / 0.06 = 0.5, with its centre r = 0.11 m from the wall.
  struct Case { Pose start; Vec2 stop; };
  const Case cases[] = {
      {{{2.36, 1.0}, 0.0}, {2.39, 1.0}},       // right wall x = 2.5: stops at x = 2.39
      {{{0.14, 1.3}, kPi}, {0.11, 1.3}},       // left wall
      {{{0.7, 2.36}, kPi / 2}, {0.7, 2.39}},   // top wall
      {{{1.9, 0.14}, -kPi / 2}, {1.9, 0.11}},  // bottom wall
  };
  for (const auto& c : cases) {
    std::array<Pose, 1> poses{c.start};
    const double f = move_robot(poses, 0, {250, 250}, kGeometry, kArena);
    CHECK(f == Approx(0.5).margin(1e-8));
    CHECK(poses[0].position.x == Approx(c.stop.x).margin(1e-9));
    CHECK(poses[0].position.y == Approx(c.stop.y).margin(1e-9));
    CHECK(wall_gap(poses[0].position, kArena) >= 0.0);  // inside, not past the wall
    CHECK(wall_gap(poses[0].position, kArena) < 1e-9);  // and touching it
    CHECK(poses[0].heading == c.start.heading);
  }
  // Obliquely: at 45 degrees the x speed is 0.25 cos 45 = 0.17678 m/s, so the 3 cm to contact take the fraction
  // 0.03 / (0.06 cos 45) = 0.70711 of the step; y has then grown by the same 3 cm.
  std::array<Pose, 1> poses{Pose{{2.36, 1.0}, kPi / 4}};
  CHECK(move_robot(poses, 0, {250, 250}, kGeometry, kArena) == Approx(0.7071068).margin(1e-7));
  CHECK(poses[0].position.x == Approx(2.39).margin(1e-9));
  CHECK(poses[0].position.y == Approx(1.03).margin(1e-9));
}

TEST_CASE("a robot on an arc into a wall stops at contact on its arc") {
  // (250, 167) from (2.37, 1.0) facing +x: a right turn with R = 0.2085 / 0.691667 = 0.301446 m about
  // (2.37, 1.0 - R). x = 2.37 + R sin(phi) reaches 2.39 when sin(phi) = 0.02 / R = 0.066346, phi = 0.066396 rad,
  // the fraction 0.066396 / 0.166 = 0.39997 of the step; there y = 1 - R (1 - cos phi) = 1 - 0.00066420 and the
  // heading is -phi.
  std::array<Pose, 1> poses{Pose{{2.37, 1.0}, 0.0}};
  const double f = move_robot(poses, 0, {250, 167}, kGeometry, kArena);
  CHECK(f == Approx(0.3999741).margin(1e-6));
  CHECK(poses[0].position.x == Approx(2.39).margin(1e-9));
  CHECK(poses[0].position.x <= 2.39);
  CHECK(poses[0].position.y == Approx(1.0 - 0.0006642).margin(1e-7));
  CHECK(poses[0].heading == Approx(-0.0663957).margin(1e-6));
}

TEST_CASE("two robots driving head-on stop touching, and the order decides who gets the space") {
  // A at x = 1.0 facing +x, B at x = 1.3 facing -x, both (250, 250): 0.30 m apart, contact at 0.22 m.
  const std::array<WheelCommand, 2> commands{{{250, 250}, {250, 250}}};
  SECTION("A first: A drives its full 6 cm to 1.06, B stops at 1.06 + 0.22 = 1.28 after 2 cm") {
    std::array<Pose, 2> poses{Pose{{1.0, 1.25}, 0.0}, Pose{{1.3, 1.25}, kPi}};
    const std::array<int, 2> order{0, 1};
    move_robots(poses, commands, order, kGeometry, kArena);
    CHECK(poses[0].position.x == Approx(1.06).margin(1e-12));
    CHECK(poses[1].position.x == Approx(1.28).margin(1e-9));
    CHECK(distance(poses[0].position, poses[1].position) >= 2 * kR);
  }
  SECTION("B first: B drives to 1.24, A stops at 1.24 - 0.22 = 1.02") {
    std::array<Pose, 2> poses{Pose{{1.0, 1.25}, 0.0}, Pose{{1.3, 1.25}, kPi}};
    const std::array<int, 2> order{1, 0};
    move_robots(poses, commands, order, kGeometry, kArena);
    CHECK(poses[1].position.x == Approx(1.24).margin(1e-12));
    CHECK(poses[0].position.x == Approx(1.02).margin(1e-9));
    CHECK(distance(poses[0].position, poses[1].position) >= 2 * kR);
  }
  SECTION("a robot moving away frees the space only for robots after it in the order") {
    // A follows B, 0.25 m behind; both drive +x. B first: B moves 6 cm, then A's 6 cm are free (0.25 + 0.06 -
    // 0.06). A first: B is still there, A can close only 0.25 - 0.22 = 3 cm.
    const std::array<Pose, 2> start{Pose{{1.0, 1.25}, 0.0}, Pose{{1.25, 1.25}, 0.0}};
    std::array<Pose, 2> poses = start;
    move_robots(poses, commands, std::array<int, 2>{1, 0}, kGeometry, kArena);
    CHECK(poses[0].position.x == Approx(1.06).margin(1e-12));
    poses = start;
    move_robots(poses, commands, std::array<int, 2>{0, 1}, kGeometry, kArena);
    CHECK(poses[0].position.x == Approx(1.03).margin(1e-9));
    CHECK(poses[1].position.x == Approx(1.31).margin(1e-12));
  }
}

TEST_CASE("a robot pinned against a wall can still turn, and can back away") {
  std::array<Pose, 1> poses{Pose{{2.39, 1.0}, 0.0}};  // touching the right wall, facing it
  SECTION("forward is blocked at once; nothing changes") {
    CHECK(move_robot(poses, 0, {250, 250}, kGeometry, kArena) == Approx(0.0).margin(1e-9));
    CHECK(poses[0].position.x <= 2.39);
    CHECK(poses[0].position.x == Approx(2.39).margin(1e-10));
    CHECK(poses[0].heading == Approx(0.0).margin(1e-9));
  }
  SECTION("a turn in place is carried out in full") {
    CHECK(move_robot(poses, 0, {167, -167}, kGeometry, kArena) == 1.0);
    CHECK(poses[0].position.x == 2.39);
    CHECK(poses[0].position.y == 1.0);
    CHECK(poses[0].heading == Approx(-0.668).margin(1e-14));  // -(0.334 / 0.12) * 0.24
  }
  SECTION("backing away (-167, -167) is free: 4.008 cm") {
    CHECK(move_robot(poses, 0, {-167, -167}, kGeometry, kArena) == 1.0);
    CHECK(poses[0].position.x == Approx(2.39 - 0.04008).margin(1e-14));
  }
  SECTION("sandwiched between the wall and two robots it still turns") {
    std::array<Pose, 3> crowd{Pose{{2.39, 1.0}, 0.0}, Pose{{2.39, 1.2201}, 0.0}, Pose{{2.1699, 1.0}, 0.0}};
    CHECK(move_robot(crowd, 0, {-167, 167}, kGeometry, kArena) == 1.0);
    CHECK(crowd[0].heading == Approx(0.668).margin(1e-14));
    CHECK(crowd[0].position.x == 2.39);
  }
}

TEST_CASE("a robot touching a wall or a robot slides past it tangentially") {
  SECTION("along a wall: the full 6 cm") {
    std::array<Pose, 1> poses{Pose{{2.39, 1.0}, kPi / 2}};
    CHECK(move_robot(poses, 0, {250, 250}, kGeometry, kArena) == 1.0);
    CHECK(poses[0].position.y == Approx(1.06).margin(1e-12));
  }
  SECTION("past a robot it touches: the full 6 cm") {
    std::array<Pose, 2> poses{Pose{{1.0, 1.0}, kPi / 2}, Pose{{1.22, 1.0}, 0.0}};
    CHECK(move_robot(poses, 0, {250, 250}, kGeometry, kArena) == 1.0);
    CHECK(poses[0].position.y == Approx(1.06).margin(1e-12));
  }
  SECTION("an arc curving away from the wall is free; one curving into it is blocked") {
    std::array<Pose, 1> poses{Pose{{0.11, 1.0}, kPi / 2}};  // touching the left wall, facing +y
    CHECK(move_robot(poses, 0, {250, 167}, kGeometry, kArena) == 1.0);  // right turn: away from x = 0
    poses[0] = Pose{{0.11, 1.0}, kPi / 2};
    // Left turn: into the wall. The arc leaves x = 0.11 quadratically (by R (0.166 f)^2 / 2), so it is cut where
    // that drops below the rounding of x (~1e-17 m), at f ~ 1e-8: no visible motion.
    CHECK(move_robot(poses, 0, {167, 250}, kGeometry, kArena) < 1e-6);
    CHECK(poses[0].position.x >= 0.11);
  }
}

TEST_CASE("no tunnelling: a path that crosses a body or a wall stops although its end pose is free") {
  SECTION("straight past another robot") {
    // A drives 6 cm along y = 1 from x = 1.0; B sits at (1.03, 1.2195). Both end poses are 0.221541 m from B
    // (sqrt(0.03^2 + 0.2195^2)), more than 0.22, but mid-path the gap is 0.2195 < 0.22. Contact comes first where
    // (x - 1.03)^2 + 0.2195^2 = 0.22^2, i.e. x = 1.03 - sqrt(0.0484 - 0.04818025) = 1.03 - 0.0148240 = 1.0151760.
    std::array<Pose, 2> poses{Pose{{1.0, 1.0}, 0.0}, Pose{{1.03, 1.2195}, 0.0}};
    const Pose naive_end = survival::integrate_differential_drive(poses[0], {250, 250}, 0.12, 0.24);
    REQUIRE(distance(naive_end.position, poses[1].position) > 2 * kR);  // an end-pose test would accept it
    move_robot(poses, 0, {250, 250}, kGeometry, kArena);
    CHECK(poses[0].position.x == Approx(1.0151760).margin(1e-7));
    CHECK(distance(poses[0].position, poses[1].position) >= 2 * kR);
  }
  SECTION("an arc that bulges past a wall") {
    // (167, 250) from x0 = 2.3895 (0.5 mm from contact with the right wall) with heading pi/2 - 0.083: a left turn
    // of 0.166 rad that sweeps the heading through pi/2 halfway. x = C.x + R sin(theta), symmetric about the middle:
    // the end is at x0 again (free), but the peak is x0 + R (1 - cos 0.083) = 2.3895 + 0.0010377 > 2.39.
    // Contact where R (sin theta - cos 0.083) = 0.0005: sin theta = 0.9965575 + 0.0016587 = 0.9982162,
    // theta = 1.5110572, fraction (1.5110572 - (pi/2 - 0.083)) / 0.166 = 0.1401258.
    std::array<Pose, 1> poses{Pose{{2.3895, 1.0}, kPi / 2 - 0.083}};
    const Pose naive_end = survival::integrate_differential_drive(poses[0], {167, 250}, 0.12, 0.24);
    REQUIRE(naive_end.position.x < 2.39);  // an end-pose test would accept it
    const double f = move_robot(poses, 0, {167, 250}, kGeometry, kArena);
    CHECK(f == Approx(0.1401258).margin(1e-6));
    CHECK(poses[0].position.x <= 2.39);
    CHECK(poses[0].position.x == Approx(2.39).margin(1e-9));
    CHECK(poses[0].heading == Approx(1.5110572).margin(1e-6));
  }
  SECTION("an arc that clips another robot") {
    // The same bulging arc with the wall replaced by a robot far to the right, placed so that the arc's peak
    // comes within 0.22 m of it while both ends stay outside: B at (x0 + 0.2205, y of the peak).
    const double x0 = 1.0;
    const double radius = 0.2085 / (0.083 / 0.12);
    const double theta0 = kPi / 2 - 0.083;
    const Vec2 centre{x0 - radius * std::sin(theta0), 1.0 + radius * std::cos(theta0)};  // p0 + R(-sin, cos)
    const Vec2 peak{centre.x + radius, centre.y};                                         // theta = pi/2
    std::array<Pose, 2> poses{Pose{{x0, 1.0}, theta0}, Pose{{peak.x + 0.2195, peak.y}, kPi}};
    const Pose naive_end = survival::integrate_differential_drive(poses[0], {167, 250}, 0.12, 0.24);
    REQUIRE(distance(naive_end.position, poses[1].position) > 2 * kR);
    REQUIRE(distance(poses[0].position, poses[1].position) > 2 * kR);
    const double f = move_robot(poses, 0, {167, 250}, kGeometry, kArena);
    CHECK(f < 0.5);  // stopped before the peak
    CHECK(distance(poses[0].position, poses[1].position) >= 2 * kR);
    CHECK(distance(poses[0].position, poses[1].position) == Approx(2 * kR).margin(1e-9));
  }
}

TEST_CASE("sliding contacts: along a wall at 45 degrees, hand-computed") {
  // From (1.0, 0.12) heading -45 degrees, (250, 250) for 6 cm: the centre reaches y = r = 0.11 after
  // 0.01 / sin 45 = 1.41421 cm (fraction 0.235702), at (1.01, 0.11). The rest of the step, (1, -1) x
  // (0.06 cos 45 - 0.01) = (0.0324264, -0.0324264), loses its component into the wall: (0.0324264, 0).
  ArenaConfig slide;
  slide.contacts = survival::ContactModel::slide;
  std::array<Pose, 1> poses{Pose{{1.0, 0.12}, -kPi / 4}};
  const double f = move_robot(poses, 0, {250, 250}, kGeometry, slide);
  CHECK(f == Approx(0.01 / std::sin(kPi / 4) / 0.06).margin(1e-8));
  CHECK(poses[0].position.x == Approx(1.0424264).margin(1e-7));
  CHECK(poses[0].position.y == Approx(0.11).margin(1e-9));
  CHECK(poses[0].position.y >= 0.11);
  CHECK(poses[0].heading == Approx(-kPi / 4).margin(1e-15));
  // The stop model leaves it at the contact point.
  std::array<Pose, 1> stopped{Pose{{1.0, 0.12}, -kPi / 4}};
  (void)move_robot(stopped, 0, {250, 250}, kGeometry, kArena);
  CHECK(stopped[0].position.x == Approx(1.01).margin(1e-8));
  CHECK(stopped[0].position.y == Approx(0.11).margin(1e-9));
}

TEST_CASE("sliding contacts: head-on into a wall or into a corner there is nothing left to slide") {
  ArenaConfig slide;
  slide.contacts = survival::ContactModel::slide;
  std::array<Pose, 1> wall{Pose{{2.36, 1.0}, 0.0}};
  (void)move_robot(wall, 0, {250, 250}, kGeometry, slide);
  CHECK(wall[0].position.x == Approx(2.39).margin(1e-9));
  CHECK(wall[0].position.y == Approx(1.0).margin(1e-12));
  // Into the lower-left corner along the diagonal, touching both walls at once.
  std::array<Pose, 1> corner{Pose{{0.12, 0.12}, -3 * kPi / 4}};
  (void)move_robot(corner, 0, {250, 250}, kGeometry, slide);
  CHECK(corner[0].position.x == Approx(0.11).margin(1e-9));
  CHECK(corner[0].position.y == Approx(0.11).margin(1e-9));
  CHECK(corner[0].position.x >= 0.11);
  CHECK(corner[0].position.y >= 0.11);
}

TEST_CASE("sliding contacts: past another robot along the tangent, hand-computed") {
  // A at (1, 1) heading +x, (250, 250); B at (1.17, 1.15). Contact when (s - 0.17)^2 + 0.15^2 = 0.22^2:
  // s = 0.17 - sqrt(0.0259) = 0.00906524, at P = (1.00906524, 1). The outward normal there is
  // (P - B) / 0.22 = (-0.73152163, -0.68181818); the rest (0.05093476, 0) loses its component into B,
  // -0.03726000, giving (0.02367830, -0.02540455): A ends at P + that = (1.03274354, 0.97459545), B untouched.
  ArenaConfig slide;
  slide.contacts = survival::ContactModel::slide;
  std::array<Pose, 2> poses{Pose{{1.0, 1.0}, 0.0}, Pose{{1.17, 1.15}, 2.0}};
  const double f = move_robot(poses, 0, {250, 250}, kGeometry, slide);
  CHECK(f == Approx(0.00906524 / 0.06).margin(1e-7));
  CHECK(poses[0].position.x == Approx(1.03274354).margin(1e-7));
  CHECK(poses[0].position.y == Approx(0.97459545).margin(1e-7));
  CHECK(distance(poses[0].position, poses[1].position) >= 2 * kR);
  CHECK(poses[1].position.x == 1.17);
  CHECK(poses[1].heading == 2.0);
}

TEST_CASE("sliding contacts: the slide itself stops at first contact (no tunnelling through a third body)") {
  // As above, but C sits on the slide's line: from P the slide heads along (0.68182, -0.73152) for 3.47 cm;
  // C at P + 0.02 along it, pushed off by 0.22 - 1e-3 sideways... simpler: C straight ahead on the slide line,
  // 0.22 + 0.01 from P: A slides 1 cm and stops touching C.
  ArenaConfig slide;
  slide.contacts = survival::ContactModel::slide;
  const Vec2 p{1.00906524, 1.0};
  const Vec2 along{0.68181818, -0.73152163};  // the slide's unit direction (tangent at P)
  const Vec2 c = p + along * (2 * kR + 0.01);
  std::array<Pose, 3> poses{Pose{{1.0, 1.0}, 0.0}, Pose{{1.17, 1.15}, 2.0}, Pose{c, 0.5}};
  (void)move_robot(poses, 0, {250, 250}, kGeometry, slide);
  CHECK(distance(poses[0].position, poses[2].position) == Approx(2 * kR).margin(1e-8));
  CHECK(distance(poses[0].position, poses[2].position) >= 2 * kR);
  CHECK(distance(poses[0].position, poses[1].position) >= 2 * kR);
  CHECK(distance(poses[0].position, p) == Approx(0.01).margin(1e-6));
}

TEST_CASE("a blocked step completes its turn with blocked_step_turns (stop) and always when sliding") {
  // (167, 250) turns left by 0.166 rad over a full step; start 5 mm from the right wall heading +x: blocked early.
  for (const auto model : {survival::ContactModel::stop, survival::ContactModel::slide}) {
    for (const bool turns : {false, true}) {
      ArenaConfig a;
      a.contacts = model;
      a.blocked_step_turns = turns;
      std::array<Pose, 1> poses{Pose{{2.385, 1.0}, 0.0}};
      const double f = move_robot(poses, 0, {167, 250}, kGeometry, a);
      REQUIRE(f < 1.0);
      const double full_turn = 0.083 / 0.12 * 0.24;
      const bool completes = turns || model == survival::ContactModel::slide;
      CHECK(poses[0].heading == Approx(completes ? full_turn : f * full_turn).margin(1e-12));
      CHECK(wall_gap(poses[0].position, a) >= 0.0);
    }
  }
}

namespace {

// Runs `steps` random steps of N robots with actions from the paper's sets and a fresh random order each step,
// checking after every step that no bodies overlap and every disc is inside the walls, and (by re-running each
// step robot by robot) that every executed path, sampled at 33 points (and its slide at 32 more), stayed clear.
// Returns how many steps had two robots in contact (gap < 1 micrometre) so the caller can check that contacts
// actually happened; `slid_steps` counts the robot-steps whose move went on as a slide.
struct WalkCounts {
  int contact_steps = 0;
  int slid_steps = 0;
};

template <std::size_t N>
WalkCounts random_walk_counts(const ArenaConfig& arena, std::uint64_t seed, int steps) {
  embevo::Rng rng(seed);
  std::array<Pose, N> poses{};
  for (std::size_t i = 0; i < poses.size(); ++i)
    poses[i] = survival::random_free_pose(std::span<const Pose>(poses.data(), i), kGeometry, arena, rng);
  std::array<int, N> order{};
  std::iota(order.begin(), order.end(), 0);
  std::array<WheelCommand, N> commands{};
  int contact_steps = 0;
  int slid_steps = 0;
  for (int step = 0; step < steps; ++step) {
    for (auto& c : commands) c = kActions[embevo::uniform_below(rng, kActions.size())];
    embevo::shuffle(order.begin(), order.end(), rng);

    // Robot by robot, with the returned fraction, to check each path; then the same step with move_robots.
    std::array<Pose, N> stepwise = poses;
    for (const int i : order) {
      const auto k = static_cast<std::size_t>(i);
      const survival::StepArc arc(stepwise[k], commands[k], kGeometry.wheel_base, arena.step_seconds);
      const double f = move_robot(stepwise, k, commands[k], kGeometry, arena);
      REQUIRE(f >= 0.0);
      REQUIRE(f <= 1.0);
      // The arc up to f, then (slide model) the straight slide from there to the end position.
      const Vec2 contact = arc.position_at(f);
      const Vec2 end = stepwise[k].position;
      if (arena.contacts == survival::ContactModel::stop) REQUIRE(distance(contact, end) < 1e-15);
      for (int s = 0; s <= 64; ++s) {
        const Vec2 p = s <= 32 ? arc.position_at(f * s / 32.0) : contact + (end - contact) * ((s - 32) / 32.0);
        REQUIRE(wall_gap(p, arena) >= -1e-9);
        for (std::size_t j = 0; j < stepwise.size(); ++j)
          if (j != k) REQUIRE(distance(p, stepwise[j].position) >= 2 * kR - 1e-9);
      }
      slid_steps += distance(contact, end) > 1e-9 ? 1 : 0;
    }
    // And once more as the survival world moves them: from each command's CommandArc and each heading's
    // (cos, sin), computed beforehand. All three must agree bit for bit.
    std::array<Pose, N> precomputed = poses;
    for (const int i : order) {
      const auto k = static_cast<std::size_t>(i);
      const survival::CommandArc arc(commands[k], kGeometry.wheel_base, arena.step_seconds);
      (void)move_robot(precomputed, k, arc, precomputed[k].heading_direction(), kGeometry, arena);
    }
    move_robots(poses, commands, order, kGeometry, arena);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      REQUIRE(poses[i].position.x == stepwise[i].position.x);
      REQUIRE(poses[i].position.y == stepwise[i].position.y);
      REQUIRE(poses[i].heading == stepwise[i].heading);
      REQUIRE(precomputed[i].position.x == poses[i].position.x);
      REQUIRE(precomputed[i].position.y == poses[i].position.y);
      REQUIRE(precomputed[i].heading == poses[i].heading);
    }

    bool contact = false;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      REQUIRE(wall_gap(poses[i].position, arena) >= -1e-9);
      REQUIRE(poses[i].heading > -kPi);
      REQUIRE(poses[i].heading <= kPi);
      for (std::size_t j = i + 1; j < poses.size(); ++j) {
        const double d = distance(poses[i].position, poses[j].position);
        REQUIRE(d >= 2 * kR - 1e-9);
        if (d < 2 * kR + 1e-6) contact = true;
      }
    }
    REQUIRE(survival::configuration_is_free(poses, kGeometry, arena, 1e-9));
    contact_steps += contact ? 1 : 0;
  }
  return {contact_steps, slid_steps};
}

template <std::size_t N>
int random_walk(const ArenaConfig& arena, std::uint64_t seed, int steps) {
  return random_walk_counts<N>(arena, seed, steps).contact_steps;
}

}  // namespace

TEST_CASE("no overlap ever: 4 robots, 20,000 random steps in the 2.5 m x 2.5 m arena") {
  const int contacts = random_walk<4>(kArena, 20110201, 20000);
  INFO("steps with two robots in contact: " << contacts);
  CHECK(contacts > 1000);  // the walk does press robots together (2091 steps with this seed)
}

TEST_CASE("no overlap ever: 4 robots, 20,000 random steps in the 1.25 m x 1.75 m arena") {
  ArenaConfig small = kArena;
  small.width = 1.25;
  small.height = 1.75;
  const int contacts = random_walk<4>(small, 5, 20000);
  INFO("steps with two robots in contact: " << contacts);
  CHECK(contacts > 2500);  // 5056 steps with this seed
}

TEST_CASE("no overlap ever: the most robots an arena takes (kMaxRobots = 16), 2,000 random steps") {
  // 16 discs of 0.038 m^2 cover 10% of the 2.5 m arena: crowded enough that most steps have a contact.
  const int contacts = random_walk<survival::kMaxRobots>(kArena, 16, 2000);
  INFO("steps with two robots in contact: " << contacts);
  CHECK(contacts > 1000);
}

TEST_CASE("no overlap ever with sliding contacts: 4 and 16 robots, random steps, slides checked along their path") {
  ArenaConfig slide;
  slide.contacts = survival::ContactModel::slide;
  const auto four = random_walk_counts<4>(slide, 20110201, 20000);
  INFO("steps with contact: " << four.contact_steps << ", robot-steps that slid: " << four.slid_steps);
  CHECK(four.contact_steps > 200);  // 369 with this seed: sliding robots part sooner than stopping ones
  CHECK(four.slid_steps > 500);
  ArenaConfig small = slide;
  small.width = 1.25;
  small.height = 1.75;
  CHECK(random_walk_counts<4>(small, 5, 20000).slid_steps > 1000);
  const auto crowd = random_walk_counts<survival::kMaxRobots>(slide, 16, 2000);
  CHECK(crowd.slid_steps > 500);
}

TEST_CASE("random_free_pose places robots inside the walls, apart, uniformly") {
  embevo::Rng rng(42);
  SECTION("ten robots in the small arena never overlap") {
    ArenaConfig small;
    small.width = 1.25;
    small.height = 1.75;
    for (int trial = 0; trial < 200; ++trial) {
      std::array<Pose, 10> placed{};
      for (std::size_t i = 0; i < placed.size(); ++i)
        placed[i] = survival::random_free_pose(std::span<const Pose>(placed.data(), i), kGeometry, small, rng);
      for (std::size_t i = 0; i < placed.size(); ++i) {
        REQUIRE(wall_gap(placed[i].position, small) >= 0.0);
        for (std::size_t j = i + 1; j < placed.size(); ++j)
          REQUIRE(distance(placed[i].position, placed[j].position) >= 2 * kR);
      }
    }
  }
  SECTION("with nobody placed, x and y are uniform on [r, W - r] and the heading on (-pi, pi]") {
    // Uniform on [0.11, 2.39]: mean 1.25, sd 2.28 / sqrt(12) = 0.658; with n = 20000 the mean's sd is 0.00465.
    // The heading has mean 0 and sd pi / sqrt(3) = 1.814, the mean's sd 0.0128. Allow 4 sd.
    const int n = 20000;
    double sx = 0, sy = 0, sh = 0;
    for (int i = 0; i < n; ++i) {
      const Pose p = survival::random_free_pose({}, kGeometry, kArena, rng);
      REQUIRE(wall_gap(p.position, kArena) >= 0.0);
      REQUIRE(p.heading > -kPi);
      REQUIRE(p.heading <= kPi);
      sx += p.position.x;
      sy += p.position.y;
      sh += p.heading;
    }
    CHECK(sx / n == Approx(1.25).margin(4 * 0.00465));
    CHECK(sy / n == Approx(1.25).margin(4 * 0.00465));
    CHECK(sh / n == Approx(0.0).margin(4 * 0.0128));
  }
  SECTION("a full arena is a clear error") {
    // A 0.5 m x 0.5 m arena: centres lie in [0.11, 0.39]^2, whose diagonal is 0.396 m, so after one robot in a
    // corner (0.11, 0.11) the only candidates 0.22 m away are near the opposite corners, and after robots in
    // all four corners (0.28 m apart) no position is 0.22 m from all of them.
    ArenaConfig tiny;
    tiny.width = 0.5;
    tiny.height = 0.5;
    const std::array<Pose, 4> corners{Pose{{0.11, 0.11}, 0}, Pose{{0.39, 0.11}, 0}, Pose{{0.11, 0.39}, 0},
                                      Pose{{0.39, 0.39}, 0}};
    CHECK_THROWS_AS(survival::random_free_pose(corners, kGeometry, tiny, rng, 1000), std::runtime_error);
  }
}

TEST_CASE("invalid arena and geometry parameters are rejected with a named error") {
  const auto rejects = [](ArenaConfig arena, RobotGeometry geometry, const char* name) {
    try {
      survival::validate(arena, geometry);
      FAIL("accepted an invalid " << name);
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains(name));
    }
  };
  CHECK_NOTHROW(survival::validate(ArenaConfig{}, RobotGeometry{}));
  ArenaConfig a;
  a.width = 0.2;  // smaller than the 0.22 m diameter
  rejects(a, {}, "width");
  a = {};
  a.height = std::nan("");
  rejects(a, {}, "height");
  a = {};
  a.step_seconds = 0.0;
  rejects(a, {}, "step_seconds");
  a = {};
  a.contact_tolerance = -1e-12;
  rejects(a, {}, "contact_tolerance");
  a = {};
  a.contact_bisection_iterations = 0;
  rejects(a, {}, "contact_bisection_iterations");
  a = ArenaConfig{};
  a.contacts = static_cast<survival::ContactModel>(3);
  rejects(a, {}, "contacts");
  RobotGeometry g;
  g.body_radius = 0.0;
  rejects({}, g, "body_radius");
  g = {};
  g.wheel_base = -0.12;
  rejects({}, g, "wheel_base");
  embevo::Rng rng(1);
  a = {};
  a.width = 0.1;
  CHECK_THROWS_AS(survival::random_free_pose({}, kGeometry, a, rng), std::invalid_argument);
}
