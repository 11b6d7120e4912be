// The scheduler's random streams (embodied_evolution.hpp), all in one place. From the seed given to
// EmbodiedEvolution:
//   robot r's engine  stream_seed(seed, evolution_streams::robot, r): its time-sharing orders (Algorithm 1 line 9),
//                     ReprodCond() (line 13), GenOps() (line 14) and its selection from O with the random fill
//                     (lines 19-21);
//   the global engine stream_seed(seed, evolution_streams::global): the initial genotypes (line 1, robot-major) and
//                     the centralized selection (Section 3.6).
// Each is its own domain (random/streams.hpp), so a world that derives its robots' streams from the same seed in
// its own domain never gets the scheduler's.
#pragma once

#include <embevo/random/streams.hpp>

#include <cstdint>

namespace embevo::evolution_streams {

inline constexpr StreamDomain robot = stream_domain("embevo.evolution.robot");
inline constexpr StreamDomain global = stream_domain("embevo.evolution.global");

// Robot r's engine seed, and the global engine's, under the scheduler's seed.
[[nodiscard]] constexpr std::uint64_t robot_seed(std::uint64_t seed, int r) noexcept {
  return stream_seed(seed, robot, static_cast<std::uint64_t>(r));
}
[[nodiscard]] constexpr std::uint64_t global_seed(std::uint64_t seed) noexcept { return stream_seed(seed, global); }

}  // namespace embevo::evolution_streams
