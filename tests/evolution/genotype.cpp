#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using embevo::Bounds;
using embevo::GaussianInit;
using embevo::Genotype;
using embevo::GenotypeLayout;
using embevo::Rng;
using embevo::UniformInit;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Moments {
  double mean = 0.0;
  double sd = 0.0;
  double min = inf;
  double max = -inf;
};

// Mean, standard deviation, min and max of genes [first, first + count) over many genotypes.
Moments moments(const std::vector<Genotype>& genotypes, int first, int count) {
  Moments m;
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (const Genotype& g : genotypes) {
    for (int i = first; i < first + count; ++i) {
      const double x = g[static_cast<std::size_t>(i)];
      sum += x;
      sum_sq += x * x;
      m.min = std::min(m.min, x);
      m.max = std::max(m.max, x);
      ++n;
    }
  }
  m.mean = sum / n;
  m.sd = std::sqrt(sum_sq / n - m.mean * m.mean);
  return m;
}

}  // namespace

TEST_CASE("paper layout: 51 genes in the order and offsets of Section 3.5") {
  const GenotypeLayout layout = embevo::paper_genotype_layout();
  CHECK(layout.size() == 51);
  // G1:5 w, G6:20 v^1, G21:47 v^2, G48 alpha, G49 gamma, G50 lambda, G51 tau (1-based) -> 0-based offsets.
  struct Expected {
    const char* name;
    int offset;
    int size;
  };
  const std::array<Expected, 7> expected{{{"w", 0, 5},
                                          {"v_foraging", 5, 15},
                                          {"v_mating", 20, 27},
                                          {"alpha", 47, 1},
                                          {"gamma", 48, 1},
                                          {"lambda", 49, 1},
                                          {"tau", 50, 1}}};
  REQUIRE(layout.segments().size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    INFO("segment " << expected[k].name);
    CHECK(layout.segments()[k].name == expected[k].name);
    CHECK(layout.segments()[k].offset == expected[k].offset);
    CHECK(layout.segments()[k].size == expected[k].size);
    CHECK(layout.segment(expected[k].name).offset == expected[k].offset);
  }
  CHECK(layout.segment(embevo::paper_segment::tau).offset == 50);
}

TEST_CASE("paper layout: per-gene bounds") {
  const GenotypeLayout layout = embevo::paper_genotype_layout();
  for (int i = 0; i < 47; ++i) {  // w, v^1, v^2 are unbounded
    CHECK(layout.bound_lower(i) == -inf);
    CHECK(layout.bound_upper(i) == inf);
  }
  CHECK(layout.bound_lower(47) == 0.0);  // alpha in [0, 1/3]
  CHECK(layout.bound_upper(47) == 1.0 / 3.0);
  CHECK(layout.bound_lower(48) == 0.0);  // gamma in [0, 1]
  CHECK(layout.bound_upper(48) == 1.0);
  CHECK(layout.bound_lower(49) == 0.0);  // lambda in [0, 1]
  CHECK(layout.bound_upper(49) == 1.0);
  CHECK(layout.bound_lower(50) == 0.0);  // tau: only the lower init limit is enforced
  CHECK(layout.bound_upper(50) == inf);
}

TEST_CASE("paper layout: clamp enforces alpha, gamma, lambda ranges and tau >= 0 only") {
  const GenotypeLayout layout = embevo::paper_genotype_layout();
  Genotype low(51, -5.0);
  layout.clamp(low);
  for (int i = 0; i < 47; ++i) CHECK(low[static_cast<std::size_t>(i)] == -5.0);
  CHECK(low[47] == 0.0);
  CHECK(low[48] == 0.0);
  CHECK(low[49] == 0.0);
  CHECK(low[50] == 0.0);

  Genotype high(51, 5.0);
  layout.clamp(high);
  for (int i = 0; i < 47; ++i) CHECK(high[static_cast<std::size_t>(i)] == 5.0);
  CHECK(high[47] == 1.0 / 3.0);
  CHECK(high[48] == 1.0);
  CHECK(high[49] == 1.0);
  CHECK(high[50] == 5.0);  // tau is unbounded above

  Genotype inside(51, 0.2);
  layout.clamp(inside);
  for (const double x : inside) CHECK(x == 0.2);
  CHECK(layout.within_bounds(inside));
  CHECK_FALSE(layout.within_bounds(Genotype(51, 0.5)));  // alpha = 0.5 > 1/3
  CHECK_FALSE(layout.within_bounds(Genotype(50, 0.0)));  // wrong length
}

TEST_CASE("paper layout: initial distributions (fixed seed, 20000 genotypes)") {
  const GenotypeLayout layout = embevo::paper_genotype_layout();
  Rng rng(20110101);
  std::vector<Genotype> genotypes;
  const int n = 20000;
  for (int k = 0; k < n; ++k) genotypes.push_back(layout.random(rng));
  for (const Genotype& g : genotypes) REQUIRE(layout.within_bounds(g));

  SECTION("w and v are N(0, 0.1^2)") {
    // 47 genes x 20000 = 940000 draws: SE(mean) = 0.1 / sqrt(940000) = 1.0e-4, SE(sd) = 0.1 / sqrt(2 * 940000)
    // = 7.3e-5. Allow about 5 SE. Also per segment (5 x 20000 = 1e5 draws for w: SE(mean) = 3.2e-4).
    const Moments all = moments(genotypes, 0, 47);
    CHECK(all.mean == Approx(0.0).margin(5e-4));
    CHECK(all.sd == Approx(0.1).margin(4e-4));
    const Moments w = moments(genotypes, 0, 5);
    CHECK(w.mean == Approx(0.0).margin(1.6e-3));
    CHECK(w.sd == Approx(0.1).margin(1.2e-3));
    const Moments v1 = moments(genotypes, 5, 15);
    CHECK(v1.mean == Approx(0.0).margin(1e-3));
    CHECK(v1.sd == Approx(0.1).margin(7e-4));
    const Moments v2 = moments(genotypes, 20, 27);
    CHECK(v2.mean == Approx(0.0).margin(7e-4));
    CHECK(v2.sd == Approx(0.1).margin(5e-4));
    CHECK(all.min < -0.4);  // a Gaussian, not something bounded: 4 sigma occurs ~30 times in 940000
    CHECK(all.max > 0.4);
  }

  SECTION("alpha is U[0, 1/3]") {
    // Mean 1/6, sd (1/3)/sqrt(12) = 0.0962; SE(mean) = 0.0962 / sqrt(20000) = 6.8e-4.
    const Moments alpha = moments(genotypes, 47, 1);
    CHECK(alpha.mean == Approx(1.0 / 6.0).margin(3.4e-3));
    CHECK(alpha.sd == Approx(1.0 / 3.0 / std::sqrt(12.0)).margin(2e-3));
    CHECK(alpha.min >= 0.0);
    CHECK(alpha.max <= 1.0 / 3.0);
    CHECK(alpha.min < 0.001);  // fills the range: P(min > 0.001) = (1 - 0.003)^20000 ~ 0
    CHECK(alpha.max > 1.0 / 3.0 - 0.001);
    // Ten equal bins of [0, 1/3]: chi-square, 9 degrees of freedom, P(chi2 > 27.88) = 0.001.
    std::array<int, 10> bins{};
    for (const Genotype& g : genotypes) ++bins[static_cast<std::size_t>(std::min(9, static_cast<int>(g[47] * 30.0)))];
    double chi2 = 0.0;
    for (const int c : bins) chi2 += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
    CHECK(chi2 < 27.88);
  }

  SECTION("gamma, lambda and tau are U[0, 1]") {
    // Mean 1/2, sd 1/sqrt(12) = 0.2887; SE(mean) = 0.2887 / sqrt(20000) = 2.0e-3.
    for (int gene = 48; gene <= 50; ++gene) {
      INFO("gene " << gene);
      const Moments m = moments(genotypes, gene, 1);
      CHECK(m.mean == Approx(0.5).margin(0.01));
      CHECK(m.sd == Approx(1.0 / std::sqrt(12.0)).margin(6e-3));
      CHECK(m.min >= 0.0);
      CHECK(m.max < 1.0);
      CHECK(m.max > 0.999);
    }
  }
}

TEST_CASE("view is a view into the genotype, not a copy") {
  const GenotypeLayout layout = embevo::paper_genotype_layout();
  Rng rng(5);
  Genotype g = layout.random(rng);
  const std::span<const double> v2 = layout.view(g, "v_mating");
  CHECK(v2.data() == g.data() + 20);
  CHECK(v2.size() == 27);
  g[20] = 123.0;
  CHECK(v2[0] == 123.0);
  const std::span<const double> tau = layout.view(g, layout.segment("tau"));
  CHECK(tau.data() == g.data() + 50);
  CHECK(tau.size() == 1);
  const std::span<double> w = layout.mutable_view(g, "w");
  w[4] = -7.0;
  CHECK(g[4] == -7.0);
}

TEST_CASE("randomize reuses storage and draws the same genes as random") {
  const GenotypeLayout layout = embevo::paper_genotype_layout();
  Rng a(99);
  Rng b(99);
  const Genotype fresh = layout.random(a);
  Genotype reused;
  reused.reserve(64);
  const double* storage = reused.data();
  layout.randomize(reused, b);
  CHECK(reused.data() == storage);
  CHECK(reused == fresh);
  // A second draw continues the stream: differs from the first.
  layout.randomize(reused, b);
  CHECK(reused.data() == storage);
  CHECK(reused != fresh);
}

TEST_CASE("random() clamps a Gaussian init to its segment's bounds") {
  GenotypeLayout layout;
  layout.add("x", 1000, GaussianInit{0.0, 1.0}, Bounds::both(-0.5, 0.5));
  Rng rng(8);
  const Genotype g = layout.random(rng);
  int at_bound = 0;
  for (const double x : g) {
    REQUIRE(x >= -0.5);
    REQUIRE(x <= 0.5);
    at_bound += (x == -0.5 || x == 0.5) ? 1 : 0;
  }
  // P(|Z| > 0.5) = 0.6171; binomial SE for 1000 genes = sqrt(0.617 * 0.383 / 1000) = 0.0154; allow 4 SE.
  CHECK(at_bound / 1000.0 == Approx(0.6171).margin(0.062));
}

TEST_CASE("PaperGenotypeConfig varies sizes and ranges") {
  embevo::PaperGenotypeConfig config;
  config.num_selector_weights = 10;  // e.g. a two-output linear selector over five inputs
  config.alpha_init = UniformInit{0.0, 0.5};
  config.tau_init = UniformInit{0.1, 2.0};
  const GenotypeLayout layout = embevo::paper_genotype_layout(config);
  CHECK(layout.size() == 56);
  CHECK(layout.segment("v_foraging").offset == 10);
  CHECK(layout.segment("alpha").offset == 52);
  CHECK(layout.bound_upper(52) == 0.5);
  CHECK(layout.bound_lower(55) == 0.1);
  CHECK(layout.bound_upper(55) == inf);
}

TEST_CASE("PaperGenotypeConfig: alpha's bounds apart from its init range; w and v initialized apart") {
  embevo::PaperGenotypeConfig config;
  CHECK_FALSE(config.alpha_bounds.has_value());  // Section 3.5: "limited to their initial ranges"
  config.alpha_bounds = embevo::Bounds::both(0.0, 1.0);  // Section 2.3.3's range of a learning rate
  config.weight_init = embevo::GaussianInit{0.0, 0.0};
  config.shaping_init = embevo::GaussianInit{1.5, 0.0};
  const GenotypeLayout layout = embevo::paper_genotype_layout(config);
  const int alpha = layout.segment("alpha").offset;
  CHECK(layout.bound_upper(alpha) == 1.0);
  CHECK(layout.bound_lower(alpha) == 0.0);
  embevo::Rng rng(4);
  const auto g = layout.random(rng);
  CHECK(g[static_cast<std::size_t>(alpha)] <= 1.0 / 3.0);  // still initialized in [0, 1/3)
  for (int i = 0; i < 5; ++i) CHECK(g[static_cast<std::size_t>(i)] == 0.0);    // w ~ N(0, 0)
  for (int i = 5; i < 47; ++i) CHECK(g[static_cast<std::size_t>(i)] == 1.5);   // v ~ N(1.5, 0)
}

TEST_CASE("Bounds helpers") {
  CHECK(Bounds::none().clamp(-1e300) == -1e300);
  CHECK(Bounds::both(0.0, 1.0).clamp(1.5) == 1.0);
  CHECK(Bounds::both(0.0, 1.0).clamp(-0.5) == 0.0);
  CHECK(Bounds::both(0.0, 1.0).clamp(0.25) == 0.25);
  CHECK(Bounds::lower_only(0.0).clamp(1e300) == 1e300);
  CHECK(Bounds::lower_only(0.0).clamp(-1e-9) == 0.0);
  CHECK(Bounds::both(0.0, 1.0).contains(1.0));
  CHECK_FALSE(Bounds::both(0.0, 1.0).contains(1.0000001));
}

TEST_CASE("invalid layouts are rejected with a message naming the segment") {
  GenotypeLayout layout;
  layout.add("w", 5, GaussianInit{});
  CHECK_THROWS_WITH(layout.add("w", 3, GaussianInit{}), Catch::Contains("'w'") && Catch::Contains("already exists"));
  CHECK_THROWS_WITH(layout.add("", 3, GaussianInit{}), Catch::Contains("name must not be empty"));
  CHECK_THROWS_WITH(layout.add("v", 0, GaussianInit{}), Catch::Contains("'v'") && Catch::Contains("size"));
  CHECK_THROWS_WITH(layout.add("v", 2, GaussianInit{0.0, -1.0}), Catch::Contains("'v'") && Catch::Contains("stddev"));
  CHECK_THROWS_WITH(layout.add("v", 2, UniformInit{1.0, 0.0}), Catch::Contains("'v'") && Catch::Contains("lo <= hi"));
  CHECK_THROWS_WITH(layout.add("v", 2, UniformInit{}, Bounds::both(1.0, 0.0)),
                    Catch::Contains("'v'") && Catch::Contains("bounds"));
  CHECK_THROWS_AS(layout.add("v", 2, GaussianInit{std::nan(""), 0.1}), std::invalid_argument);
  CHECK(layout.size() == 5);  // failed adds change nothing
  CHECK_THROWS_WITH(layout.segment("gamma"), Catch::Contains("'gamma'") && Catch::Contains("segments: w"));
  const Genotype g(5, 0.0);
  CHECK_THROWS_AS(layout.view(g, "gamma"), std::invalid_argument);
  CHECK_FALSE(layout.has_segment("gamma"));
  CHECK(layout.has_segment("w"));
}
