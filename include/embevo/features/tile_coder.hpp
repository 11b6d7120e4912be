// Grid tile coding (Sutton, 1996) of a FeatureState: the binary features I_s of Algorithm 3 (Appendix C) and
// the "Q(s, a) = sum over i in I_s of Theta(i, a)" of Section 2.3.1. Section 3.3 fixes the paper's coder:
// three tilings "offset by a constant amount in each state dimension", 11 angle tiles x 4 distance tiles per
// tiling, plus three extra tiles for the three not-visible states; the mating module adds a discrete s1 that
// selects a separate tile set (face visible / only the tail LED visible).
//
// Convention (docs/tile_coder.md). The continuous state lives in a box [lower_d, upper_d] per dimension (by
// default [0, 1], the paper's normalized inputs; e.g. Mountain Car's position [-1.2, 0.5]). With n_d tiles per
// dimension and an offset o_{k,d} in [0, 1) (a fraction of a tile) for tiling k, the tile coordinate of x_d in
// tiling k is
//     u_d = (clamp(x_d, lower_d, upper_d) - lower_d) * n_d / (upper_d - lower_d)          (x_d in tile units)
//     q_{k,d} = min(floor(u_d + o_{k,d}), top_{k,d}),   top_{k,d} = n_d - 1 if o_{k,d} == 0, else n_d,
// so tiling k's tile edges sit at u = j - o_{k,d} and each tile is half-open [lower, upper). Shifted tilings
// need n_d + 1 tiles to cover the box. The top clamp puts x = upper_d in the tile that holds the values just
// below it, never in a tile of its own. Inputs outside the box are clamped to it (the edge tiles extend to
// infinity: a sensor reading a little out of range still has its tile); NaN is a programmer error (assert).
//   uniform:    o_{k,d} = k / N_t                         (the paper's "constant amount in each dimension")
//   asymmetric: o_{k,d} = ((k * (2d + 1)) mod N_t) / N_t  (Sutton's displacement vector 1, 3, 5, ...)
//
// Feature layout: selector block b (b = 0 .. selectors-1) holds N_t tilings of T = prod_d (n_d + 1) tiles, the
// tile coordinates flattened with dimension 0 fastest:
//     index = b * N_t * T + k * T + sum_d q_{k,d} * stride_d,   stride_0 = 1, stride_d = stride_{d-1} * (n_{d-1} + 1)
// and special state k, after all blocks, is the single feature selectors * N_t * T + k (SpecialTiles::single, the
// paper's "three tiles representing the three states") or, with SpecialTiles::per_tiling, the N_t features
// selectors * N_t * T + k * N_t + j, one per tiling j, so that a special state's Q is a sum over N_t parameters
// like every other state's and Algorithm 3's step alpha / N_t (line 23) moves it by alpha, as elsewhere.
//
// Hashing (Config::hash_features = M > 0), for grids too large to hold a parameter per tile: the tile (b, k, q) of
// each tiling goes to feature hash(b, k, q_0 .. q_{D-1}) mod M instead, a fixed 64-bit hash (the same on every
// platform and run), and special state k to M + k (or M + k * N_t + j). Two tiles then share a feature with
// probability about 1/M (a collision: they generalize to each other), as with Sutton's tiles3 without its index
// table. The tiles themselves, and so the generalization between nearby states, are those of the exact grid.
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <embevo/detail/format.hpp>
#include <embevo/features/config.hpp>
#include <embevo/features/feature_state.hpp>

namespace embevo {

// TilingOffsets and SpecialTiles are in config.hpp.

namespace detail {

template <std::size_t D>
constexpr std::array<double, D> filled(double value) noexcept {
  std::array<double, D> a{};
  for (double& x : a) x = value;
  return a;
}

// Folds one word into a running 64-bit hash: SplitMix64's finalizer (a bijection) of h + golden ratio + word, so
// the result depends on every word and their order, and is the same on every platform.
constexpr std::uint64_t hash_word(std::uint64_t h, std::uint64_t word) noexcept {
  std::uint64_t z = h + 0x9E3779B97F4A7C15ULL + word;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace detail

// N_t tilings of a D-dimensional box (the header comment gives the formulas); active(s) is I_s.
template <std::size_t D, std::size_t NumTilings>
class TileCoder {
  static_assert(D >= 1, "TileCoder needs at least one continuous dimension");
  static_assert(NumTilings >= 1, "TileCoder needs at least one tiling");
  static_assert(NumTilings <= static_cast<std::size_t>(std::numeric_limits<int>::max()),
                "NumTilings must fit in int");

 public:
  static constexpr std::size_t dimensions = D;
  static constexpr std::size_t num_tilings = NumTilings;  // N_t^m of Algorithm 3
  using State = FeatureState<D>;
  using Features = ActiveFeatures<NumTilings>;

  struct Config {
    std::array<int, D> tiles{};  // n_d, tiles per dimension in each tiling (paper: {11, 4}, angle and distance)
    int selectors = 1;           // separate tile sets, one per selector value (paper mating module: 2)
    int specials = 0;            // extra discrete states (paper: 3 not-visible states)
    TilingOffsets offsets = TilingOffsets::uniform;
    SpecialTiles special_tiles = SpecialTiles::single;  // features per special state: 1 (paper) or N_t
    std::array<double, D> lower = detail::filled<D>(0.0);  // the state box [lower_d, upper_d] (paper: [0, 1])
    std::array<double, D> upper = detail::filled<D>(1.0);
    int hash_features = 0;  // 0: a feature per tile (the paper); M > 0: the tiles hashed into M features
  };

  // Throws std::invalid_argument naming the Config field: tiles[d] < 1, selectors < 1, specials < 0, an unknown
  // enum value, a box side that is not finite with lower_d < upper_d (or whose n_d / (upper_d - lower_d) is not a
  // finite positive number), hash_features < 0, or more than INT_MAX features.
  explicit TileCoder(const Config& config) : config_(config) {
    const std::string where = "embevo::TileCoder: ";
    const bool hashed = config.hash_features > 0;
    std::int64_t per_tiling = 1;
    for (std::size_t d = 0; d < D; ++d) {
      if (config.tiles[d] < 1) {
        throw std::invalid_argument(where + "Config::tiles[" + std::to_string(d) + "] must be >= 1 (got " +
                                    std::to_string(config.tiles[d]) + ")");
      }
      if (!hashed) {
        per_tiling *= static_cast<std::int64_t>(config.tiles[d]) + 1;
        if (per_tiling > std::numeric_limits<int>::max()) {
          throw std::invalid_argument(where + "Config::tiles gives more than INT_MAX tiles per tiling (hash them: "
                                              "Config::hash_features)");
        }
      }
      const double lo = config.lower[d];
      const double hi = config.upper[d];
      const double scale = static_cast<double>(config.tiles[d]) / (hi - lo);
      if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi && std::isfinite(scale) && scale > 0.0)) {
        throw std::invalid_argument(where + "Config::lower[" + std::to_string(d) + "] and upper[" + std::to_string(d) +
                                    "] must be finite with lower < upper (got [" + detail::format_double(lo) +
                                    ", " + detail::format_double(hi) + "])");
      }
      scale_[d] = scale;
    }
    detail::check_selectors_and_specials(where, config.selectors, config.specials);
    if (config.offsets != TilingOffsets::uniform && config.offsets != TilingOffsets::asymmetric) {
      throw std::invalid_argument(where + "Config::offsets must be TilingOffsets::uniform or ::asymmetric");
    }
    if (config.special_tiles != SpecialTiles::single && config.special_tiles != SpecialTiles::per_tiling) {
      throw std::invalid_argument(where + "Config::special_tiles must be SpecialTiles::single or ::per_tiling");
    }
    if (config.hash_features < 0) {
      throw std::invalid_argument(where + "Config::hash_features must be >= 0 (got " +
                                  std::to_string(config.hash_features) + ")");
    }
    special_width_ = config.special_tiles == SpecialTiles::single ? 1 : static_cast<int>(NumTilings);
    const std::int64_t per_selector = hashed ? 0 : per_tiling * static_cast<std::int64_t>(NumTilings);
    const std::int64_t continuous = hashed ? std::int64_t{config.hash_features} : per_selector * config.selectors;
    const std::int64_t total = continuous + std::int64_t{config.specials} * special_width_;
    if (total > std::numeric_limits<int>::max()) {
      throw std::invalid_argument(where + "Config gives more than INT_MAX features (continuous features + "
                                          "specials = " + std::to_string(total) + ")");
    }
    tiles_per_tiling_ = hashed ? 0 : static_cast<int>(per_tiling);
    features_per_selector_ = static_cast<int>(per_selector);
    first_special_ = static_cast<int>(continuous);
    num_features_ = static_cast<int>(total);

    if (!hashed) {
      int stride = 1;
      for (std::size_t d = 0; d < D; ++d) {
        stride_[d] = stride;
        stride *= config.tiles[d] + 1;
      }
    }
    const auto n_t = static_cast<std::int64_t>(NumTilings);
    for (std::size_t k = 0; k < NumTilings; ++k) {
      for (std::size_t d = 0; d < D; ++d) {
        // The offset in units of 1/N_t of a tile: k, or k * (2d + 1) mod N_t (displacement 1, 3, 5, ...).
        const auto kk = static_cast<std::int64_t>(k);
        const auto displacement = 2 * static_cast<std::int64_t>(d) + 1;
        const std::int64_t step = config.offsets == TilingOffsets::uniform ? kk : (kk * displacement) % n_t;
        offset_[k][d] = static_cast<double>(step) / static_cast<double>(n_t);
        top_[k][d] = step == 0 ? config.tiles[d] - 1 : config.tiles[d];
      }
    }
  }

  // The configuration the coder was built with.
  [[nodiscard]] const Config& config() const noexcept { return config_; }
  // n_t^m of Algorithm 3: selectors * N_t * prod_d (n_d + 1) (or hash_features) + specials (times N_t with
  // SpecialTiles::per_tiling).
  [[nodiscard]] int num_features() const noexcept { return num_features_; }
  // Whether the tiles are hashed into Config::hash_features features.
  [[nodiscard]] bool hashed() const noexcept { return config_.hash_features > 0; }
  // prod_d (n_d + 1): the tiles of one tiling, including the extra tile per dimension that the shift needs
  // (the exact layout; 0 when hashed).
  [[nodiscard]] int tiles_per_tiling() const noexcept { return tiles_per_tiling_; }
  // N_t * tiles_per_tiling(): the features of one selector block (the exact layout; 0 when hashed).
  [[nodiscard]] int features_per_selector() const noexcept { return features_per_selector_; }
  // The first feature of special state k: first_special_feature() + k * special_width(); its features are the
  // special_width() consecutive ones from there. selectors * N_t * T, or hash_features when hashed.
  [[nodiscard]] int first_special_feature() const noexcept { return first_special_; }
  // Features per special state: 1, or N_t with SpecialTiles::per_tiling.
  [[nodiscard]] int special_width() const noexcept { return special_width_; }
  // o_{k,d}, as a fraction of a tile.
  [[nodiscard]] double offset(std::size_t tiling, std::size_t dimension) const noexcept {
    assert(tiling < NumTilings && dimension < D);
    return offset_[tiling][dimension];
  }

  // I_s: one feature per tiling for a continuous state (in tiling order); for a special state its one feature,
  // or its N_t features in tiling order (SpecialTiles::per_tiling). x outside the box is clamped to it.
  [[nodiscard]] Features active(const State& s) const noexcept {
    Features out;
    if (s.is_special()) {
      assert(s.special < config_.specials && "FeatureState::special out of range for this TileCoder");
      const int first = first_special_feature() + s.special * special_width_;
      for (int j = 0; j < special_width_; ++j) out.index[static_cast<std::size_t>(j)] = first + j;
      out.count = special_width_;
      return out;
    }
    assert(s.selector >= 0 && s.selector < config_.selectors && "FeatureState::selector out of range");
    std::array<double, D> u{};  // (x_d - lower_d) * n_d / (upper_d - lower_d), in tile units
    for (std::size_t d = 0; d < D; ++d) {
      const double x = s.x[d];
      assert(!std::isnan(x) && "NaN input to TileCoder::active");
      // Clamp to the box; written so that a NaN (with NDEBUG) becomes lower_d instead of undefined behaviour.
      const double lo = config_.lower[d];
      const double hi = config_.upper[d];
      u[d] = ((x > lo ? (x < hi ? x : hi) : lo) - lo) * scale_[d];
    }
    if (hashed()) return hashed_tiles(u, s.selector);
    const int block = s.selector * features_per_selector_;
    for (std::size_t k = 0; k < NumTilings; ++k) {
      int index = block + static_cast<int>(k) * tiles_per_tiling_;
      for (std::size_t d = 0; d < D; ++d) {
        // u + o >= 0, so truncation is floor.
        const int q = static_cast<int>(u[d] + offset_[k][d]);
        index += (q < top_[k][d] ? q : top_[k][d]) * stride_[d];
      }
      out.index[k] = index;
    }
    out.count = static_cast<int>(NumTilings);
    return out;
  }

 private:
  // The tiles of the exact grid, each (selector, tiling, q) hashed to a feature in [0, hash_features).
  [[nodiscard]] Features hashed_tiles(const std::array<double, D>& u, int selector) const noexcept {
    Features out;
    const auto m = static_cast<std::uint64_t>(config_.hash_features);
    for (std::size_t k = 0; k < NumTilings; ++k) {
      std::uint64_t h = detail::hash_word(detail::hash_word(0, static_cast<std::uint64_t>(selector)), k);
      for (std::size_t d = 0; d < D; ++d) {
        const int q = static_cast<int>(u[d] + offset_[k][d]);
        h = detail::hash_word(h, static_cast<std::uint64_t>(q < top_[k][d] ? q : top_[k][d]));
      }
      out.index[k] = static_cast<int>(h % m);
    }
    out.count = static_cast<int>(NumTilings);
    return out;
  }

  Config config_;
  int tiles_per_tiling_ = 0;
  int features_per_selector_ = 0;
  int first_special_ = 0;
  int num_features_ = 0;
  int special_width_ = 1;
  std::array<int, D> stride_{};
  std::array<double, D> scale_{};
  std::array<std::array<double, D>, NumTilings> offset_{};
  std::array<std::array<int, D>, NumTilings> top_{};
};

}  // namespace embevo
