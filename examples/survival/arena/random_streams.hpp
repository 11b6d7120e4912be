// The survival example's random streams, all in one place (the library's scheduler names its own:
// embevo/evolution/streams.hpp). Each is a domain of embevo::stream_seed (random/streams.hpp), so no two of them,
// and none of them and the scheduler's, ever give the same engine seed. This header sits in arena/, the lowest
// layer, because the arena derives its own streams from its seed.
//
//   master seed (--seed)
//   └─ run k                    run_seed(master, k)                       (survival, transfer)
//      ├─ the world             world_seed(run)     -> Arena(setup, seed):
//      │                          robot r's engine   stream_seed(seed, arena_robot, r): its camera's noise; the
//      │                                             survival agents on robot r draw their actions from it
//      │                          the arena's engine stream_seed(seed, arena_layout): initial poses, pack placement
//      │                                             and relocation, each step's movement, capture and mating
//      │                                             orders
//      ├─ the scheduler         evolution_seed(run) -> EmbodiedEvolution (embevo::evolution_streams)
//      ├─ transfer's phase 2    transfer_phase2_seed(run): a run seed of its own (world and scheduler as above)
//      └─ transfer's trial t    transfer_trial_seed(run, t): the world of test lifetime t (with and without shaping)
//   learning_curves' trial k    lifetime_seed(master, k): the world of one lifetime of saved genotypes
//   bounds' lifetime l          lifetime_seed(master, l): the world of one controlled lifetime
#pragma once

#include <embevo/random/streams.hpp>

#include <cstdint>

namespace survival {

namespace streams {
inline constexpr embevo::StreamDomain run = embevo::stream_domain("survival.run");
inline constexpr embevo::StreamDomain world = embevo::stream_domain("survival.world");
inline constexpr embevo::StreamDomain evolution = embevo::stream_domain("survival.evolution");
inline constexpr embevo::StreamDomain arena_robot = embevo::stream_domain("survival.arena.robot");
inline constexpr embevo::StreamDomain arena_layout = embevo::stream_domain("survival.arena.layout");
inline constexpr embevo::StreamDomain transfer_phase2 = embevo::stream_domain("survival.transfer.phase2");
inline constexpr embevo::StreamDomain transfer_trial = embevo::stream_domain("survival.transfer.trial");
inline constexpr embevo::StreamDomain lifetime = embevo::stream_domain("survival.lifetime");
}  // namespace streams

// Run k's own seed: a run depends on (master, k) only, whatever the thread count and order.
[[nodiscard]] constexpr std::uint64_t run_seed(std::uint64_t master, int run) noexcept {
  return embevo::stream_seed(master, streams::run, static_cast<std::uint64_t>(run));
}
// A run's world (arena) seed and its scheduler's seed.
[[nodiscard]] constexpr std::uint64_t world_seed(std::uint64_t run_seed_value) noexcept {
  return embevo::stream_seed(run_seed_value, streams::world);
}
[[nodiscard]] constexpr std::uint64_t evolution_seed(std::uint64_t run_seed_value) noexcept {
  return embevo::stream_seed(run_seed_value, streams::evolution);
}
// Robot r's engine seed and the arena's own, under an arena's seed.
[[nodiscard]] constexpr std::uint64_t arena_robot_seed(std::uint64_t arena_seed, int r) noexcept {
  return embevo::stream_seed(arena_seed, streams::arena_robot, static_cast<std::uint64_t>(r));
}
[[nodiscard]] constexpr std::uint64_t arena_layout_seed(std::uint64_t arena_seed) noexcept {
  return embevo::stream_seed(arena_seed, streams::arena_layout);
}
// Transfer (Section 5): the run seed of phase 2, and the world seed of test lifetime `trial`.
[[nodiscard]] constexpr std::uint64_t transfer_phase2_seed(std::uint64_t run_seed_value) noexcept {
  return embevo::stream_seed(run_seed_value, streams::transfer_phase2);
}
[[nodiscard]] constexpr std::uint64_t transfer_trial_seed(std::uint64_t run_seed_value, int trial) noexcept {
  return embevo::stream_seed(run_seed_value, streams::transfer_trial, static_cast<std::uint64_t>(trial));
}
// The world seed of lifetime k of a program that runs single lifetimes (learning_curves, bounds).
[[nodiscard]] constexpr std::uint64_t lifetime_seed(std::uint64_t master, int k) noexcept {
  return embevo::stream_seed(master, streams::lifetime, static_cast<std::uint64_t>(k));
}

}  // namespace survival
