// The genotype of a virtual agent and its layout: named segments of real-valued genes, each with the
// distribution it is initialized from and the bounds it is kept in.
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011), Section 3.5. The genotype G consists of 51 real-valued
// genes: G1:5 the neural network weights w, G6:20 the foraging shaping parameters v^1, G21:47 the mating
// shaping parameters v^2, G48 alpha (initialized in [0, 1/3]), G49 gamma, G50 lambda and G51 tau (each
// initialized in [0, 1]). w and v are drawn from N(0, 0.1^2). "The genes representing the metaparameters
// were limited to their initial ranges, except for tau, for which only the lower initial limit, 0, was
// enforced." Random genotypes are drawn in Algorithm 1 lines 1 and 21.
#pragma once

#include <embevo/random/distributions.hpp>

#include <cassert>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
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

  [[nodiscard]] static constexpr Bounds none() noexcept { return Bounds{}; }
  [[nodiscard]] static constexpr Bounds both(double lo, double hi) noexcept { return Bounds{lo, hi}; }
  [[nodiscard]] static constexpr Bounds lower_only(double lo) noexcept {
    return Bounds{lo, std::numeric_limits<double>::infinity()};
  }

  [[nodiscard]] constexpr double clamp(double x) const noexcept {
    return x < lower ? lower : (x > upper ? upper : x);
  }
  [[nodiscard]] constexpr bool contains(double x) const noexcept { return x >= lower && x <= upper; }
};

struct Segment {
  std::string name;
  int offset = 0;  // index of the segment's first gene in the genotype
  int size = 0;    // number of genes
  InitDistribution init;
  Bounds bounds;
};

namespace detail {

// Shortest round-trip text of a double, for one-line error messages.
inline std::string format_double(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (result.ec != std::errc{}) return "?";
  return std::string(buffer, result.ptr);
}

template <RandomEngine64 G>
double draw_gene(const InitDistribution& init, G& rng) noexcept {
  if (const auto* gaussian = std::get_if<GaussianInit>(&init)) return normal(rng, gaussian->mean, gaussian->stddev);
  const auto* uniform = std::get_if<UniformInit>(&init);
  assert(uniform != nullptr);
  return uniform_real(rng, uniform->lo, uniform->hi);
}

}  // namespace detail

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
  [[nodiscard]] const std::vector<Segment>& segments() const noexcept { return segments_; }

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

// The names of the paper's segments, in genotype order.
namespace paper_segment {
inline constexpr std::string_view w = "w";                    // G1:5, neural network weights
inline constexpr std::string_view v_foraging = "v_foraging";  // G6:20, shaping parameters v^1
inline constexpr std::string_view v_mating = "v_mating";      // G21:47, shaping parameters v^2
inline constexpr std::string_view alpha = "alpha";            // G48, learning rate
inline constexpr std::string_view gamma = "gamma";            // G49, discount factor
inline constexpr std::string_view lambda = "lambda";          // G50, trace-decay rate
inline constexpr std::string_view tau = "tau";                // G51, softmax temperature
}  // namespace paper_segment

// Section 3.5's genotype, every size, sigma and range a parameter whose default is the paper's value.
struct PaperGenotypeConfig {
  int num_selector_weights = 5;         // |w| = N_x (one output unit, Section 3.4)
  int num_foraging_shaping = 15;        // |v^1| = 4 x 3 RBFs + 3 not-visible states
  int num_mating_shaping = 27;          // |v^2| = 2 x (4 x 3) RBFs + 3 not-visible states
  GaussianInit weight_init{0.0, 0.1};   // init of w (unbounded)
  GaussianInit shaping_init{0.0, 0.1};  // init of v^1 and v^2 (unbounded)
  UniformInit alpha_init{0.0, 1.0 / 3.0};
  // The bounds alpha is kept in: none given, its initial range (Section 3.5, "limited to their initial ranges");
  // or e.g. [0, 1], the range Section 2.3.3 gives for a learning rate.
  std::optional<Bounds> alpha_bounds{};
  UniformInit gamma_init{0.0, 1.0};
  UniformInit lambda_init{0.0, 1.0};
  UniformInit tau_init{0.0, 1.0};
};

// w, v^1, v^2 unbounded; alpha kept in alpha_bounds (by default its init range); gamma and lambda bounded to
// their init ranges; tau to its lower init limit only.
[[nodiscard]] inline GenotypeLayout paper_genotype_layout(const PaperGenotypeConfig& config = {}) {
  GenotypeLayout layout;
  layout.add(std::string(paper_segment::w), config.num_selector_weights, config.weight_init)
      .add(std::string(paper_segment::v_foraging), config.num_foraging_shaping, config.shaping_init)
      .add(std::string(paper_segment::v_mating), config.num_mating_shaping, config.shaping_init)
      .add(std::string(paper_segment::alpha), 1, config.alpha_init,
           config.alpha_bounds.value_or(Bounds::both(config.alpha_init.lo, config.alpha_init.hi)))
      .add(std::string(paper_segment::gamma), 1, config.gamma_init,
           Bounds::both(config.gamma_init.lo, config.gamma_init.hi))
      .add(std::string(paper_segment::lambda), 1, config.lambda_init,
           Bounds::both(config.lambda_init.lo, config.lambda_init.hi))
      .add(std::string(paper_segment::tau), 1, config.tau_init, Bounds::lower_only(config.tau_init.lo));
  return layout;
}

}  // namespace embevo
