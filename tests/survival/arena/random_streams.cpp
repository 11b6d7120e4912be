// The survival example's named streams (examples/survival/arena/random_streams.hpp): every domain distinct (and
// distinct from the scheduler's), the documented derivations, and no shared engine between the arena and the
// scheduler even when both get the same seed.
#include "survival/arena/random_streams.hpp"

#include <embevo/evolution/streams.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <set>

namespace s = survival::streams;

TEST_CASE("the survival streams are ten distinct domains with the scheduler's") {
  const std::array<embevo::StreamDomain, 10> domains{s::run,           s::world,          s::evolution,
                                                     s::arena_robot,   s::arena_layout,   s::transfer_phase2,
                                                     s::transfer_trial, s::lifetime,      embevo::evolution_streams::robot,
                                                     embevo::evolution_streams::global};
  std::set<std::uint64_t> tags;
  for (const auto& d : domains) tags.insert(d.tag);
  CHECK(tags.size() == domains.size());
}

TEST_CASE("the derivations are the documented ones") {
  const std::uint64_t master = 1;
  const std::uint64_t run3 = survival::run_seed(master, 3);
  CHECK(run3 == embevo::stream_seed(master, embevo::stream_domain("survival.run"), 3));
  CHECK(survival::world_seed(run3) == embevo::stream_seed(run3, embevo::stream_domain("survival.world")));
  CHECK(survival::evolution_seed(run3) == embevo::stream_seed(run3, embevo::stream_domain("survival.evolution")));
  CHECK(survival::arena_robot_seed(42, 2) == embevo::stream_seed(42, embevo::stream_domain("survival.arena.robot"), 2));
  CHECK(survival::arena_layout_seed(42) == embevo::stream_seed(42, embevo::stream_domain("survival.arena.layout")));
  CHECK(survival::transfer_phase2_seed(run3) ==
        embevo::stream_seed(run3, embevo::stream_domain("survival.transfer.phase2")));
  CHECK(survival::transfer_trial_seed(run3, 7) ==
        embevo::stream_seed(run3, embevo::stream_domain("survival.transfer.trial"), 7));
  CHECK(survival::lifetime_seed(master, 5) == embevo::stream_seed(master, embevo::stream_domain("survival.lifetime"), 5));
}

TEST_CASE("an arena and a scheduler given one seed never share an engine") {
  // Before the domains, both derived robot r's engine as derive_seed(seed, r): the same stream.
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    for (int r = 0; r < 8; ++r) {
      REQUIRE(survival::arena_robot_seed(seed, r) != embevo::evolution_streams::robot_seed(seed, r));
      REQUIRE(survival::arena_layout_seed(seed) != embevo::evolution_streams::global_seed(seed));
    }
  }
  // Within a run the world and the scheduler get seeds of their own anyway.
  const std::uint64_t run = survival::run_seed(1, 0);
  CHECK(survival::world_seed(run) != survival::evolution_seed(run));
  CHECK(survival::transfer_phase2_seed(run) != run);
}
