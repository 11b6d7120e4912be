// The survival task's genotype (Section 3.5), built from the library's generic GenotypeLayout: 51 real-valued
// genes, G1:5 the selector network's weights w, G6:20 the foraging shaping parameters v^1, G21:47 the mating
// shaping parameters v^2, G48 alpha (initialized in [0, 1/3]), G49 gamma, G50 lambda and G51 tau (each
// initialized in [0, 1]). w and v are drawn from N(0, 0.1^2). "The genes representing the metaparameters were
// limited to their initial ranges, except for tau, for which only the lower initial limit, 0, was enforced."
#pragma once

#include <embevo/evolution/genotype.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace survival {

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
  int num_selector_weights = 5;                 // |w| = N_x (one output unit, Section 3.4)
  int num_foraging_shaping = 15;                // |v^1| = 4 x 3 RBFs + 3 not-visible states
  int num_mating_shaping = 27;                  // |v^2| = 2 x (4 x 3) RBFs + 3 not-visible states
  embevo::GaussianInit weight_init{0.0, 0.1};   // init of w (unbounded)
  embevo::GaussianInit shaping_init{0.0, 0.1};  // init of v^1 and v^2 (unbounded)
  embevo::UniformInit alpha_init{0.0, 1.0 / 3.0};
  // The bounds alpha is kept in: none given, its initial range (Section 3.5, "limited to their initial ranges");
  // or e.g. [0, 1], the range Section 2.3.3 gives for a learning rate.
  std::optional<embevo::Bounds> alpha_bounds{};
  embevo::UniformInit gamma_init{0.0, 1.0};
  embevo::UniformInit lambda_init{0.0, 1.0};
  embevo::UniformInit tau_init{0.0, 1.0};
};

// The layout of PaperGenotypeConfig: w, v^1, v^2 unbounded; alpha kept in alpha_bounds (by default its init
// range); gamma and lambda bounded to their init ranges; tau to its lower init limit only. Throws
// std::invalid_argument (from GenotypeLayout::add, naming the segment) for a size < 1 or an invalid range.
[[nodiscard]] inline embevo::GenotypeLayout paper_genotype_layout(const PaperGenotypeConfig& config = {}) {
  using embevo::Bounds;
  embevo::GenotypeLayout layout;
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

// Where the paper's segments sit in a layout, looked up once: the segments w, v^1 and v^2 and the offsets of
// the four metaparameter genes. Throws std::invalid_argument (GenotypeLayout::segment, naming the segment and
// the layout's segments) when the layout lacks one.
struct PaperSegments {
  embevo::Segment w;           // G1:5
  embevo::Segment v_foraging;  // G6:20
  embevo::Segment v_mating;    // G21:47
  int alpha;                   // G48
  int gamma;                   // G49
  int lambda;                  // G50
  int tau;                     // G51

  explicit PaperSegments(const embevo::GenotypeLayout& layout)
      : w(layout.segment(paper_segment::w)),
        v_foraging(layout.segment(paper_segment::v_foraging)),
        v_mating(layout.segment(paper_segment::v_mating)),
        alpha(layout.segment(paper_segment::alpha).offset),
        gamma(layout.segment(paper_segment::gamma).offset),
        lambda(layout.segment(paper_segment::lambda).offset),
        tau(layout.segment(paper_segment::tau).offset) {}
};

}  // namespace survival
