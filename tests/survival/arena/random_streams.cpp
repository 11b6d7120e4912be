// The survival example's named streams (examples/survival/arena/random_streams.hpp): the documented derivations
// against known answers, the indices distinct under each parent, and the known collision with the scheduler
// (docs/random.md#known-collision) as it stands, so that the change that removes it must also change this test.
#include "survival/arena/random_streams.hpp"

#include <embevo/evolution/streams.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <set>

namespace s = survival::streams;

TEST_CASE("the stream indices: 0 to 3 under a run seed, 16 (past every robot) under an arena seed") {
  STATIC_REQUIRE(s::world == 0);
  STATIC_REQUIRE(s::evolution == 1);
  STATIC_REQUIRE(s::transfer_phase2 == 2);
  STATIC_REQUIRE(s::transfer_trial == 3);
  STATIC_REQUIRE(s::arena_layout == 16);
  STATIC_REQUIRE(s::arena_layout >= survival::kMaxRobots);
}

TEST_CASE("the derivations are the documented ones (known answers)") {
  // Computed apart from the library (SplitMix64 and derive_seed in a few lines of Python), from master seed 1.
  const std::uint64_t run3 = survival::run_seed(1, 3);
  CHECK(run3 == 0x12948FAE43799048ULL);                                     // derive_seed(1, 3)
  CHECK(survival::world_seed(run3) == 0xAD0DB94E3A9C7F34ULL);               // derive_seed(run3, 0)
  CHECK(survival::evolution_seed(run3) == 0x4A3399705645B3C7ULL);           // derive_seed(run3, 1)
  CHECK(survival::transfer_phase2_seed(run3) == 0xB23F78F123080E8CULL);     // derive_seed(run3, 2)
  CHECK(survival::transfer_trial_seed(run3, 7) == 0x37F3B5750825BEAFULL);   // derive_seed(derive_seed(run3, 3), 7)
  CHECK(survival::arena_robot_seed(42, 2) == 0x8F6ECC76132E5B97ULL);        // derive_seed(42, 2)
  CHECK(survival::arena_layout_seed(42) == 0x4B6F56B842796BB9ULL);          // derive_seed(42, 16)
  CHECK(survival::lifetime_seed(1, 5) == 0x2B58A161B1C17AFCULL);            // derive_seed(1, 5)
}

TEST_CASE("the derivations through the library's derive_seed, for more seeds") {
  for (const std::uint64_t master : {0ULL, 3ULL, 2011ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    for (int k = 0; k < 4; ++k) {
      const auto ku = static_cast<std::uint64_t>(k);
      const std::uint64_t run = embevo::derive_seed(master, ku);
      CHECK(survival::run_seed(master, k) == run);
      CHECK(survival::lifetime_seed(master, k) == run);
      CHECK(survival::world_seed(run) == embevo::derive_seed(run, 0));
      CHECK(survival::evolution_seed(run) == embevo::derive_seed(run, 1));
      CHECK(survival::transfer_phase2_seed(run) == embevo::derive_seed(run, 2));
      CHECK(survival::transfer_trial_seed(run, k) == embevo::derive_seed(embevo::derive_seed(run, 3), ku));
      CHECK(survival::arena_robot_seed(master, k) == embevo::derive_seed(master, ku));
      CHECK(survival::arena_layout_seed(master) == embevo::derive_seed(master, 16));
    }
  }
}

TEST_CASE("a run's streams are distinct: world, scheduler, phase 2, trials, and an arena's robots and layout") {
  const std::uint64_t run = survival::run_seed(1, 0);
  std::set<std::uint64_t> seeds{run, survival::world_seed(run), survival::evolution_seed(run),
                                survival::transfer_phase2_seed(run)};
  for (int t = 0; t < 10; ++t) seeds.insert(survival::transfer_trial_seed(run, t));
  CHECK(seeds.size() == 14);
  const std::uint64_t world = survival::world_seed(run);
  std::set<std::uint64_t> arena{survival::arena_layout_seed(world)};
  for (int r = 0; r < static_cast<int>(survival::kMaxRobots); ++r) arena.insert(survival::arena_robot_seed(world, r));
  CHECK(arena.size() == survival::kMaxRobots + 1);
}

TEST_CASE("the known collision: an arena and a scheduler given the same seed share robot r's engine") {
  // Documented in random_streams.hpp and docs/random.md; the programs avoid it by giving the world and the
  // scheduler different seeds (world_seed, evolution_seed), which never share an engine here.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    for (int r = 0; r < 4; ++r) {
      CHECK(survival::arena_robot_seed(seed, r) == embevo::evolution_streams::robot_seed(seed, r));
    }
  }
  const std::uint64_t run = survival::run_seed(1, 0);
  const std::uint64_t world = survival::world_seed(run);
  const std::uint64_t scheduler = survival::evolution_seed(run);
  std::set<std::uint64_t> engines{survival::arena_layout_seed(world),
                                  embevo::evolution_streams::global_seed(scheduler)};
  for (int r = 0; r < 4; ++r) {
    engines.insert(survival::arena_robot_seed(world, r));
    engines.insert(embevo::evolution_streams::robot_seed(scheduler, r));
  }
  CHECK(engines.size() == 10);
}
