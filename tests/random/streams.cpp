// Named random streams (include/embevo/random/streams.hpp): domain tags by FNV-1a, the documented derivation, and
// no shared seed between two domains for the same seed and index.
#include <embevo/random/streams.hpp>

#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <set>

using embevo::StreamDomain;

TEST_CASE("a domain's tag is the FNV-1a hash of its name") {
  // The published FNV-1a 64 values: the empty string gives the offset basis, "a" 0xAF63DC4C8601EC8C.
  STATIC_REQUIRE(embevo::stream_domain("").tag == 0xCBF29CE484222325ULL);
  STATIC_REQUIRE(embevo::stream_domain("a").tag == 0xAF63DC4C8601EC8CULL);
  // Computed apart from the library (a few lines of Python of FNV-1a).
  CHECK(embevo::stream_domain("embevo.evolution.robot").tag == 0xAC4849A307B1411CULL);
  CHECK_FALSE(embevo::stream_domain("x") == embevo::stream_domain("y"));
}

TEST_CASE("stream_seed is derive_seed of the domain's tag, then of the index") {
  const StreamDomain d = embevo::stream_domain("test.domain");
  for (const std::uint64_t seed : {0ULL, 1ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    for (const std::uint64_t index : {0ULL, 3ULL, 1ULL << 40}) {
      CHECK(embevo::stream_seed(seed, d, index) == embevo::derive_seed(embevo::derive_seed(seed, d.tag), index));
    }
  }
  CHECK(embevo::stream_seed(9, d) == embevo::stream_seed(9, d, 0));
}

TEST_CASE("two domains never share a seed for the same seed and index; nor do they within 2 x 8 x 1000 seeds") {
  // A world and a scheduler given the same seed, each deriving its robots' engines in its own domain.
  const StreamDomain world = embevo::stream_domain("some.world.robot");
  const StreamDomain scheduler = embevo::stream_domain("embevo.evolution.robot");
  std::set<std::uint64_t> seen;
  int pairs = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    for (std::uint64_t r = 0; r < 1000; ++r) {
      const std::uint64_t a = embevo::stream_seed(seed, world, r);
      const std::uint64_t b = embevo::stream_seed(seed, scheduler, r);
      REQUIRE(a != b);
      seen.insert(a);
      seen.insert(b);
      pairs += 2;
    }
  }
  CHECK(seen.size() == static_cast<std::size_t>(pairs));
}

TEST_CASE("a world that derives its robots' engines in a domain never gets the scheduler's, derive_seed(seed, r)") {
  // The workaround for the known collision (docs/random.md#known-collision): the scheduler's robot r engine is
  // derive_seed(seed, r) (evolution/streams.hpp); a world of your own that derives its robots' engines in a domain
  // gets other engines even from the scheduler's own seed.
  const StreamDomain world = embevo::stream_domain("my_world.robot");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    for (std::uint64_t r = 0; r < 64; ++r) {
      REQUIRE(embevo::stream_seed(seed, world, r) != embevo::derive_seed(seed, r));
    }
  }
}
