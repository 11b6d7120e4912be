// The scheduler's named streams (include/embevo/evolution/streams.hpp): the documented derivation, and that a
// run's engines follow it (robot r's time-sharing order, the initial genotypes).
#include <embevo/evolution/streams.hpp>

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/random/distributions.hpp>

#include "support/mock_world.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <numeric>

TEST_CASE("the scheduler's engines: robot r in domain embevo.evolution.robot, the global one in .global") {
  CHECK(embevo::evolution_streams::robot == embevo::stream_domain("embevo.evolution.robot"));
  CHECK(embevo::evolution_streams::global == embevo::stream_domain("embevo.evolution.global"));
  CHECK(embevo::evolution_streams::robot_seed(7, 2) ==
        embevo::stream_seed(7, embevo::stream_domain("embevo.evolution.robot"), 2));
  CHECK(embevo::evolution_streams::global_seed(7) ==
        embevo::stream_seed(7, embevo::stream_domain("embevo.evolution.global"), 0));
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
  embevo::Rng global(embevo::evolution_streams::global_seed(seed));
  for (const embevo::Genotype& g : evo.population()) CHECK(g == layout.random(global));
  // Line 9: robot r's first round is a shuffle of its 4 agents by robot r's engine; its first agent controls now.
  for (int r = 0; r < 2; ++r) {
    embevo::Rng engine(embevo::evolution_streams::robot_seed(seed, r));
    std::array<int, 4> order{};
    std::iota(order.begin(), order.end(), 0);
    embevo::shuffle(order.begin(), order.end(), engine);
    CHECK(evo.controlling_agent(r) == order[0]);
  }
}
