// Grid tile coding (Sutton, 1996) of a FeatureState: the binary features I_s of Algorithm 3 (Appendix C) and
// the "Q(s, a) = sum over i in I_s of Theta(i, a)" of Section 2.3.1. Section 3.3 fixes the paper's coder:
// three tilings "offset by a constant amount in each state dimension", 11 angle tiles x 4 distance tiles per
// tiling, plus three extra tiles for the three not-visible states; the mating module adds a discrete s1 that
// selects a separate tile set (face visible / only the tail LED visible).
//
// Convention (docs/tile_coder.md). With n_d tiles per dimension and an offset o_{k,d} in [0, 1) (a fraction of
// a tile) for tiling k, the tile coordinate of x_d in tiling k is
//     q_{k,d} = min(floor(x_d * n_d + o_{k,d}), top_{k,d}),   top_{k,d} = n_d - 1 if o_{k,d} == 0, else n_d,
// so tiling k's tile edges sit at x = (j - o_{k,d}) / n_d and each tile is half-open [lower, upper). Shifted
// tilings need n_d + 1 tiles to cover [0, 1]. The top clamp puts x = 1 in the tile that holds the values just
// below 1, never in a tile of its own. Inputs outside [0, 1] are clamped; NaN is a programmer error (assert).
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
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <embevo/features/feature_state.hpp>

namespace embevo {

// How the tilings are displaced relative to one another (see the header comment for the formulas).
enum class TilingOffsets { uniform, asymmetric };

// How many features a special (discrete) state activates: one (the paper's Section 3.3, "three tiles
// representing the three states"), or one in each tiling (every state then activates N_t features).
enum class SpecialTiles { single, per_tiling };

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
  };

  explicit TileCoder(const Config& config) : config_(config) {
    const std::string where = "embevo::TileCoder: ";
    std::int64_t per_tiling = 1;
    for (std::size_t d = 0; d < D; ++d) {
      if (config.tiles[d] < 1) {
        throw std::invalid_argument(where + "Config::tiles[" + std::to_string(d) + "] must be >= 1 (got " +
                                    std::to_string(config.tiles[d]) + ")");
      }
      per_tiling *= static_cast<std::int64_t>(config.tiles[d]) + 1;
      if (per_tiling > std::numeric_limits<int>::max()) {
        throw std::invalid_argument(where + "Config::tiles gives more than INT_MAX tiles per tiling");
      }
    }
    detail::check_selectors_and_specials(where, config.selectors, config.specials);
    if (config.offsets != TilingOffsets::uniform && config.offsets != TilingOffsets::asymmetric) {
      throw std::invalid_argument(where + "Config::offsets must be TilingOffsets::uniform or ::asymmetric");
    }
    if (config.special_tiles != SpecialTiles::single && config.special_tiles != SpecialTiles::per_tiling) {
      throw std::invalid_argument(where + "Config::special_tiles must be SpecialTiles::single or ::per_tiling");
    }
    special_width_ = config.special_tiles == SpecialTiles::single ? 1 : static_cast<int>(NumTilings);
    const std::int64_t per_selector = per_tiling * static_cast<std::int64_t>(NumTilings);
    const std::int64_t total = per_selector * config.selectors + std::int64_t{config.specials} * special_width_;
    if (total > std::numeric_limits<int>::max()) {
      throw std::invalid_argument(where + "Config gives more than INT_MAX features (selectors * tilings * tiles + "
                                          "specials = " + std::to_string(total) + ")");
    }
    tiles_per_tiling_ = static_cast<int>(per_tiling);
    features_per_selector_ = static_cast<int>(per_selector);
    num_features_ = static_cast<int>(total);

    int stride = 1;
    for (std::size_t d = 0; d < D; ++d) {
      stride_[d] = stride;
      stride *= config.tiles[d] + 1;
      scale_[d] = static_cast<double>(config.tiles[d]);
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

  [[nodiscard]] const Config& config() const noexcept { return config_; }
  // n_t^m of Algorithm 3: selectors * N_t * prod_d (n_d + 1) + specials (times N_t with SpecialTiles::per_tiling).
  [[nodiscard]] int num_features() const noexcept { return num_features_; }
  // prod_d (n_d + 1): the tiles of one tiling, including the extra tile per dimension that the shift needs.
  [[nodiscard]] int tiles_per_tiling() const noexcept { return tiles_per_tiling_; }
  // N_t * tiles_per_tiling(): the features of one selector block.
  [[nodiscard]] int features_per_selector() const noexcept { return features_per_selector_; }
  // The first feature of special state k: first_special_feature() + k * special_width(); its features are the
  // special_width() consecutive ones from there.
  [[nodiscard]] int first_special_feature() const noexcept { return features_per_selector_ * config_.selectors; }
  // Features per special state: 1, or N_t with SpecialTiles::per_tiling.
  [[nodiscard]] int special_width() const noexcept { return special_width_; }
  // o_{k,d}, as a fraction of a tile.
  [[nodiscard]] double offset(std::size_t tiling, std::size_t dimension) const noexcept {
    assert(tiling < NumTilings && dimension < D);
    return offset_[tiling][dimension];
  }

  // I_s: one feature per tiling for a continuous state (in tiling order); for a special state its one feature,
  // or its N_t features in tiling order (SpecialTiles::per_tiling).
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
    std::array<double, D> u{};  // x_d * n_d, in tile units
    for (std::size_t d = 0; d < D; ++d) {
      const double x = s.x[d];
      assert(!std::isnan(x) && "NaN input to TileCoder::active");
      // Clamp to [0, 1]; written so that a NaN (with NDEBUG) becomes 0 instead of undefined behaviour.
      u[d] = (x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0) * scale_[d];
    }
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
  Config config_;
  int tiles_per_tiling_ = 0;
  int features_per_selector_ = 0;
  int num_features_ = 0;
  int special_width_ = 1;
  std::array<int, D> stride_{};
  std::array<double, D> scale_{};
  std::array<std::array<double, D>, NumTilings> offset_{};
  std::array<std::array<int, D>, NumTilings> top_{};
};

}  // namespace embevo
