#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <set>

using embevo::Xoshiro256StarStar;

namespace {

// xoshiro256's state transition is linear over GF(2): a 256 x 256 bit matrix, stored as its 256 columns (the
// image of each unit state), each column a 256-bit state.
using State = Xoshiro256StarStar::State;
using Matrix = std::array<State, 256>;

State unit(int bit) {
  State s{};
  s[static_cast<std::size_t>(bit / 64)] = std::uint64_t{1} << (bit % 64);
  return s;
}

// The matrix applied to a state: the XOR of the columns of the state's set bits.
State times(const Matrix& m, const State& s) {
  State out{};
  for (int bit = 0; bit < 256; ++bit) {
    if ((s[static_cast<std::size_t>(bit / 64)] >> (bit % 64)) & 1U) {
      for (std::size_t w = 0; w < 4; ++w) out[w] ^= m[static_cast<std::size_t>(bit)][w];
    }
  }
  return out;
}

// One step of the engine as a matrix, from the engine itself (its step is checked against the reference outputs).
Matrix step_matrix() {
  Matrix m{};
  for (int bit = 0; bit < 256; ++bit) {
    auto e = Xoshiro256StarStar::from_state(unit(bit));
    e();
    m[static_cast<std::size_t>(bit)] = e.state();
  }
  return m;
}

Matrix square(const Matrix& m) {
  Matrix out{};
  for (std::size_t j = 0; j < 256; ++j) out[j] = times(m, m[j]);
  return out;
}

// T^(2^k) by k squarings: an independent route to 2^k steps.
Matrix power_of_two_steps(int k) {
  Matrix m = step_matrix();
  for (int i = 0; i < k; ++i) m = square(m);
  return m;
}

}  // namespace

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
  // Known answers, computed apart from the library (a few lines of Python of the documented formula: SplitMix64
  // run twice from master ^ (0xD1B54A32D192ED03 * (index + 1)), the second output).
  CHECK(embevo::derive_seed(5, 3) == 0x20F58F367652E0D6ULL);
  CHECK(embevo::derive_seed(0, 0) == 0x75856F745165F252ULL);
  CHECK(embevo::derive_seed(2011, 0) == 0xB49739B7039DBAADULL);
}

TEST_CASE("the GF(2) matrix route agrees with single steps: T^(2^10) is 1024 steps") {
  // Checks the test's own machinery before it is trusted with 2^128.
  const Matrix m = power_of_two_steps(10);
  Xoshiro256StarStar e(2021);
  const State start = e.state();
  for (int i = 0; i < 1024; ++i) e();
  CHECK(times(m, start) == e.state());
  CHECK_FALSE(times(power_of_two_steps(9), start) == e.state());
}

TEST_CASE("jump() advances by exactly 2^128 steps (the step matrix squared 128 times)") {
  const Matrix t128 = power_of_two_steps(128);
  for (const std::uint64_t seed : {1ULL, 42ULL, 0xDEADBEEFULL}) {
    Xoshiro256StarStar e(seed);
    const State start = e.state();
    e.jump();
    CHECK(e.state() == times(t128, start));
  }
  // And from a state with a single bit set, where any wrong term of the jump polynomial shows.
  for (const int bit : {0, 63, 64, 200, 255}) {
    auto e = Xoshiro256StarStar::from_state(unit(bit));
    e.jump();
    CHECK(e.state() == t128[static_cast<std::size_t>(bit)]);
  }
}
