// The survival example's random streams, all in one place (the library's scheduler names its own:
// embevo/evolution/streams.hpp). This header sits in arena/, the lowest layer, because the arena derives its own
// streams from its seed. Each stream is derive_seed(parent, index) with the index named below: the derivations the
// programs have always used, so every seed gives the outputs it gave before (docs/RESULTS.md was made with them).
//
//   master seed (--seed)
//   └─ run k                    run_seed(master, k)       = derive_seed(master, k)      (survival, transfer, scene)
//      ├─ the world             world_seed(run)           = derive_seed(run, 0)  -> Arena(setup, seed):
//      │                          robot r's engine   arena_robot_seed(seed, r) = derive_seed(seed, r): its camera's
//      │                                             noise; the survival agents on robot r draw their actions from it
//      │                          the arena's engine arena_layout_seed(seed) = derive_seed(seed, kMaxRobots): initial
//      │                                             poses, pack placement and relocation, each step's movement,
//      │                                             capture and mating orders
//      ├─ the scheduler         evolution_seed(run)       = derive_seed(run, 1)  -> EmbodiedEvolution
//      │                                                    (embevo::evolution_streams: derive_seed(seed, r), 2^32)
//      ├─ transfer's phase 2    transfer_phase2_seed(run) = derive_seed(run, 2): a run seed of its own (world and
//      │                                                    scheduler as above)
//      └─ transfer's trial t    transfer_trial_seed(run, t) = derive_seed(derive_seed(run, 3), t): the world of
//                                                    test lifetime t (with and without shaping)
//   learning_curves' trial k    lifetime_seed(master, k)  = derive_seed(master, k): the world of one lifetime
//   bounds' lifetime l          lifetime_seed(master, l): the world of one controlled lifetime
//
// KNOWN COLLISION (docs/random.md#known-collision): arena_robot_seed(seed, r) is derive_seed(seed, r), and so is the
// scheduler's robot r engine (embevo::evolution_streams::robot_seed). An Arena (or SurvivalWorld) and an
// EmbodiedEvolution given the SAME seed therefore draw identical numbers on robot r (camera noise and actions
// against time-sharing orders and reproduction). The programs here never do it: a run gives the world
// derive_seed(run, 0) and the scheduler derive_seed(run, 1). Code of your own must do the same (world_seed and
// evolution_seed). Likewise lifetime_seed(master, k) equals run_seed(master, k); the programs that use them are
// separate. Domain-separated seeds (embevo::stream_seed, one domain per stream) are planned for the next change that
// regenerates the outputs (issue 14); that version of this header is in git history (commit a383989).
#pragma once

#include "survival/arena/motion.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <cstdint>

namespace survival {

// The indices of the streams above, each under its parent seed.
namespace streams {
inline constexpr std::uint64_t world = 0;            // under a run seed
inline constexpr std::uint64_t evolution = 1;        // under a run seed
inline constexpr std::uint64_t transfer_phase2 = 2;  // under a run seed
inline constexpr std::uint64_t transfer_trial = 3;   // under a run seed, then the trial
inline constexpr std::uint64_t arena_layout = kMaxRobots;  // under an arena seed, past every robot index r
}  // namespace streams

// Run k's own seed: a run depends on (master, k) only, whatever the thread count and order.
[[nodiscard]] constexpr std::uint64_t run_seed(std::uint64_t master, int run) noexcept {
  return embevo::derive_seed(master, static_cast<std::uint64_t>(run));
}
// A run's world (arena) seed and its scheduler's seed.
[[nodiscard]] constexpr std::uint64_t world_seed(std::uint64_t run_seed_value) noexcept {
  return embevo::derive_seed(run_seed_value, streams::world);
}
[[nodiscard]] constexpr std::uint64_t evolution_seed(std::uint64_t run_seed_value) noexcept {
  return embevo::derive_seed(run_seed_value, streams::evolution);
}
// Robot r's engine seed and the arena's own, under an arena's seed (r < kMaxRobots).
[[nodiscard]] constexpr std::uint64_t arena_robot_seed(std::uint64_t arena_seed, int r) noexcept {
  return embevo::derive_seed(arena_seed, static_cast<std::uint64_t>(r));
}
[[nodiscard]] constexpr std::uint64_t arena_layout_seed(std::uint64_t arena_seed) noexcept {
  return embevo::derive_seed(arena_seed, streams::arena_layout);
}
// Transfer (Section 5): the run seed of phase 2, and the world seed of test lifetime `trial`.
[[nodiscard]] constexpr std::uint64_t transfer_phase2_seed(std::uint64_t run_seed_value) noexcept {
  return embevo::derive_seed(run_seed_value, streams::transfer_phase2);
}
[[nodiscard]] constexpr std::uint64_t transfer_trial_seed(std::uint64_t run_seed_value, int trial) noexcept {
  return embevo::derive_seed(embevo::derive_seed(run_seed_value, streams::transfer_trial),
                             static_cast<std::uint64_t>(trial));
}
// The world seed of lifetime k of a program that runs single lifetimes (learning_curves, bounds).
[[nodiscard]] constexpr std::uint64_t lifetime_seed(std::uint64_t master, int k) noexcept {
  return embevo::derive_seed(master, static_cast<std::uint64_t>(k));
}

}  // namespace survival
