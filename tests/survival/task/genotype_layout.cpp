// The survival task's genotype (examples/survival/task/genotype_layout.hpp): by default exactly Section 3.5's
// layout (written out gene by gene in tests/support/section35_layout.hpp), and every size and range a parameter.
#include "survival/task/genotype_layout.hpp"

#include "support/section35_layout.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <variant>

using embevo::GenotypeLayout;
using embevo::UniformInit;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

bool same_init(const embevo::InitDistribution& a, const embevo::InitDistribution& b) {
  if (a.index() != b.index()) return false;
  if (const auto* ga = std::get_if<embevo::GaussianInit>(&a)) {
    const auto& gb = std::get<embevo::GaussianInit>(b);
    return ga->mean == gb.mean && ga->stddev == gb.stddev;
  }
  const auto& ua = std::get<UniformInit>(a);
  const auto& ub = std::get<UniformInit>(b);
  return ua.lo == ub.lo && ua.hi == ub.hi;
}

}  // namespace

TEST_CASE("paper_genotype_layout() is Section 3.5's 51 genes: names, offsets, sizes, inits and bounds") {
  const GenotypeLayout layout = survival::paper_genotype_layout();
  const GenotypeLayout expected = support::section35_layout();
  CHECK(layout.size() == 51);
  REQUIRE(layout.segments().size() == expected.segments().size());
  for (std::size_t k = 0; k < expected.segments().size(); ++k) {
    const embevo::Segment& s = layout.segments()[k];
    const embevo::Segment& e = expected.segments()[k];
    INFO("segment " << e.name);
    CHECK(s.name == e.name);
    CHECK(s.offset == e.offset);
    CHECK(s.size == e.size);
    CHECK(same_init(s.init, e.init));
    CHECK(s.bounds.lower == e.bounds.lower);
    CHECK(s.bounds.upper == e.bounds.upper);
  }
  // The names in paper_segment, in genotype order (G1:5, G6:20, G21:47, G48, G49, G50, G51).
  CHECK(layout.segment(survival::paper_segment::w).offset == 0);
  CHECK(layout.segment(survival::paper_segment::v_foraging).offset == 5);
  CHECK(layout.segment(survival::paper_segment::v_mating).offset == 20);
  CHECK(layout.segment(survival::paper_segment::alpha).offset == 47);
  CHECK(layout.segment(survival::paper_segment::gamma).offset == 48);
  CHECK(layout.segment(survival::paper_segment::lambda).offset == 49);
  CHECK(layout.segment(survival::paper_segment::tau).offset == 50);
}

TEST_CASE("PaperGenotypeConfig varies sizes and ranges") {
  survival::PaperGenotypeConfig config;
  config.num_selector_weights = 10;  // e.g. a two-output linear selector over five inputs
  config.alpha_init = UniformInit{0.0, 0.5};
  config.tau_init = UniformInit{0.1, 2.0};
  const GenotypeLayout layout = survival::paper_genotype_layout(config);
  CHECK(layout.size() == 56);
  CHECK(layout.segment("v_foraging").offset == 10);
  CHECK(layout.segment("alpha").offset == 52);
  CHECK(layout.bound_upper(52) == 0.5);
  CHECK(layout.bound_lower(55) == 0.1);
  CHECK(layout.bound_upper(55) == inf);
}

TEST_CASE("PaperGenotypeConfig: alpha's bounds apart from its init range; w and v initialized apart") {
  survival::PaperGenotypeConfig config;
  CHECK_FALSE(config.alpha_bounds.has_value());  // Section 3.5: "limited to their initial ranges"
  config.alpha_bounds = embevo::Bounds::both(0.0, 1.0);  // Section 2.3.3's range of a learning rate
  config.weight_init = embevo::GaussianInit{0.0, 0.0};
  config.shaping_init = embevo::GaussianInit{1.5, 0.0};
  const GenotypeLayout layout = survival::paper_genotype_layout(config);
  const int alpha = layout.segment("alpha").offset;
  CHECK(layout.bound_upper(alpha) == 1.0);
  CHECK(layout.bound_lower(alpha) == 0.0);
  embevo::Rng rng(4);
  const auto g = layout.random(rng);
  CHECK(g[static_cast<std::size_t>(alpha)] <= 1.0 / 3.0);  // still initialized in [0, 1/3)
  for (int i = 0; i < 5; ++i) CHECK(g[static_cast<std::size_t>(i)] == 0.0);    // w ~ N(0, 0)
  for (int i = 5; i < 47; ++i) CHECK(g[static_cast<std::size_t>(i)] == 1.5);   // v ~ N(1.5, 0)
}


TEST_CASE("PaperSegments: where Section 3.5's segments sit (G1:5, G6:20, G21:47, G48-G51 as 0-based offsets)") {
  const survival::PaperSegments g(survival::paper_genotype_layout());
  CHECK(g.w.offset == 0);
  CHECK(g.w.size == 5);
  CHECK(g.v_foraging.offset == 5);
  CHECK(g.v_foraging.size == 15);
  CHECK(g.v_mating.offset == 20);
  CHECK(g.v_mating.size == 27);
  CHECK(g.alpha == 47);
  CHECK(g.gamma == 48);
  CHECK(g.lambda == 49);
  CHECK(g.tau == 50);
  // Other sizes move the offsets: 3 weights, 4 and 6 shaping genes -> v^1 at 3, v^2 at 7, alpha at 13.
  survival::PaperGenotypeConfig c;
  c.num_selector_weights = 3;
  c.num_foraging_shaping = 4;
  c.num_mating_shaping = 6;
  const survival::PaperSegments h(survival::paper_genotype_layout(c));
  CHECK(h.v_foraging.offset == 3);
  CHECK(h.v_mating.offset == 7);
  CHECK(h.alpha == 13);
  CHECK(h.tau == 16);
  // A layout without tau is refused, naming it.
  embevo::GenotypeLayout partial;
  partial.add("w", 5, embevo::GaussianInit{0.0, 0.1})
      .add("v_foraging", 15, embevo::GaussianInit{0.0, 0.1})
      .add("v_mating", 27, embevo::GaussianInit{0.0, 0.1})
      .add("alpha", 1, embevo::UniformInit{0.0, 0.3})
      .add("gamma", 1, embevo::UniformInit{0.0, 1.0})
      .add("lambda", 1, embevo::UniformInit{0.0, 1.0});
  CHECK_THROWS_WITH(survival::PaperSegments(partial), Catch::Contains("'tau'"));
}
