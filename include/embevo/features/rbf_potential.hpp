// The potential function Phi(s, v^m) of the potential-based shaping rewards (Section 2.3.2), approximated as in
// Section 3.3 by a normalized Gaussian radial basis network with equidistant centres in each state dimension:
//     Phi(s)   = sum_i v_i * phi_i(s)                                                          (Eq. 9)
//     phi_i(s) = exp(-|s - c_i|^2 / (2 sigma_i^2)) / sum_j exp(-|s - c_j|^2 / (2 sigma_j^2))   (Eq. 10)
// with sigma_i = sqrt(2)/4 for every basis function, plus one potential value v per not-visible state. It is the
// Phi(s, v^m) that Algorithm 3 subtracts on line 15 and adds, times gamma, on line 20 (Appendix C).
//
// Centres: a grid, c_j = j / (n_d - 1) in dimension d (j = 0 .. n_d - 1; n_d = 1 puts the one centre at 0.5).
// The sum over j in Eq. 10 runs over the grid of the state's selector only. Because all widths are equal the
// Gaussian factorizes, exp(-|s - c|^2 / 2 sigma^2) = prod_d exp(-(x_d - c_{j_d})^2 / 2 sigma^2), and so does the
// normalization, so phi_i = prod_d w_d[j_d] with w_d[j] = g_d[j] / sum_j' g_d[j']: D small exponential arrays.
//
// Evaluation: two-dimensional grids of 2..5 centres per dimension (the paper's 4 x 3 among them) are evaluated by
// the same operations in the same order with the centre counts known at compile time, so that the short loops are
// unrolled; the choice is made once, at construction, and the result is bit for bit that of the general loops
// (value_general, kept for other grids and for the tests). The exponentials come from the Math backend (two per
// dimension and state, so there is no loop of Gaussians to vectorize: the recurrence below replaces n_d - 2 of the
// n_d exponentials by products).
//
// Parameter layout of v (the genotype's shaping segment; docs/rbf_potential.md): selector block b = 0 ..
// selectors-1 of P = prod_d n_d values, grid index i = sum_d j_d * prod_{e<d} n_e (dimension 0 fastest), at
// v[b * P + i]; then special state k at v[selectors * P + k]. Paper: foraging 4 x 3 + 3 = 15, mating
// 2 * (4 x 3) + 3 = 27 (selector 0 = face visible, 1 = only the tail LED visible, if the caller maps s1 so).
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

#include <embevo/features/feature_state.hpp>
#include <embevo/math/backend.hpp>

namespace embevo {

// Math: where exp comes from (DefaultMath; PortableMath gives the same bits on every platform, docs/math.md).
template <std::size_t D, class Math = DefaultMath>
  requires MathBackend<Math>
class RbfPotential {
  static_assert(D >= 1, "RbfPotential needs at least one continuous dimension");

 public:
  static constexpr std::size_t dimensions = D;
  // Capacity of the per-dimension buffers; Config::centres above it is rejected.
  static constexpr int max_centres_per_dimension = 32;
  using State = FeatureState<D>;

  struct Config {
    std::array<int, D> centres{};              // basis functions per dimension (paper: {4, 3}, angle and distance)
    double sigma = std::numbers::sqrt2 / 4.0;  // sigma_i of Eq. 10, on the normalized inputs (paper: sqrt(2)/4)
    int selectors = 1;                         // one grid of potentials per selector value (paper mating: 2)
    int specials = 0;                          // one potential value per special state (paper: 3)
  };

  explicit RbfPotential(const Config& config) : config_(config) {
    const std::string where = "embevo::RbfPotential: ";
    std::int64_t per_selector = 1;
    for (std::size_t d = 0; d < D; ++d) {
      const int n = config.centres[d];
      if (n < 1 || n > max_centres_per_dimension) {
        throw std::invalid_argument(where + "Config::centres[" + std::to_string(d) + "] must be in [1, " +
                                    std::to_string(max_centres_per_dimension) + "] (got " + std::to_string(n) + ")");
      }
      per_selector *= n;
      if (per_selector > std::numeric_limits<int>::max()) {
        throw std::invalid_argument(where + "Config::centres gives more than INT_MAX basis functions");
      }
    }
    if (!(config.sigma > 0.0) || !std::isfinite(config.sigma)) {
      throw std::invalid_argument(where + "Config::sigma must be finite and > 0 (got " + std::to_string(config.sigma) +
                                  ")");
    }
    detail::check_selectors_and_specials(where, config.selectors, config.specials);
    const std::int64_t total = per_selector * config.selectors + config.specials;
    if (total > std::numeric_limits<int>::max()) {
      throw std::invalid_argument(where + "Config gives more than INT_MAX parameters (got " + std::to_string(total) +
                                  ")");
    }
    parameters_per_selector_ = static_cast<int>(per_selector);
    num_parameters_ = static_cast<int>(total);
    inv_two_sigma_sq_ = 1.0 / (2.0 * config.sigma * config.sigma);
    for (std::size_t d = 0; d < D; ++d) {
      const int n = config.centres[d];
      spacing_[d] = n == 1 ? 0.0 : 1.0 / static_cast<double>(n - 1);
      step_factor_[d] = Math::exp(-2.0 * spacing_[d] * spacing_[d] * inv_two_sigma_sq_);
      for (int j = 0; j < n; ++j) {
        centre_[d][static_cast<std::size_t>(j)] = n == 1 ? 0.5 : static_cast<double>(j) / static_cast<double>(n - 1);
      }
    }
    if constexpr (D == 2) grid_value_ = unrolled_grid_value(config.centres[0], config.centres[1]);
  }

  [[nodiscard]] const Config& config() const noexcept { return config_; }
  // Length of v: selectors * prod_d n_d + specials (paper: 15 foraging, 27 mating).
  [[nodiscard]] int num_parameters() const noexcept { return num_parameters_; }
  // P = prod_d n_d, the basis functions of one selector's grid.
  [[nodiscard]] int parameters_per_selector() const noexcept { return parameters_per_selector_; }
  // Special state k's potential is v[first_special_parameter() + k].
  [[nodiscard]] int first_special_parameter() const noexcept { return parameters_per_selector_ * config_.selectors; }
  // c_j in dimension d.
  [[nodiscard]] double centre(std::size_t dimension, int j) const noexcept {
    assert(dimension < D && j >= 0 && j < config_.centres[dimension]);
    return centre_[dimension][static_cast<std::size_t>(j)];
  }

  // Phi(s, v) of Eq. 9. v is a view of the caller's parameters (length num_parameters()), never copied.
  [[nodiscard]] double value(const State& s, std::span<const double> v) const noexcept {
    assert(v.size() == static_cast<std::size_t>(num_parameters_) && "RbfPotential::value: v has the wrong length");
    if (grid_value_ != nullptr && !s.is_special()) {
      assert(s.selector >= 0 && s.selector < config_.selectors && "FeatureState::selector out of range");
      return (this->*grid_value_)(s, v.data());
    }
    return value_general(s, v);
  }

  // Whether value() takes the unrolled evaluation (2-D grids of 2..5 centres per dimension).
  [[nodiscard]] bool unrolled() const noexcept { return grid_value_ != nullptr; }

  // The same by the general loops over the centres, whatever the grid (value() uses it for the grids it does
  // not unroll; the tests compare the two).
  [[nodiscard]] double value_general(const State& s, std::span<const double> v) const noexcept {
    assert(v.size() == static_cast<std::size_t>(num_parameters_) && "RbfPotential::value: v has the wrong length");
    if (s.is_special()) {
      assert(s.special < config_.specials && "FeatureState::special out of range for this RbfPotential");
      return v[static_cast<std::size_t>(first_special_parameter() + s.special)];
    }
    assert(s.selector >= 0 && s.selector < config_.selectors && "FeatureState::selector out of range");
    Weights w;
    dimension_weights(s, w);
    // sum_i v_i prod_d w_d[j_d]: the inner sum over dimension 0 is a dot product with a contiguous run of v;
    // the odometer j walks dimensions 1 .. D-1.
    const double* block = v.data() + static_cast<std::ptrdiff_t>(s.selector) * parameters_per_selector_;
    const int n0 = config_.centres[0];
    const int runs = parameters_per_selector_ / n0;
    std::array<int, D> j{};
    double total = 0.0;
    for (int run = 0; run < runs; ++run) {
      double outer = 1.0;
      for (std::size_t d = 1; d < D; ++d) outer *= w[d][static_cast<std::size_t>(j[d])];
      double inner = 0.0;
      const double* row = block + static_cast<std::ptrdiff_t>(run) * n0;
      for (int j0 = 0; j0 < n0; ++j0) inner += w[0][static_cast<std::size_t>(j0)] * row[j0];
      total += outer * inner;
      advance(j);
    }
    return total;
  }

  // Every phi_i(s) of Eq. 10, in the parameter layout (length num_parameters()): the state's selector block holds
  // the normalized Gaussians, every other entry is 0; a special state gives the indicator of its parameter.
  void basis(const State& s, std::span<double> phi) const noexcept {
    assert(phi.size() == static_cast<std::size_t>(num_parameters_) && "RbfPotential::basis: phi has the wrong length");
    for (double& p : phi) p = 0.0;
    if (s.is_special()) {
      assert(s.special < config_.specials && "FeatureState::special out of range for this RbfPotential");
      phi[static_cast<std::size_t>(first_special_parameter() + s.special)] = 1.0;
      return;
    }
    assert(s.selector >= 0 && s.selector < config_.selectors && "FeatureState::selector out of range");
    Weights w;
    dimension_weights(s, w);
    const auto base = static_cast<std::size_t>(s.selector) * static_cast<std::size_t>(parameters_per_selector_);
    const int n0 = config_.centres[0];
    const int runs = parameters_per_selector_ / n0;
    std::array<int, D> j{};
    for (int run = 0; run < runs; ++run) {
      double outer = 1.0;
      for (std::size_t d = 1; d < D; ++d) outer *= w[d][static_cast<std::size_t>(j[d])];
      const std::size_t row = base + static_cast<std::size_t>(run) * static_cast<std::size_t>(n0);
      for (int j0 = 0; j0 < n0; ++j0) {
        phi[row + static_cast<std::size_t>(j0)] = w[0][static_cast<std::size_t>(j0)] * outer;
      }
      advance(j);
    }
  }

 private:
  using Weights = std::array<std::array<double, max_centres_per_dimension>, D>;

  // w_d[j] = g_d[j] / sum_j' g_d[j'] for each dimension, g_d[j] = exp(-(x_d - c_j)^2 k), k = 1 / (2 sigma^2).
  // Two devices, both exact algebra on Eq. 10:
  //  - g is taken relative to the nearest centre j* (a common factor that the normalization cancels), so
  //    g[j*] = 1 and a small sigma cannot make every g underflow and the ratio 0/0;
  //  - with equidistant centres (spacing h) the ratio of neighbours, g[j+1] / g[j] = exp((2 a_j h - h^2) k) with
  //    a_j = x - c_j, changes by the constant factor exp(-2 h^2 k) from one j to the next. Walking outwards from
  //    j* then needs one exponential per dimension instead of n_d. Every factor is <= 1, so nothing overflows.
  void dimension_weights(const State& s, Weights& w) const noexcept {
    for (std::size_t d = 0; d < D; ++d) weights_along<0>(d, s.x[d], w[d].data());
  }

  // w_d for one dimension d and input x_d = raw, into w[0 .. n_d - 1]. Count > 0 is n_d known at compile time (the
  // unrolled grids); 0 reads it from the configuration. The operations are the same either way.
  template <int Count>
  void weights_along(std::size_t d, double raw, double* w) const noexcept {
    assert(!std::isnan(raw) && "NaN input to RbfPotential");
    // Clamp to [0, 1] like the tile coder; a NaN (with NDEBUG) becomes 0 instead of poisoning Phi.
    const double x = raw > 0.0 ? (raw < 1.0 ? raw : 1.0) : 0.0;
    const int n = Count > 0 ? Count : config_.centres[d];
    if (n == 1) {
      w[0] = 1.0;
      return;
    }
    const double h = spacing_[d];
    const double step = step_factor_[d];  // exp(-2 h^2 k)
    const int nearest = static_cast<int>(x * (n - 1) + 0.5);  // round to nearest; x >= 0, so truncation works
    const double a = x - centre_[d][static_cast<std::size_t>(nearest)];  // |a| <= h / 2
    // First ratios up and down: exp((2 a h - h^2) k) and exp(-(2 a h + h^2) k) = exp(-2 h^2 k) / the first.
    const double up = Math::exp((2.0 * a * h - h * h) * inv_two_sigma_sq_);
    // The quotient saves an exponential; when `up` is tiny (narrow sigma) it would lose precision or give 0/0.
    const double down = up > 1e-100 ? step / up : Math::exp(-(2.0 * a * h + h * h) * inv_two_sigma_sq_);
    w[nearest] = 1.0;
    double sum = 1.0;
    double ratio = up;  // upwards: g[j+1] = g[j] exp((2 a_j h - h^2) k)
    double g = 1.0;
    for (int j = nearest + 1; j < n; ++j) {
      g *= ratio;
      w[j] = g;
      sum += g;
      ratio *= step;
    }
    ratio = down;  // downwards: g[j-1] = g[j] exp(-(2 a_j h + h^2) k)
    g = 1.0;
    for (int j = nearest - 1; j >= 0; --j) {
      g *= ratio;
      w[j] = g;
      sum += g;
      ratio *= step;
    }
    const double inv_sum = 1.0 / sum;  // sum >= 1
    for (int j = 0; j < n; ++j) w[j] *= inv_sum;
  }

  // value_general for a 2-D grid of N0 x N1 centres: the same operations in the same order, on arrays of the
  // grid's size.
  template <int N0, int N1>
  double grid_value(const State& s, const double* v) const noexcept {
    double w0[N0];
    double w1[N1];
    weights_along<N0>(0, s.x[0], w0);
    weights_along<N1>(1, s.x[1], w1);
    const double* block = v + static_cast<std::ptrdiff_t>(s.selector) * (N0 * N1);
    double total = 0.0;
    for (int j1 = 0; j1 < N1; ++j1) {
      const double outer = 1.0 * w1[j1];  // the general loop's product over dimensions 1 .. D-1, from 1.0
      double inner = 0.0;
      for (int j0 = 0; j0 < N0; ++j0) inner += w0[j0] * block[j1 * N0 + j0];
      total += outer * inner;
    }
    return total;
  }

  using GridValue = double (RbfPotential::*)(const State&, const double*) const noexcept;

  // The unrolled evaluation of an n0 x n1 grid, or nullptr when the grid is not among those unrolled.
  static GridValue unrolled_grid_value(int n0, int n1) noexcept {
    return unrolled_grid_value_from<2>(n0, n1);
  }
  template <int N0>
  static GridValue unrolled_grid_value_from(int n0, int n1) noexcept {
    if constexpr (N0 > kMaxUnrolledCentres) {
      return nullptr;
    } else {
      if (n0 != N0) return unrolled_grid_value_from<N0 + 1>(n0, n1);
      switch (n1) {
        case 2: return &RbfPotential::grid_value<N0, 2>;
        case 3: return &RbfPotential::grid_value<N0, 3>;
        case 4: return &RbfPotential::grid_value<N0, 4>;
        case 5: return &RbfPotential::grid_value<N0, 5>;
        default: return nullptr;
      }
    }
  }
  static constexpr int kMaxUnrolledCentres = 5;

  // Next grid index over dimensions 1 .. D-1 (dimension 1 fastest, matching the parameter layout).
  void advance(std::array<int, D>& j) const noexcept {
    for (std::size_t d = 1; d < D; ++d) {
      if (++j[d] < config_.centres[d]) return;
      j[d] = 0;
    }
  }

  Config config_;
  int parameters_per_selector_ = 0;
  int num_parameters_ = 0;
  double inv_two_sigma_sq_ = 0.0;        // k = 1 / (2 sigma^2)
  std::array<double, D> spacing_{};      // h_d = 1 / (n_d - 1), the distance between neighbouring centres
  std::array<double, D> step_factor_{};  // exp(-2 h_d^2 k)
  std::array<std::array<double, max_centres_per_dimension>, D> centre_{};
  GridValue grid_value_ = nullptr;  // set for the unrolled 2-D grids
};

}  // namespace embevo
