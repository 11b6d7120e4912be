// The genotype of a virtual agent and its layout: named segments of real-valued genes, each with the
// distribution it is initialized from and the bounds it is kept in. The layout knows no task: the paper's
// 51-gene layout (Section 3.5) is built from it by the survival example (examples/survival/task/genotype_layout.hpp).
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011), Section 3.5: real-valued genes, the connection weights and
// shaping parameters drawn from N(0, 0.1^2), the metaparameters uniformly from their initial ranges and "limited to
// their initial ranges" (bounds). Random genotypes are drawn in Algorithm 1 lines 1 and 21.
#pragma once

#include <embevo/detail/format.hpp>
#include <embevo/random/distributions.hpp>

#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace embevo {

using Genotype = std::vector<double>;

// Gene_i ~ N(mean, stddev^2).
struct GaussianInit {
  double mean = 0.0;
  double stddev = 0.1;
};

// Gene_i ~ U[lo, hi).
struct UniformInit {
  double lo = 0.0;
  double hi = 1.0;
};

using InitDistribution = std::variant<GaussianInit, UniformInit>;

// The closed interval a gene is kept in; either end may be infinite.
struct Bounds {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();

  // No bound (the paper's w and v), both ends (alpha, gamma, lambda), or a lower end only (tau).
  [[nodiscard]] static constexpr Bounds none() noexcept { return Bounds{}; }
  [[nodiscard]] static constexpr Bounds both(double lo, double hi) noexcept { return Bounds{lo, hi}; }
  [[nodiscard]] static constexpr Bounds lower_only(double lo) noexcept {
    return Bounds{lo, std::numeric_limits<double>::infinity()};
  }

  // x moved to the nearest end if outside [lower, upper].
  [[nodiscard]] constexpr double clamp(double x) const noexcept {
    return x < lower ? lower : (x > upper ? upper : x);
  }
  // lower <= x <= upper (false for NaN).
  [[nodiscard]] constexpr bool contains(double x) const noexcept { return x >= lower && x <= upper; }
};

// A named run of genes: genotype[offset .. offset + size), drawn from `init` and kept in `bounds`.
struct Segment {
  std::string name;
  int offset = 0;  // index of the segment's first gene in the genotype
  int size = 0;    // number of genes
  InitDistribution init;
  Bounds bounds;
};

namespace detail {

template <RandomEngine64 G>
double draw_gene(const InitDistribution& init, G& rng) noexcept {
  if (const auto* gaussian = std::get_if<GaussianInit>(&init)) return normal(rng, gaussian->mean, gaussian->stddev);
  const auto* uniform = std::get_if<UniformInit>(&init);
  assert(uniform != nullptr);
  return uniform_real(rng, uniform->lo, uniform->hi);
}

}  // namespace detail

// The segments of a genotype, in gene order, with per-gene bounds precomputed for clamp().
class GenotypeLayout {
 public:
  // Appends a segment of `size` genes after the existing ones. Throws std::invalid_argument for an empty or
  // duplicate name, size < 1, a non-finite or reversed init distribution, or reversed/NaN bounds.
  GenotypeLayout& add(std::string name, int size, InitDistribution init, Bounds bounds = Bounds::none()) {
    if (name.empty()) throw std::invalid_argument("GenotypeLayout::add: segment name must not be empty");
    for (const Segment& s : segments_) {
      if (s.name == name) throw std::invalid_argument("GenotypeLayout::add: segment '" + name + "' already exists");
    }
    if (size < 1) {
      throw std::invalid_argument("GenotypeLayout::add: segment '" + name + "' size must be >= 1 (got " +
                                  std::to_string(size) + ")");
    }
    if (const auto* gaussian = std::get_if<GaussianInit>(&init)) {
      if (!std::isfinite(gaussian->mean) || !std::isfinite(gaussian->stddev) || gaussian->stddev < 0.0) {
        throw std::invalid_argument("GenotypeLayout::add: segment '" + name +
                                    "' GaussianInit needs a finite mean and a finite stddev >= 0 (got mean " +
                                    detail::format_double(gaussian->mean) + ", stddev " +
                                    detail::format_double(gaussian->stddev) + ")");
      }
    } else {
      const auto& uniform = std::get<UniformInit>(init);
      if (!std::isfinite(uniform.lo) || !std::isfinite(uniform.hi) || uniform.lo > uniform.hi) {
        throw std::invalid_argument("GenotypeLayout::add: segment '" + name +
                                    "' UniformInit needs finite lo <= hi (got [" + detail::format_double(uniform.lo) +
                                    ", " + detail::format_double(uniform.hi) + "])");
      }
    }
    if (std::isnan(bounds.lower) || std::isnan(bounds.upper) || bounds.lower > bounds.upper) {
      throw std::invalid_argument("GenotypeLayout::add: segment '" + name + "' bounds need lower <= upper (got [" +
                                  detail::format_double(bounds.lower) + ", " + detail::format_double(bounds.upper) +
                                  "])");
    }
    const int offset = size_;
    size_ += size;
    lower_.insert(lower_.end(), static_cast<std::size_t>(size), bounds.lower);
    upper_.insert(upper_.end(), static_cast<std::size_t>(size), bounds.upper);
    segments_.push_back(Segment{std::move(name), offset, size, init, bounds});
    return *this;
  }

  // Total number of genes.
  [[nodiscard]] int size() const noexcept { return size_; }
  // The segments, in gene order.
  [[nodiscard]] const std::vector<Segment>& segments() const noexcept { return segments_; }

  // Whether a segment is named `name`.
  [[nodiscard]] bool has_segment(std::string_view name) const noexcept { return find(name) != nullptr; }

  // Throws std::invalid_argument naming the segment (and listing the known ones) if there is none.
  [[nodiscard]] const Segment& segment(std::string_view name) const {
    if (const Segment* s = find(name)) return *s;
    std::string known;
    for (const Segment& s : segments_) known += (known.empty() ? "" : ", ") + s.name;
    throw std::invalid_argument("GenotypeLayout: no segment named '" + std::string(name) + "' (segments: " +
                                (known.empty() ? std::string("none") : known) + ")");
  }

  // The genes of segment `s` inside `g`: a view into g's storage, never a copy. Valid while g is not resized.
  [[nodiscard]] std::span<const double> view(const Genotype& g, const Segment& s) const noexcept {
    assert(static_cast<int>(g.size()) == size_);
    return std::span<const double>(g.data() + s.offset, static_cast<std::size_t>(s.size));
  }
  [[nodiscard]] std::span<const double> view(const Genotype& g, std::string_view name) const {
    return view(g, segment(name));
  }
  // Writable views, for tools that edit a segment in place (bounds are not enforced through them).
  [[nodiscard]] std::span<double> mutable_view(Genotype& g, const Segment& s) const noexcept {
    assert(static_cast<int>(g.size()) == size_);
    return std::span<double>(g.data() + s.offset, static_cast<std::size_t>(s.size));
  }
  [[nodiscard]] std::span<double> mutable_view(Genotype& g, std::string_view name) const {
    return mutable_view(g, segment(name));
  }

  // Per-gene bounds (precomputed when segments are added).
  [[nodiscard]] double bound_lower(int gene) const noexcept {
    assert(gene >= 0 && gene < size_);
    return lower_[static_cast<std::size_t>(gene)];
  }
  [[nodiscard]] double bound_upper(int gene) const noexcept {
    assert(gene >= 0 && gene < size_);
    return upper_[static_cast<std::size_t>(gene)];
  }

  // A random genotype (Algorithm 1 lines 1 and 21): every gene drawn from its segment's init distribution, in
  // gene order, then clamped to its bounds (a Gaussian init may otherwise leave a bounded segment's range).
  template <RandomEngine64 G>
  [[nodiscard]] Genotype random(G& rng) const {
    Genotype g(static_cast<std::size_t>(size_));
    randomize(g, rng);
    return g;
  }

  // Same as random(), into existing storage: resizes g to size() (no allocation when its capacity suffices).
  template <RandomEngine64 G>
  void randomize(Genotype& g, G& rng) const {
    g.resize(static_cast<std::size_t>(size_));
    for (const Segment& s : segments_) {
      for (int i = s.offset; i < s.offset + s.size; ++i) {
        g[static_cast<std::size_t>(i)] = s.bounds.clamp(detail::draw_gene(s.init, rng));
      }
    }
  }

  // Enforces every gene's bounds.
  void clamp(Genotype& g) const noexcept {
    assert(static_cast<int>(g.size()) == size_);
    for (std::size_t i = 0; i < g.size(); ++i) {
      assert(!std::isnan(g[i]));
      const double x = g[i];
      g[i] = x < lower_[i] ? lower_[i] : (x > upper_[i] ? upper_[i] : x);
    }
  }

  // True when g has size() genes, each inside its bounds.
  [[nodiscard]] bool within_bounds(const Genotype& g) const noexcept {
    if (static_cast<int>(g.size()) != size_) return false;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (!(g[i] >= lower_[i] && g[i] <= upper_[i])) return false;
    }
    return true;
  }

 private:
  [[nodiscard]] const Segment* find(std::string_view name) const noexcept {
    for (const Segment& s : segments_) {
      if (s.name == name) return &s;
    }
    return nullptr;
  }

  std::vector<Segment> segments_;
  std::vector<double> lower_;
  std::vector<double> upper_;
  int size_ = 0;
};

}  // namespace embevo
