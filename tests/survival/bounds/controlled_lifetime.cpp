// One lifetime of the arena under hand-written controllers (examples/survival/bounds/controlled_lifetime.hpp):
// the task's energy and death, determinism, and that the oracles beat chance.
#include "survival/bounds/controlled_lifetime.hpp"

#include "survival/bounds/controllers.hpp"
#include "survival/config/survival_config.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>

using namespace survival;
using namespace survival::bounds;

TEST_CASE("bounds: without packs every robot dies in its 401st step (E_init 400, -1 per step, death at E < 0)") {
  SurvivalConfig c;
  c.batteries.count = 0;
  for (const auto& t : controlled_lifetime(c, RandomForager{}, 1200, 5)) {
    CHECK(t.captures == 0);
    CHECK(t.matings == 0);
    CHECK(t.steps_alive == 401);
  }
  // With the oracle mater they still mate (no pack needed), and die all the same.
  int matings = 0;
  for (const auto& t : controlled_lifetime(c, OracleMater{}, 1200, 5)) {
    CHECK(t.steps_alive == 401);
    matings += t.matings;
  }
  CHECK(matings > 0);
}

TEST_CASE("bounds: over whole lifetimes the oracles beat the random forager, and a seed repeats (fixed seeds)") {
  const SurvivalConfig c;  // the paper's arena, four robots, 1200 steps
  const auto total = [&](const AnyController& ctl, std::uint64_t seed) {
    int captures = 0;
    int matings = 0;
    for (std::uint64_t l = 0; l < 5; ++l) {
      for (const auto& t : controlled_lifetime(c, ctl, 1200, embevo::derive_seed(seed, l))) {
        captures += t.captures;
        matings += t.matings;
        REQUIRE(t.steps_alive <= 1200);
      }
    }
    return std::array<int, 2>{captures, matings};
  };
  const auto random = total(RandomForager{}, 11);
  const auto oracle = total(OracleForager{}, 11);
  const auto mater = total(OracleMater{}, 11);
  INFO("captures: random " << random[0] << ", oracle " << oracle[0] << "; oracle mater matings " << mater[1]);
  CHECK(oracle[0] > 5 * random[0]);
  CHECK(random[1] == 0);  // foragers never initiate
  CHECK(mater[1] > 20 * 5 * 4 / 2);  // more than 20 matings per robot-lifetime (measured: about 60)
  CHECK(total(OracleForager{}, 11) == oracle);
  CHECK(total(OracleForager{}, 12) != oracle);
}

