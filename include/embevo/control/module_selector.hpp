// The top layer of the two-layered control architecture (paper Section 2.2, Figure 3, Algorithm 2 line 7):
// a linear neural network whose weights are genes selects the learning module m = argmax_j sum_i w_ji x_i.
// With only two modules the paper uses one output unit and a threshold instead (Section 3.4, lines 7a-7d):
//   7a if w x <= 0 then   7b m = 1   7c else   7d m = 2
// (the survival task's module 1 is foraging, module 2 mating). Modules are numbered from 0 here: the paper's
// module 1 is 0, module 2 is 1.
//
// Both selectors hold a view of their weights (usually GenotypeLayout::view(genotype, "w")), never a copy:
// the genotype must outlive the selector and not be resized while it is in use.
#pragma once

#include <Eigen/Core>

#include <cassert>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

namespace embevo {

// m = argmax(w x), w of size N_m x N_x stored row-major: module j's weights are weights[j*N_x, (j+1)*N_x).
// Ties go to the lowest module index (the first maximal output), so the choice is deterministic.
template <int NumInputs, int NumModules>
class LinearModuleSelector {
  static_assert(NumInputs >= 1, "LinearModuleSelector needs at least one input");
  static_assert(NumModules >= 1, "LinearModuleSelector needs at least one module");

 public:
  static constexpr int num_inputs = NumInputs;
  static constexpr int num_modules = NumModules;
  using Input = Eigen::Matrix<double, NumInputs, 1>;
  using Output = Eigen::Matrix<double, NumModules, 1>;

  // Throws std::invalid_argument unless weights holds N_m * N_x values.
  explicit LinearModuleSelector(std::span<const double> weights) : weights_(weights) {
    if (weights.size() != static_cast<std::size_t>(NumInputs) * NumModules) {
      throw std::invalid_argument("LinearModuleSelector: weights must hold N_m * N_x = " +
                                  std::to_string(NumModules) + " * " + std::to_string(NumInputs) + " = " +
                                  std::to_string(NumInputs * NumModules) + " values (got " +
                                  std::to_string(weights.size()) + ")");
    }
  }

  // The network's outputs w x, one per module.
  [[nodiscard]] Output outputs(const Input& x) const noexcept {
    assert(!x.hasNaN());
    return weight_matrix() * x;
  }

  // Algorithm 2 line 7: m = argmax_j (w x)_j, the first maximal output on ties.
  [[nodiscard]] int select(const Input& x) const noexcept {
    const Output out = outputs(x);
    assert(!out.hasNaN());  // NaN weights
    int best = 0;
    for (int j = 1; j < NumModules; ++j) {
      if (out(j) > out(best)) best = j;
    }
    return best;
  }

  // The weights w (a view, usually of the genotype's w segment).
  [[nodiscard]] std::span<const double> weights() const noexcept { return weights_; }

 private:
  // A single column is the same in either storage order; Eigen only allows column-major for it.
  static constexpr int storage = (NumInputs == 1 && NumModules != 1) ? Eigen::ColMajor : Eigen::RowMajor;
  using WeightMatrix = Eigen::Matrix<double, NumModules, NumInputs, storage>;

  [[nodiscard]] Eigen::Map<const WeightMatrix> weight_matrix() const noexcept {
    return Eigen::Map<const WeightMatrix>(weights_.data());
  }

  std::span<const double> weights_;
};

// Section 3.4's single output unit: w x <= threshold -> module 0, else module 1 (the paper's modules 1 and 2).
// The paper's threshold is 0.
template <int NumInputs>
class ThresholdModuleSelector {
  static_assert(NumInputs >= 1, "ThresholdModuleSelector needs at least one input");

 public:
  static constexpr int num_inputs = NumInputs;
  static constexpr int num_modules = 2;
  using Input = Eigen::Matrix<double, NumInputs, 1>;

  // Throws std::invalid_argument unless weights holds N_x values and the threshold is finite.
  explicit ThresholdModuleSelector(std::span<const double> weights, double threshold = 0.0)
      : weights_(weights), threshold_(threshold) {
    if (weights.size() != static_cast<std::size_t>(NumInputs)) {
      throw std::invalid_argument("ThresholdModuleSelector: weights must hold N_x = " + std::to_string(NumInputs) +
                                  " values (got " + std::to_string(weights.size()) + ")");
    }
    if (!std::isfinite(threshold)) {
      throw std::invalid_argument("ThresholdModuleSelector: threshold must be finite");
    }
  }

  // The single output w x.
  [[nodiscard]] double output(const Input& x) const noexcept {
    assert(!x.hasNaN());
    const double y = Eigen::Map<const Input>(weights_.data()).dot(x);
    assert(!std::isnan(y));  // NaN weights
    return y;
  }

  // Lines 7a-7d: 0 if w x <= threshold, else 1.
  [[nodiscard]] int select(const Input& x) const noexcept { return output(x) <= threshold_ ? 0 : 1; }

  // The weights w (a view) and the threshold of line 7a.
  [[nodiscard]] std::span<const double> weights() const noexcept { return weights_; }
  [[nodiscard]] double threshold() const noexcept { return threshold_; }

 private:
  std::span<const double> weights_;
  double threshold_;
};

}  // namespace embevo
