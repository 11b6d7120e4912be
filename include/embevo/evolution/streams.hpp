// The scheduler's random streams (embodied_evolution.hpp), all in one place. From the seed given to
// EmbodiedEvolution:
//   robot r's engine  robot_seed(seed, r) = derive_seed(seed, r): its time-sharing orders (Algorithm 1 line 9),
//                     ReprodCond() (line 13), GenOps() (line 14) and its selection from O with the random fill
//                     (lines 19-21);
//   the global engine global_seed(seed) = derive_seed(seed, global_index = 2^32): the initial genotypes (line 1,
//                     robot-major) and the centralized selection (Section 3.6).
//
// KNOWN COLLISION (docs/random.md#known-collision): these are the derivations the scheduler has always used, kept
// so that every seed gives the outputs it gave before. They are not in a domain of their own: a world that derives
// its robots' engines as derive_seed(seed, r) (the survival arena does: survival::arena_robot_seed) draws exactly
// robot r's scheduler engine if it is given the scheduler's own seed. The survival programs never do that (the run
// gives the world and the scheduler different seeds); a program that passes one seed to both must not. The
// domain-separated derivation (stream_seed in a domain "embevo.evolution.robot" / ".global", random/streams.hpp)
// is planned for the next change that regenerates the outputs (issue 14); it is in git history, commit a383989.
#pragma once

#include <embevo/random/xoshiro256.hpp>

#include <cstdint>

namespace embevo::evolution_streams {

// The index of the global engine under the scheduler's seed: far outside any robot index.
inline constexpr std::uint64_t global_index = std::uint64_t{1} << 32;

// Robot r's engine seed under the scheduler's seed: derive_seed(seed, r) (see the known collision above).
[[nodiscard]] constexpr std::uint64_t robot_seed(std::uint64_t seed, int r) noexcept {
  return derive_seed(seed, static_cast<std::uint64_t>(r));
}
// The global engine's seed under the scheduler's seed: derive_seed(seed, global_index).
[[nodiscard]] constexpr std::uint64_t global_seed(std::uint64_t seed) noexcept {
  return derive_seed(seed, global_index);
}

}  // namespace embevo::evolution_streams
