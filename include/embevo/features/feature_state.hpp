// The state a learning module sees (Section 3.3): a continuous part normalized to [0, 1]^D, a discrete
// selector that picks a separate set of tiles and potentials (the mating module's s1, face or tail LED), or
// one of a few discrete "special" states (the three not-visible states). Shared by the tile coder and the RBF
// potential so the two always describe the same state.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace embevo {

template <std::size_t D>
struct FeatureState {
  static constexpr std::size_t dimensions = D;

  std::array<double, D> x{};  // continuous inputs (in the coder's box; [0, 1] for the RBF potential); used only
                              // when special < 0
  int selector = 0;           // which tile set / potential grid, 0 .. selectors-1
  int special = -1;           // -1: continuous state; k >= 0: special state k (x and selector ignored)

  // Whether this is one of the discrete special states (the paper's not-visible states).
  [[nodiscard]] constexpr bool is_special() const noexcept { return special >= 0; }

  // A continuous state x = values, in the tile set / potential grid `selector_value`.
  static constexpr FeatureState continuous(const std::array<double, D>& values, int selector_value = 0) noexcept {
    return FeatureState{values, selector_value, -1};
  }
  // Special state k (k >= 0), e.g. the survival task's not-visible state k.
  static constexpr FeatureState special_state(int k) noexcept { return FeatureState{{}, 0, k}; }
};

// The indices of the non-zero binary features of one state (I_s in Algorithm 3): one tile per tiling for a
// continuous state, a single feature for a special state. Fixed capacity, no allocation.
template <std::size_t MaxActive>
struct ActiveFeatures {
  std::array<int, MaxActive> index{};  // index[0 .. count) are the active features, in tiling order
  int count = 0;

  // I_s as a range and by position.
  [[nodiscard]] constexpr const int* begin() const noexcept { return index.data(); }
  [[nodiscard]] constexpr const int* end() const noexcept { return index.data() + count; }
  [[nodiscard]] constexpr int size() const noexcept { return count; }
  [[nodiscard]] constexpr int operator[](int i) const noexcept { return index[static_cast<std::size_t>(i)]; }
};

namespace detail {

// The checks the tile coder and the RBF potential share for their selector and special-state counts; `where`
// names the component ("embevo::TileCoder: ").
inline void check_selectors_and_specials(const std::string& where, int selectors, int specials) {
  if (selectors < 1) {
    throw std::invalid_argument(where + "Config::selectors must be >= 1 (got " + std::to_string(selectors) + ")");
  }
  if (specials < 0) {
    throw std::invalid_argument(where + "Config::specials must be >= 0 (got " + std::to_string(specials) + ")");
  }
}

}  // namespace detail

}  // namespace embevo
