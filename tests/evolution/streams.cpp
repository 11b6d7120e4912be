// The scheduler's named streams (include/embevo/evolution/streams.hpp): the documented derivation against known
// answers, and that a run's engines follow it (robot r's time-sharing order, the initial genotypes).
#include <embevo/evolution/streams.hpp>

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include "support/mock_world.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <numeric>

TEST_CASE("the scheduler's engines: robot r is derive_seed(seed, r), the global one derive_seed(seed, 2^32)") {
  // Known answers computed apart from the library (SplitMix64 and derive_seed in a few lines of Python).
  STATIC_REQUIRE(embevo::evolution_streams::global_index == 4294967296ULL);
  CHECK(embevo::evolution_streams::robot_seed(7, 2) == 0xA503EF88E857D4C3ULL);
  CHECK(embevo::evolution_streams::global_seed(7) == 0x532807999D65E475ULL);
  // The same derivation through the library's derive_seed, for more seeds and robots.
  for (const std::uint64_t seed : {0ULL, 31ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    for (int r = 0; r < 16; ++r) {
      CHECK(embevo::evolution_streams::robot_seed(seed, r) == embevo::derive_seed(seed, static_cast<std::uint64_t>(r)));
    }
    CHECK(embevo::evolution_streams::global_seed(seed) == embevo::derive_seed(seed, 4294967296ULL));
  }
  CHECK(embevo::evolution_streams::robot_seed(7, 0) != embevo::evolution_streams::global_seed(7));
}

TEST_CASE("EmbodiedEvolution draws from those engines: initial genotypes and the first time-sharing orders") {
  embevo::GenotypeLayout layout;
  layout.add("g", 2, embevo::UniformInit{0.0, 1.0});
  embevo::EmbodiedEvolutionConfig c;
  c.num_virtual_agents = 4;
  mock::World world(2);
  const std::uint64_t seed = 31;
  embevo::EmbodiedEvolution<mock::World> evo(world, layout, c, seed);
  // Algorithm 1 line 1: 2 x 4 genotypes, robot-major, from the global engine.
  embevo::Rng global(embevo::derive_seed(seed, std::uint64_t{1} << 32));
  for (const embevo::Genotype& g : evo.population()) CHECK(g == layout.random(global));
  // Line 9: robot r's first round is a shuffle of its 4 agents by robot r's engine; its first agent controls now.
  for (int r = 0; r < 2; ++r) {
    embevo::Rng engine(embevo::derive_seed(seed, static_cast<std::uint64_t>(r)));
    std::array<int, 4> order{};
    std::iota(order.begin(), order.end(), 0);
    embevo::shuffle(order.begin(), order.end(), engine);
    CHECK(evo.controlling_agent(r) == order[0]);
  }
}
