// The hand-written controllers of the bounds program (examples/survival/bounds/controllers.hpp) on hand-placed
// scenes: what each one chooses, and that the oracles beat chance.
#include "survival/bounds/controllers.hpp"

#include "survival/arena/arena.hpp"
#include "survival/config/survival_config.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <variant>

using namespace survival;
using namespace survival::bounds;

namespace {

constexpr double pi = std::numbers::pi;

SurvivalConfig exact(int robots) {
  SurvivalConfig c;
  c.robots = robots;
  c.vision.angle_noise_sd = 0.0;
  c.vision.distance_noise_sd = 0.0;
  return c;
}

// Every pack but the first `keep` in a row along the top wall, far from the scenes below.
void park(Arena& arena, int keep) {
  for (int k = keep; k < arena.batteries().count(); ++k) {
    arena.mutable_batteries().set_position(k, {0.1 + 0.1 * k, 2.45});
  }
}

// Runs robot 0 under `ctl` (the others stand still) until it captures; returns the step of the capture, or -1.
template <class Controller>
int steps_to_capture(Arena& arena, Controller& ctl, int limit) {
  const auto forage_arcs = [&] {
    std::array<CommandArc, forage::count> arcs{};
    const TaskConfig task;
    for (std::size_t a = 0; a < arcs.size(); ++a) {
      arcs[a] = arena.arc(WheelCommand{task.foraging_actions[a][0], task.foraging_actions[a][1]});
    }
    return arcs;
  }();
  embevo::Rng rng(1);
  for (int t = 1; t <= limit; ++t) {
    const Choice c = ctl.choose(arena, 0, RobotStatus{400.0, false}, rng);
    REQUIRE_FALSE(c.mating);
    arena.command(0, forage_arcs[static_cast<std::size_t>(c.action)], true, false, true);
    arena.move();
    arena.resolve_events();
    arena.sense();
    if (arena.captured(0) > 0) return t;
  }
  return -1;
}

}  // namespace

TEST_CASE("bounds: steering with the five foraging actions by the target's angle") {
  CHECK(survival::bounds::detail::steer(0.0) == forage::ahead);
  CHECK(survival::bounds::detail::steer(7.9 * pi / 180) == forage::ahead);
  CHECK(survival::bounds::detail::steer(20.0 * pi / 180) == forage::veer_left);
  CHECK(survival::bounds::detail::steer(-20.0 * pi / 180) == forage::veer_right);
  CHECK(survival::bounds::detail::steer(40.0 * pi / 180) == forage::spin_left);
  CHECK(survival::bounds::detail::steer(-40.0 * pi / 180) == forage::spin_right);
}

TEST_CASE("bounds: the oracle forager looks one step ahead: a pack beside it is reached by turning in place") {
  // Robot 0 at (1, 1) facing +x, wheel base 0.09 m; a pack at (1, 1.15), 90 deg to its left. The turn in place
  // (-167, 167) turns 0.334 / 0.09 * 0.24 = 0.8907 rad: the jaw goes to (1.0692, 1.0855), 0.0946 m from the
  // pack at a bearing of 1.500 rad, so 0.0946 / 0.06 + 1.500 / 0.8907 = 3.261 steps are left. The gentle left
  // turn (167, 250) leaves 5.841 (jaw at (1.1569, 1.0297), 0.1977 m, 2.266 rad), the straight move 6.494.
  SurvivalConfig c = exact(1);
  c.robot.wheel_base = 0.09;
  Arena arena(arena_setup(c), 3);
  arena.mutable_poses()[0] = {{1.0, 1.0}, 0.0};
  park(arena, 1);
  arena.mutable_batteries().set_position(0, {1.0, 1.15});
  arena.refresh_senses();
  OracleForager oracle(c.task);
  const Pose spun{{1.0, 1.0}, 0.334 / 0.09 * 0.24};
  CHECK(oracle.steps_to(spun, {1.0, 1.15}, arena.setup()) == Approx(3.261).margin(2e-3));
  embevo::Rng rng(1);
  CHECK(oracle.choose(arena, 0, RobotStatus{400.0, false}, rng).action == forage::spin_left);
  OracleForager fresh(c.task);
  const int steps = steps_to_capture(arena, fresh, 20);
  CHECK(steps > 0);
  CHECK(steps <= 4);
}

TEST_CASE("bounds: the oracle forager drives straight to a pack ahead and captures it in the predicted step") {
  // Robot 0 at (1, 1) facing +x: its jaw is at (1.11, 1). A pack at (1.45, 1) is 0.34 m from the jaw; each
  // (250, 250) step closes 0.06 m, and the capture needs the jaw within 0.11 m: after k steps the distance is
  // 0.34 - 0.06 k <= 0.11 for k >= 3.83, so the capture comes in step 4.
  Arena arena(arena_setup(exact(1)), 3);
  arena.mutable_poses()[0] = {{1.0, 1.0}, 0.0};
  park(arena, 1);
  arena.mutable_batteries().set_position(0, {1.45, 1.0});
  arena.refresh_senses();
  OracleForager oracle;
  CHECK(steps_to_capture(arena, oracle, 50) == 4);
}

TEST_CASE("bounds: the oracle forager heads for the pack no other robot is nearer to") {
  // Robot 0 at (1, 1), robot 1 at (1.5, 1.6). Pack A at (1.3, 1.5) is nearest robot 0's jaw (0.52 m) but
  // robot 1's jaw (facing -x, at (1.39, 1.6)) is 0.13 m from it; pack B at (0.6, 1.0) is robot 0's (0.51 m
  // behind it; robot 1 is farther).
  Arena arena(arena_setup(exact(2)), 4);
  arena.mutable_poses()[0] = {{1.0, 1.0}, pi / 2};
  arena.mutable_poses()[1] = {{1.5, 1.6}, pi};
  park(arena, 2);
  arena.mutable_batteries().set_position(0, {1.3, 1.5});
  arena.mutable_batteries().set_position(1, {0.6, 1.0});
  arena.refresh_senses();
  const Vec2 t = OracleForager::target(arena, 0);
  CHECK(t.x == 0.6);
  CHECK(t.y == 1.0);
  // Robot 1's own target is pack A.
  CHECK(OracleForager::target(arena, 1).x == 1.3);
}

TEST_CASE("bounds: the camera forager turns towards a seen pack and, with memory, to the side it vanished") {
  Arena arena(arena_setup(exact(1)), 5);
  arena.mutable_poses()[0] = {{1.0, 1.0}, 0.0};
  park(arena, 1);
  // 40 degrees to the left of the camera (at (1.08, 1)), 0.5 m away.
  arena.mutable_batteries().set_position(0, {1.08 + 0.5 * std::cos(0.698), 1.0 + 0.5 * std::sin(0.698)});
  arena.refresh_senses();
  REQUIRE(arena.percept(0).battery.visible);
  embevo::Rng rng(1);
  CameraForager camera(true, false, 0.0);
  CHECK(camera.choose(arena, 0, {}, rng).action == forage::spin_left);
  // The pack vanishes (parked) right after being seen on the right: memory says turn right, no memory turns left.
  arena.mutable_batteries().set_position(0, {1.08 + 0.5 * std::cos(-0.3), 1.0 + 0.5 * std::sin(-0.3)});
  arena.refresh_senses();
  park(arena, 0);
  arena.refresh_senses();
  REQUIRE_FALSE(arena.percept(0).battery.visible);
  CHECK(camera.choose(arena, 0, {}, rng).action == forage::spin_right);
  CameraForager memoryless(false, false, 0.0);
  CHECK(memoryless.choose(arena, 0, {}, rng).action == forage::spin_left);
}

TEST_CASE("bounds: a camera forager with the escape turns away after a blocked step") {
  // Facing the right wall in contact, nothing in view (memory: never seen): it drives ahead, does not move,
  // and then turns in place for three steps.
  Arena arena(arena_setup(exact(1)), 6);
  arena.mutable_poses()[0] = {{2.39, 1.0}, 0.0};
  park(arena, 0);
  // Nothing in view for longer than the memory (3 steps): whatever the random initial pose saw is forgotten.
  for (int k = 0; k <= TargetMemory::paper_memory_length; ++k) arena.refresh_senses();
  REQUIRE_FALSE(arena.percept(0).battery.visible);
  REQUIRE(arena.battery_memory(0).special_state() == not_visible::not_seen);
  CameraForager camera(true, true, 0.0);
  embevo::Rng rng(1);
  CHECK(camera.choose(arena, 0, {}, rng).action == forage::ahead);
  // The arena did not move it (the wall): the next three choices turn in place.
  for (int k = 0; k < 3; ++k) CHECK(camera.choose(arena, 0, {}, rng).action == forage::spin_left);
  CHECK(camera.choose(arena, 0, {}, rng).action == forage::ahead);
  // Without the escape it keeps pushing.
  CameraForager stubborn(true, false, 0.0);
  for (int k = 0; k < 5; ++k) CHECK(stubborn.choose(arena, 0, {}, rng).action == forage::ahead);
}

TEST_CASE("bounds: the oracle mater initiates at once when both are in each other's infrared cone") {
  // Face to face 0.5 m apart (both ports inside the other's 1 m / 30 degree cone).
  Arena arena(arena_setup(exact(2)), 7);
  arena.mutable_poses()[0] = {{1.0, 1.25}, 0.0};
  arena.mutable_poses()[1] = {{1.5, 1.25}, pi};
  arena.refresh_senses();
  OracleMater mater;
  embevo::Rng rng(1);
  const Choice c = mater.choose(arena, 0, RobotStatus{400.0, false}, rng);
  CHECK(c.mating);
  CHECK(c.action == kMatingAction);
  // In the cooldown, or low on energy, it forages.
  CHECK_FALSE(mater.choose(arena, 0, RobotStatus{400.0, true}, rng).mating);
  CHECK_FALSE(mater.choose(arena, 0, RobotStatus{100.0, false}, rng).mating);
  // Back to back, it turns (a movement action, not the mating action).
  arena.mutable_poses()[1] = {{1.5, 1.25}, 0.0};
  arena.mutable_poses()[0] = {{1.0, 1.25}, pi};
  arena.refresh_senses();
  const Choice turn = mater.choose(arena, 0, RobotStatus{400.0, false}, rng);
  CHECK(turn.mating);
  CHECK(turn.action != kMatingAction);
}

TEST_CASE("bounds: controllers by name; an unknown name is one clear error") {
  const TaskConfig task;
  for (const auto& named : kControllers) CHECK_NOTHROW(make_controller(named.name, task));
  CHECK(std::holds_alternative<OracleMater>(make_controller("oracle_mater", task)));
  CHECK_THROWS_WITH(make_controller("psychic", task), Catch::Contains("psychic") && Catch::Contains("oracle_forager"));
}
