#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <set>

using embevo::Xoshiro256StarStar;

TEST_CASE("xoshiro256** reproduces the reference stream from state {1, 2, 3, 4}") {
  // Computed by hand from the reference algorithm: the first output is rotl(2 * 5, 7) * 9 = 11520.
  auto rng = Xoshiro256StarStar::from_state({1, 2, 3, 4});
  CHECK(rng() == 11520ULL);
  CHECK(rng() == 0ULL);
  CHECK(rng() == 1509978240ULL);
  CHECK(rng() == 1215971899390074240ULL);
}

TEST_CASE("SplitMix64 from 0 gives the published first outputs") {
  std::uint64_t state = 0;
  CHECK(embevo::splitmix64(state) == 0xE220A8397B1DCDAFULL);
  CHECK(embevo::splitmix64(state) == 0x6E789E6AA1B965F4ULL);
}

TEST_CASE("seeding expands the seed with SplitMix64") {
  const Xoshiro256StarStar rng(0);
  CHECK(rng.state()[0] == 0xE220A8397B1DCDAFULL);
  CHECK(rng.state()[1] == 0x6E789E6AA1B965F4ULL);
}

TEST_CASE("the same seed gives the same stream, another seed another") {
  Xoshiro256StarStar a(7);
  Xoshiro256StarStar b(7);
  Xoshiro256StarStar c(8);
  int equal_to_c = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a();
    REQUIRE(x == b());
    equal_to_c += (x == c()) ? 1 : 0;
  }
  CHECK(equal_to_c == 0);
}

TEST_CASE("state() and from_state() checkpoint the engine") {
  Xoshiro256StarStar a(123);
  for (int i = 0; i < 10; ++i) a();
  auto restored = Xoshiro256StarStar::from_state(a.state());
  for (int i = 0; i < 100; ++i) REQUIRE(a() == restored());
}

TEST_CASE("split() streams are independent and deterministic") {
  Xoshiro256StarStar parent(99);
  Xoshiro256StarStar child1 = parent.split();
  Xoshiro256StarStar child2 = parent.split();
  CHECK_FALSE(child1 == child2);
  CHECK_FALSE(child2 == parent);
  // The first child continues the parent's stream from before the split.
  Xoshiro256StarStar replay(99);
  CHECK(child1() == replay());
  // The second child is the parent jumped by 2^128; draws of the two children do not collide early.
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) seen.insert(child1());
  int collisions = 0;
  for (int i = 0; i < 1000; ++i) collisions += seen.count(child2()) > 0 ? 1 : 0;
  CHECK(collisions == 0);
}

TEST_CASE("derive_seed gives distinct seeds per stream and per master") {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t master = 0; master < 20; ++master) {
    for (std::uint64_t index = 0; index < 50; ++index) seeds.insert(embevo::derive_seed(master, index));
  }
  CHECK(seeds.size() == 1000);
  CHECK(embevo::derive_seed(5, 3) == embevo::derive_seed(5, 3));
}
