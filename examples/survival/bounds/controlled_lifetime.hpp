// One lifetime of the survival arena under hand-written controllers (controllers.hpp): every robot runs the
// same controller for N_ts x T_ts steps (1200 with the paper's settings), with the task's energy, rewards and
// post-mating cooldown (Sections 3.3-3.4), and no learning. A robot whose energy falls below 0 stops (it stands
// still, shows no LED and answers nobody, as an idle robot does).
#pragma once

#include "survival/arena/arena.hpp"
#include "survival/arena/mating.hpp"
#include "survival/bounds/controllers.hpp"
#include "survival/config/survival_config.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <variant>
#include <vector>

namespace survival::bounds {

// What one robot did in one lifetime.
struct RobotTally {
  int captures = 0;
  int matings = 0;
  int steps_alive = 0;
  int blocked_moves = 0;  // steps whose translating action moved the robot less than half its free distance
};

// Runs one lifetime of `steps` steps with every robot under its own copy of `controller`, from a fresh arena
// drawn from `seed`. The controllers' random draws come from each robot's stream (Arena::robot_rng).
inline std::vector<RobotTally> controlled_lifetime(const SurvivalConfig& config, const AnyController& controller,
                                                   int steps, std::uint64_t seed) {
  Arena arena(arena_setup(config), seed);
  const int n = arena.num_robots();
  const auto count = static_cast<std::size_t>(n);
  std::vector<AnyController> controllers(count, controller);
  std::vector<MatingCooldown> cooldowns(count, MatingCooldown(config.task.mating_cooldown_steps));
  std::vector<double> energy(count, config.evolution.initial_energy);
  std::vector<RobotTally> tally(count);
  std::array<CommandArc, forage::count> forage_arcs{};
  std::array<CommandArc, kMatingActions> mating_arcs{};
  std::array<double, kMatingActions> mating_reach{};
  std::array<double, forage::count> forage_reach{};
  for (std::size_t a = 0; a < forage_arcs.size(); ++a) {
    const auto& w = config.task.foraging_actions[a];
    forage_arcs[a] = arena.arc(WheelCommand{w[0], w[1]});
    forage_reach[a] = std::abs(forage_arcs[a].distance);
  }
  for (std::size_t a = 0; a < mating_arcs.size(); ++a) {
    const auto& w = config.task.mating_actions[a];
    mating_arcs[a] = arena.arc(WheelCommand{w[0], w[1]});
    mating_reach[a] = std::abs(mating_arcs[a].distance);
  }
  std::vector<double> reach(count, 0.0);
  for (int t = 0; t < steps; ++t) {
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      reach[i] = 0.0;
      if (energy[i] < 0.0) continue;  // dead: the arena's idle default
      const bool cooling = cooldowns[i].active();
      const RobotStatus status{energy[i], cooling};
      const Choice c = std::visit(
          [&](auto& ctl) { return ctl.choose(arena, r, status, arena.robot_rng(r)); }, controllers[i]);
      const bool receptive = !cooling || config.task.cooldown_answers;
      if (c.mating) {
        const bool initiate = c.action == kMatingAction && !cooling;
        arena.command(r, mating_arcs[static_cast<std::size_t>(c.action)], false, initiate, receptive);
        reach[i] = mating_reach[static_cast<std::size_t>(c.action)];
      } else {
        arena.command(r, forage_arcs[static_cast<std::size_t>(c.action)], true, false, receptive);
        reach[i] = forage_reach[static_cast<std::size_t>(c.action)];
      }
    }
    std::array<Pose, kMaxRobots> before{};
    std::copy(arena.poses().begin(), arena.poses().end(), before.begin());
    arena.move();
    arena.resolve_events();
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      if (energy[i] < 0.0) {
        arena.set_tail_led(r, false);
        continue;
      }
      const int captured = arena.captured(r);
      const bool mated = arena.partner(r) >= 0;
      cooldowns[i].end_of_step(mated, captured > 0);
      energy[i] = std::min(energy[i] - config.task.energy_per_step + config.task.battery_energy * captured,
                           config.evolution.max_energy);
      tally[i].captures += captured;
      tally[i].matings += mated ? 1 : 0;
      tally[i].steps_alive = t + 1;
      if (reach[i] > 0.0 && (arena.poses()[i].position - before[i].position).norm() < 0.5 * reach[i]) {
        ++tally[i].blocked_moves;
      }
      arena.set_tail_led(r, !cooldowns[i].active() && energy[i] >= 0.0);
    }
    arena.sense();
  }
  return tally;
}

}  // namespace survival::bounds
