#include <embevo/features/tile_coder.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>

using embevo::ActiveFeatures;
using embevo::FeatureState;
using embevo::Rng;
using embevo::TileCoder;
using embevo::TilingOffsets;

namespace {

// Section 3.3: three tilings of 11 angle x 4 distance tiles, three not-visible states.
using PaperCoder = TileCoder<2, 3>;
PaperCoder::Config foraging_config() { return {{11, 4}, 1, 3, TilingOffsets::uniform}; }
PaperCoder::Config mating_config() { return {{11, 4}, 2, 3, TilingOffsets::uniform}; }

using State2 = FeatureState<2>;

template <std::size_t N>
std::array<int, N> indices(const ActiveFeatures<N>& f) {
  std::array<int, N> out{};
  for (int i = 0; i < f.size(); ++i) out[static_cast<std::size_t>(i)] = f[i];
  return out;
}

// Number of tilings in which a and b share their tile (tilings are compared position by position).
template <std::size_t N>
int shared_tilings(const ActiveFeatures<N>& a, const ActiveFeatures<N>& b) {
  int shared = 0;
  for (int k = 0; k < a.size(); ++k) shared += a[k] == b[k] ? 1 : 0;
  return shared;
}

}  // namespace

TEST_CASE("feature counts: selectors * N_t * prod(n_d + 1) + specials") {
  // Foraging: 1 selector * 3 tilings * (11 + 1) * (4 + 1) + 3 specials = 3 * 60 + 3 = 183.
  const PaperCoder foraging(foraging_config());
  CHECK(foraging.tiles_per_tiling() == 60);
  CHECK(foraging.features_per_selector() == 180);
  CHECK(foraging.num_features() == 183);
  CHECK(foraging.first_special_feature() == 180);
  // Mating: 2 selectors * 180 + 3 = 363.
  const PaperCoder mating(mating_config());
  CHECK(mating.num_features() == 363);
  CHECK(mating.first_special_feature() == 360);
  // 1-D, 5 tilings of 7 tiles, no specials: 5 * 8 = 40.
  const TileCoder<1, 5> line({{7}, 1, 0, TilingOffsets::uniform});
  CHECK(line.num_features() == 40);
  STATIC_REQUIRE(PaperCoder::num_tilings == 3);
}

TEST_CASE("continuous states activate exactly one tile in each tiling, inside that tiling's range") {
  const PaperCoder coder(mating_config());
  Rng rng(11);
  for (int i = 0; i < 5000; ++i) {
    const int selector = static_cast<int>(embevo::uniform_below(rng, 2));
    // Include values outside [0, 1] to exercise clamping.
    const State2 s = State2::continuous({embevo::uniform_real(rng, -0.2, 1.2), embevo::uniform_real(rng, -0.2, 1.2)},
                                        selector);
    const auto f = coder.active(s);
    REQUIRE(f.size() == 3);
    for (int k = 0; k < 3; ++k) {
      const int lo = selector * coder.features_per_selector() + k * coder.tiles_per_tiling();
      REQUIRE(f[k] >= lo);
      REQUIRE(f[k] < lo + coder.tiles_per_tiling());
    }
  }
}

TEST_CASE("hand-placed input: indices of x = (0.5, 0.3) in the paper's foraging coder") {
  const PaperCoder coder(foraging_config());
  // Uniform offsets o_k = k/3 of a tile in both dimensions.
  // dim 0: u = 0.5 * 11 = 5.5 -> floor(5.5 + 0) = 5, floor(5.8333) = 5, floor(6.1667) = 6
  // dim 1: u = 0.3 * 4 = 1.2  -> floor(1.2) = 1, floor(1.5333) = 1, floor(1.8667) = 1
  // index = k * 60 + q0 + 12 * q1: 0 + 5 + 12 = 17; 60 + 5 + 12 = 77; 120 + 6 + 12 = 138.
  const auto f = coder.active(State2::continuous({0.5, 0.3}));
  CHECK(indices(f) == std::array<int, 3>{17, 77, 138});
  // x = (0.95, 0.6): u0 = 10.45 -> 10, floor(10.7833) = 10, floor(11.1167) = 11;
  //                  u1 = 2.4   -> 2,  floor(2.7333) = 2,   floor(3.0667) = 3.
  // index: 10 + 24 = 34; 60 + 10 + 24 = 94; 120 + 11 + 36 = 167.
  CHECK(indices(coder.active(State2::continuous({0.95, 0.6}))) == std::array<int, 3>{34, 94, 167});
}

TEST_CASE("boundaries: 0 and 1 are valid, 1 shares the tile of the values just below it, clamping") {
  const PaperCoder coder(foraging_config());
  // x = (0, 0): q = (0, 0) in every tiling -> 0, 60, 120.
  const std::array<int, 3> at_zero{0, 60, 120};
  CHECK(indices(coder.active(State2::continuous({0.0, 0.0}))) == at_zero);
  CHECK(indices(coder.active(State2::continuous({-0.1, -0.1}))) == at_zero);
  // x = (1, 1): tiling 0 has offset 0, so its top tile is clamped to n - 1: q = (10, 3) -> 10 + 36 = 46.
  // Tilings 1, 2: floor(11 + 1/3) = 11, floor(4 + 1/3) = 4 -> 11 + 48 = 59 (+60, +120): 119, 179.
  const std::array<int, 3> at_one{46, 119, 179};
  CHECK(indices(coder.active(State2::continuous({1.0, 1.0}))) == at_one);
  CHECK(indices(coder.active(State2::continuous({1.1, 1.1}))) == at_one);
  CHECK(indices(coder.active(State2::continuous({1.0 - 1e-9, 1.0 - 1e-9}))) == at_one);
  // 179 is the last continuous feature: the shifted tilings use their extra (n_d + 1)-th tiles.
  CHECK(at_one[2] == coder.features_per_selector() - 1);
}

TEST_CASE("a fine scan reaches n_d tiles per dimension in the unshifted tiling and n_d + 1 in shifted ones") {
  // Tiling 0 (offset 0): 11 * 4 = 44 tiles; x = 1 never opens a tile of its own.
  // Tilings 1 and 2: 12 * 5 = 60 tiles, every tile of the tiling.
  const PaperCoder coder(foraging_config());
  std::array<std::set<int>, 3> reached;
  const int steps = 600;  // step 1/600: finer than the narrowest tile sliver (1/3 of 1/11 = 1/33)
  for (int a = 0; a <= steps; ++a) {
    for (int b = 0; b <= steps; ++b) {
      const auto f = coder.active(State2::continuous({a / double(steps), b / double(steps)}));
      for (int k = 0; k < 3; ++k) reached[static_cast<std::size_t>(k)].insert(f[k]);
    }
  }
  CHECK(reached[0].size() == 44);
  CHECK(reached[1].size() == 60);
  CHECK(reached[2].size() == 60);
}

TEST_CASE("generalization: inputs a fraction f of a tile apart share the derived number of tilings") {
  // In tile units u = 11 x, tiling k's edges sit at u = j - k/3. Together the three tilings' edges form the lattice
  // (1/3)Z, each lattice point belonging to exactly one tiling. Moving from u1 to u1 + f (f < 1) crosses at most one
  // edge per tiling, so the number of tilings that change is the number of lattice points in (u1, u1 + f]:
  //     changed = floor(3 (u1 + f)) - floor(3 u1),   shared = 3 - changed.
  const PaperCoder coder(foraging_config());
  auto at = [&](double u) { return coder.active(State2::continuous({u / 11.0, 0.5})); };
  // u1 = 0.1, f = 0.2: floor(0.9) - floor(0.3) = 0 changed -> 3 shared.
  CHECK(shared_tilings(at(0.1), at(0.3)) == 3);
  // u1 = 0.1, f = 0.5: floor(1.8) - floor(0.3) = 1 -> 2 shared.
  CHECK(shared_tilings(at(0.1), at(0.6)) == 2);
  // u1 = 0.1, f = 0.8: floor(2.7) - floor(0.3) = 2 -> 1 shared.
  CHECK(shared_tilings(at(0.1), at(0.9)) == 1);
  // u1 = 5.5, f = 0.2: floor(17.1) - floor(16.5) = 1 -> 2 shared.
  CHECK(shared_tilings(at(5.5), at(5.7)) == 2);
  // u1 = 5.2, f = 0.95: floor(18.45) - floor(15.6) = 3 -> 0 shared.
  CHECK(shared_tilings(at(5.2), at(6.15)) == 0);

  // For any u1, changed is floor(3f) or ceil(3f), and averaged over u1 uniform on whole lattice periods it is
  // exactly 3f, so shared averages 3 (1 - f). Fixed seed, 20000 samples; the count's standard deviation is at
  // most 0.5, so the standard error is <= 0.0036; tolerance 0.02 (5.5 standard errors).
  Rng rng(7);
  for (const double f : {0.1, 0.25, 0.5, 0.7}) {
    double sum = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double u1 = embevo::uniform_real(rng, 0.0, 10.0);
      const int shared = shared_tilings(at(u1), at(u1 + f));
      const int changed = 3 - shared;
      REQUIRE(changed >= static_cast<int>(std::floor(3 * f)));
      REQUIRE(changed <= static_cast<int>(std::ceil(3 * f)));
      sum += shared;
    }
    CHECK(sum / n == Approx(3.0 * (1.0 - f)).margin(0.02));
  }
}

TEST_CASE("one full tile apart in one dimension shares no tiling") {
  const PaperCoder coder(foraging_config());
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const double x = embevo::uniform_real(rng, 0.0, 0.85);  // keep x + 1/11 inside [0, 1)
    const double y = embevo::uniform01(rng);
    CHECK(shared_tilings(coder.active(State2::continuous({x, y})),
                         coder.active(State2::continuous({x + 1.0 / 11.0 + 1e-9, y}))) == 0);
  }
}

TEST_CASE("selector values give disjoint feature sets, the same layout shifted by one block") {
  const PaperCoder coder(mating_config());
  Rng rng(5);
  std::set<int> block0;
  std::set<int> block1;
  for (int i = 0; i < 3000; ++i) {
    const std::array<double, 2> x{embevo::uniform01(rng), embevo::uniform01(rng)};
    const auto f0 = coder.active(State2::continuous(x, 0));
    const auto f1 = coder.active(State2::continuous(x, 1));
    for (int k = 0; k < 3; ++k) {
      CHECK(f1[k] == f0[k] + 180);  // same tiles, next block of N_t * 60 = 180 features
      block0.insert(f0[k]);
      block1.insert(f1[k]);
    }
  }
  CHECK(*block0.rbegin() < 180);
  CHECK(*block1.begin() >= 180);
  CHECK(*block1.rbegin() < 360);
}

TEST_CASE("special states give a single distinct feature each, after all tile blocks") {
  const PaperCoder foraging(foraging_config());
  for (int k = 0; k < 3; ++k) {
    const auto f = foraging.active(State2::special_state(k));
    REQUIRE(f.size() == 1);
    CHECK(f[0] == 180 + k);
  }
  const PaperCoder mating(mating_config());
  for (int k = 0; k < 3; ++k) {
    const auto f = mating.active(State2::special_state(k));
    REQUIRE(f.size() == 1);
    CHECK(f[0] == 360 + k);
    CHECK(f[0] < mating.num_features());
  }
  // The continuous part and the selector of a special state are ignored.
  State2 s = State2::special_state(1);
  s.x = {0.4, 0.9};
  s.selector = 1;
  CHECK(mating.active(s)[0] == 361);
}

TEST_CASE("SpecialTiles::per_tiling: a special state activates one feature in each tiling, after all blocks") {
  PaperCoder::Config c = foraging_config();
  c.special_tiles = embevo::SpecialTiles::per_tiling;
  const PaperCoder foraging(c);
  // 1 block of 3 tilings x 12 x 5 tiles = 180, then 3 special states x 3 tilings.
  CHECK(foraging.num_features() == 189);
  CHECK(foraging.special_width() == 3);
  std::set<int> seen;
  for (int k = 0; k < 3; ++k) {
    const auto f = foraging.active(State2::special_state(k));
    REQUIRE(f.size() == 3);
    for (int j = 0; j < 3; ++j) {
      CHECK(f[j] == 180 + 3 * k + j);
      seen.insert(f[j]);
    }
  }
  CHECK(seen.size() == 9);
  CHECK(*seen.rbegin() == foraging.num_features() - 1);
  // Continuous states are unchanged by the option.
  const PaperCoder single(foraging_config());
  const auto s = State2::continuous({0.5, 0.3});
  CHECK(indices(foraging.active(s)) == indices(single.active(s)));
  PaperCoder::Config m = mating_config();
  m.special_tiles = embevo::SpecialTiles::per_tiling;
  CHECK(PaperCoder(m).num_features() == 369);
  CHECK(PaperCoder(m).active(State2::special_state(2))[0] == 366);
}

TEST_CASE("asymmetric offsets follow Sutton's displacement vector (1, 3, 5, ...)") {
  // N_t = 4, D = 2: o_{k,0} = (k * 1 mod 4)/4 = 0, 1/4, 1/2, 3/4; o_{k,1} = (k * 3 mod 4)/4 = 0, 3/4, 1/2, 1/4.
  const TileCoder<2, 4> coder({{2, 2}, 1, 0, TilingOffsets::asymmetric});
  const std::array<double, 4> dim0{0.0, 0.25, 0.5, 0.75};
  const std::array<double, 4> dim1{0.0, 0.75, 0.5, 0.25};
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(coder.offset(k, 0) == dim0[k]);
    CHECK(coder.offset(k, 1) == dim1[k]);
  }
  // x = (0.3, 0.3): u = 0.6 in both dimensions; T = 3 * 3 = 9; index = 9k + q0 + 3 q1.
  // q0 = floor(0.6, 0.85, 1.1, 1.35) = 0, 0, 1, 1;  q1 = floor(0.6, 1.35, 1.1, 0.85) = 0, 1, 1, 0.
  // -> 0, 9 + 3 = 12, 18 + 1 + 3 = 22, 27 + 1 = 28.
  CHECK(indices(coder.active(FeatureState<2>::continuous({0.3, 0.3}))) == std::array<int, 4>{0, 12, 22, 28});
  // Uniform offsets on the same input: q1 = q0 = 0, 0, 1, 1 -> 0, 9, 18 + 4 = 22, 27 + 4 = 31.
  const TileCoder<2, 4> uniform({{2, 2}, 1, 0, TilingOffsets::uniform});
  CHECK(indices(uniform.active(FeatureState<2>::continuous({0.3, 0.3}))) == std::array<int, 4>{0, 9, 22, 31});
}

TEST_CASE("asymmetric offsets with the paper's 3 tilings: displacement 3 leaves dimension 1 unshifted") {
  // (k * 3) mod 3 = 0 for every k: a property of Sutton's scheme when N_t divides a displacement.
  const PaperCoder coder({{11, 4}, 1, 3, TilingOffsets::asymmetric});
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(coder.offset(k, 0) == Approx(static_cast<double>(k) / 3.0));
    CHECK(coder.offset(k, 1) == 0.0);
  }
  // Then x1 = 1 is clamped to tile 3 in every tiling: x = (0, 1) -> q = (0, 3): 36, 96, 156.
  CHECK(indices(coder.active(State2::continuous({0.0, 1.0}))) == std::array<int, 3>{36, 96, 156});
}

TEST_CASE("three dimensions: dimension 0 varies fastest in the flattened tile index") {
  // tiles {1, 2, 3}, one tiling (offset 0): T = 2 * 3 * 4 = 24, strides 1, 2, 6.
  // x = (1, 0.6, 0.4): q0 = min(floor(1), 1 - 1) = 0, q1 = floor(1.2) = 1, q2 = floor(1.2) = 1 -> 0 + 2 + 6 = 8.
  const TileCoder<3, 1> coder({{1, 2, 3}, 1, 2, TilingOffsets::uniform});
  CHECK(coder.num_features() == 24 + 2);
  CHECK(coder.active(FeatureState<3>::continuous({1.0, 0.6, 0.4}))[0] == 8);
  // x = (0.2, 0.9, 0.9): q0 = floor(0.2) = 0, q1 = floor(1.8) = 1, q2 = floor(2.7) = 2 -> 0 + 2 + 12 = 14.
  CHECK(coder.active(FeatureState<3>::continuous({0.2, 0.9, 0.9}))[0] == 14);
  CHECK(coder.active(FeatureState<3>::special_state(1))[0] == 25);
}

TEST_CASE("invalid configurations are rejected with a message naming the field") {
  using Catch::Matchers::Contains;
  REQUIRE_THROWS_AS(PaperCoder({{11, 0}, 1, 3, TilingOffsets::uniform}), std::invalid_argument);
  REQUIRE_THROWS_WITH(PaperCoder({{11, 0}, 1, 3, TilingOffsets::uniform}), Contains("tiles[1]"));
  REQUIRE_THROWS_WITH(PaperCoder({{-2, 4}, 1, 3, TilingOffsets::uniform}), Contains("tiles[0]"));
  REQUIRE_THROWS_WITH(PaperCoder({{11, 4}, 0, 3, TilingOffsets::uniform}), Contains("selectors"));
  REQUIRE_THROWS_WITH(PaperCoder({{11, 4}, 1, -1, TilingOffsets::uniform}), Contains("specials"));
  REQUIRE_THROWS_WITH(PaperCoder({{11, 4}, 1, 3, static_cast<TilingOffsets>(7)}), Contains("offsets"));
  REQUIRE_THROWS_WITH(PaperCoder({{11, 4}, 1, 3, TilingOffsets::uniform, static_cast<embevo::SpecialTiles>(5)}),
                      Contains("special_tiles"));
  REQUIRE_THROWS_WITH(PaperCoder({{1 << 20, 1 << 20}, 1, 0, TilingOffsets::uniform}), Contains("INT_MAX"));
  REQUIRE_THROWS_WITH(PaperCoder({{1 << 14, 1 << 14}, 4, 0, TilingOffsets::uniform}), Contains("INT_MAX"));
  REQUIRE_NOTHROW(PaperCoder(foraging_config()));
}
