#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include "support/section35_layout.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using embevo::GaussianInit;
using embevo::GeneticOperatorConfig;
using embevo::GeneticOperators;
using embevo::Genotype;
using embevo::GenotypeLayout;
using embevo::Rng;

namespace {

GenotypeLayout unbounded_layout(int genes) {
  GenotypeLayout layout;
  layout.add("x", genes, GaussianInit{0.0, 1.0});
  return layout;
}

// The cut c of a crossover of a = all 0 and b = all 1: a' = a[0, c) + b[c, n). -1 if a' is not of that form.
int cut_of(const Genotype& a_child, const Genotype& b_child) {
  const int n = static_cast<int>(a_child.size());
  int c = 0;
  while (c < n && a_child[static_cast<std::size_t>(c)] == 0.0) ++c;
  for (int i = 0; i < n; ++i) {
    const double expected_a = i < c ? 0.0 : 1.0;
    if (a_child[static_cast<std::size_t>(i)] != expected_a) return -1;
    if (b_child[static_cast<std::size_t>(i)] != 1.0 - expected_a) return -1;
  }
  return c;
}

}  // namespace

TEST_CASE("one_point_crossover_at swaps the tails from the cut on") {
  Genotype a{1, 2, 3, 4, 5};
  Genotype b{10, 20, 30, 40, 50};
  embevo::one_point_crossover_at(a, b, 2);
  CHECK(a == Genotype{1, 2, 30, 40, 50});
  CHECK(b == Genotype{10, 20, 3, 4, 5});
  embevo::one_point_crossover_at(a, b, 5);  // cut at n: nothing swapped
  CHECK(a == Genotype{1, 2, 30, 40, 50});
}

TEST_CASE("crossover keeps each position's pair of parental genes and is one prefix/suffix swap") {
  const GenotypeLayout layout = support::section35_layout();
  Rng rng(1234);
  for (int trial = 0; trial < 2000; ++trial) {
    const Genotype pa = layout.random(rng);
    const Genotype pb = layout.random(rng);
    Genotype a = pa;
    Genotype b = pb;
    embevo::one_point_crossover(a, b, 1.0, rng);
    // Find the first position where a took b's gene; from there on every gene must be swapped.
    std::size_t c = 0;
    while (c < a.size() && a[c] == pa[c]) ++c;
    REQUIRE(c >= 1);             // cut >= 1: a keeps at least its first gene
    REQUIRE(c <= a.size() - 1);  // p_c = 1 and distinct parents: something is swapped
    for (std::size_t i = 0; i < a.size(); ++i) {
      // multiset {a'_i, b'_i} == {a_i, b_i}
      const bool kept = a[i] == pa[i] && b[i] == pb[i];
      const bool swapped = a[i] == pb[i] && b[i] == pa[i];
      REQUIRE((kept || swapped));
      REQUIRE(swapped == (i >= c));
    }
  }
}

TEST_CASE("the cut point is uniform on {1, ..., n-1} (chi-square, fixed seed)") {
  const int n = 51;
  Rng rng(42);
  std::vector<int> counts(static_cast<std::size_t>(n + 1), 0);
  const int trials = 50000;
  for (int t = 0; t < trials; ++t) {
    Genotype a(n, 0.0);
    Genotype b(n, 1.0);
    embevo::one_point_crossover(a, b, 1.0, rng);
    const int c = cut_of(a, b);
    REQUIRE(c >= 1);
    REQUIRE(c <= n - 1);
    ++counts[static_cast<std::size_t>(c)];
  }
  // 50 equally likely cuts, 1000 expected each; 49 degrees of freedom, P(chi2 > 85.35) = 0.001.
  const double expected = trials / (n - 1.0);
  double chi2 = 0.0;
  for (int c = 1; c <= n - 1; ++c) {
    chi2 += (counts[static_cast<std::size_t>(c)] - expected) * (counts[static_cast<std::size_t>(c)] - expected) /
            expected;
  }
  CHECK(chi2 < 85.35);
  CHECK(counts[0] == 0);
  CHECK(counts[static_cast<std::size_t>(n)] == 0);
}

TEST_CASE("crossover probability: p_c = 0 copies, p_c = 0.3 crosses 30% of the time") {
  Rng rng(7);
  const int n = 20;
  int crossed = 0;
  for (int t = 0; t < 1000; ++t) {
    Genotype a(n, 0.0);
    Genotype b(n, 1.0);
    embevo::one_point_crossover(a, b, 0.0, rng);
    crossed += (a != Genotype(n, 0.0) || b != Genotype(n, 1.0)) ? 1 : 0;
  }
  CHECK(crossed == 0);

  const int trials = 20000;
  crossed = 0;
  for (int t = 0; t < trials; ++t) {
    Genotype a(n, 0.0);
    Genotype b(n, 1.0);
    embevo::one_point_crossover(a, b, 0.3, rng);
    const int c = cut_of(a, b);
    REQUIRE(c >= 1);  // uncrossed: c = n; crossed: 1 <= c <= n-1; never c = 0
    crossed += c < n ? 1 : 0;
  }
  // Binomial SE = sqrt(0.3 * 0.7 / 20000) = 0.0032; allow 4 SE.
  CHECK(crossed / static_cast<double>(trials) == Approx(0.3).margin(0.013));
}

TEST_CASE("crossover of one-gene genotypes changes nothing") {
  Rng rng(3);
  Genotype a{1.0};
  Genotype b{2.0};
  embevo::one_point_crossover(a, b, 1.0, rng);
  CHECK(a == Genotype{1.0});
  CHECK(b == Genotype{2.0});
}

TEST_CASE("mutation rate and step size (fixed seed, 200000 genes)") {
  const GenotypeLayout layout = unbounded_layout(100);
  Rng rng(555);
  long mutated = 0;
  long genes = 0;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int t = 0; t < 2000; ++t) {
    const Genotype before = layout.random(rng);
    Genotype g = before;
    embevo::gaussian_mutation(g, layout, 0.1, 0.1, rng);
    for (std::size_t i = 0; i < g.size(); ++i) {
      ++genes;
      if (g[i] != before[i]) {
        ++mutated;
        const double d = g[i] - before[i];
        sum += d;
        sum_sq += d * d;
      }
    }
  }
  // Rate: binomial SE = sqrt(0.1 * 0.9 / 200000) = 6.7e-4; allow ~4.5 SE.
  CHECK(static_cast<double>(mutated) / genes == Approx(0.1).margin(0.003));
  // Changes ~ N(0, 0.1^2) over ~20000 mutated genes: SE(mean) = 7.1e-4, SE(sd) = 0.1 / sqrt(40000) = 5e-4.
  const double mean = sum / mutated;
  const double sd = std::sqrt(sum_sq / mutated - mean * mean);
  CHECK(mean == Approx(0.0).margin(0.003));
  CHECK(sd == Approx(0.1).margin(0.0025));
}

TEST_CASE("mutation with p_m = 0 or sigma = 0 changes nothing; p_m = 1 changes every gene") {
  const GenotypeLayout layout = unbounded_layout(30);
  Rng rng(10);
  const Genotype before = layout.random(rng);
  Genotype g = before;
  embevo::gaussian_mutation(g, layout, 0.0, 0.1, rng);
  CHECK(g == before);
  embevo::gaussian_mutation(g, layout, 1.0, 0.0, rng);
  CHECK(g == before);
  embevo::gaussian_mutation(g, layout, 1.0, 0.1, rng);
  for (std::size_t i = 0; i < g.size(); ++i) CHECK(g[i] != before[i]);
}

TEST_CASE("mutation enforces the layout's bounds afterwards") {
  const GenotypeLayout layout = support::section35_layout();
  Rng rng(77);
  int alpha_at_top = 0;
  int tau_above_one = 0;
  int w_far = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    Genotype g(51, 0.0);
    g[47] = 1.0 / 3.0;  // alpha at its upper bound
    g[48] = 1.0;        // gamma at its upper bound
    g[49] = 0.0;        // lambda at its lower bound
    g[50] = 1.0;        // tau at its initial upper limit, which is not a bound
    embevo::gaussian_mutation(g, layout, 1.0, 1.0, rng);
    REQUIRE(layout.within_bounds(g));
    alpha_at_top += g[47] == 1.0 / 3.0 ? 1 : 0;
    tau_above_one += g[50] > 1.0 ? 1 : 0;
    w_far += std::abs(g[0]) > 1.0 ? 1 : 0;
  }
  // A N(0, 1) step from the upper bound exceeds it half the time and is clamped back onto it. Binomial SE
  // for 2000 trials = 0.011; allow 4 SE.
  CHECK(alpha_at_top / static_cast<double>(trials) == Approx(0.5).margin(0.045));
  CHECK(tau_above_one / static_cast<double>(trials) == Approx(0.5).margin(0.045));  // not clamped at 1
  CHECK(w_far / static_cast<double>(trials) == Approx(0.3173).margin(0.045));       // P(|Z| > 1), unbounded
}

TEST_CASE("make_offspring is crossover then mutation of the first child, then of the second") {
  const GenotypeLayout layout = support::section35_layout();
  const GeneticOperators ops;  // the paper's p_c = 1, p_m = 0.1, sigma = 0.1
  Rng setup(1);
  const Genotype own = layout.random(setup);
  const Genotype received = layout.random(setup);

  Rng by_hand(2024);
  Genotype a = own;
  Genotype b = received;
  embevo::one_point_crossover(a, b, 1.0, by_hand);
  embevo::gaussian_mutation(a, layout, 0.1, 0.1, by_hand);
  embevo::gaussian_mutation(b, layout, 0.1, 0.1, by_hand);

  Rng rng(2024);
  const auto children = ops.make_offspring(own, received, layout, rng);
  CHECK(children[0] == a);
  CHECK(children[1] == b);
  CHECK(rng == by_hand);  // the same draws, no more

  // The in-place overload draws the same and reuses the children's storage.
  Rng rng2(2024);
  Genotype c1;
  Genotype c2;
  c1.reserve(51);
  c2.reserve(51);
  const double* p1 = c1.data();
  const double* p2 = c2.data();
  ops.make_offspring(own, received, layout, c1, c2, rng2);
  CHECK(c1 == a);
  CHECK(c2 == b);
  CHECK(c1.data() == p1);
  CHECK(c2.data() == p2);
}

TEST_CASE("make_offspring without mutation gives complementary children; without crossover, copies") {
  const GenotypeLayout layout = support::section35_layout();
  Rng rng(31);
  const Genotype own = layout.random(rng);
  const Genotype received = layout.random(rng);

  const GeneticOperators crossover_only(GeneticOperatorConfig{1.0, 0.0, 0.1});
  const auto children = crossover_only.make_offspring(own, received, layout, rng);
  CHECK(children[0] != own);
  CHECK(children[0][0] == own[0]);           // cut >= 1
  CHECK(children[0][50] == received[50]);    // cut <= n - 1
  for (std::size_t i = 0; i < own.size(); ++i) CHECK(children[0][i] + children[1][i] == own[i] + received[i]);

  const GeneticOperators neither(GeneticOperatorConfig{0.0, 0.0, 0.1});
  const auto copies = neither.make_offspring(own, received, layout, rng);
  CHECK(copies[0] == own);
  CHECK(copies[1] == received);
}

TEST_CASE("GeneticOperators rejects invalid configurations naming the field") {
  CHECK_THROWS_WITH(GeneticOperators(GeneticOperatorConfig{1.5, 0.1, 0.1}), Catch::Contains("crossover_probability"));
  CHECK_THROWS_WITH(GeneticOperators(GeneticOperatorConfig{-0.1, 0.1, 0.1}), Catch::Contains("crossover_probability"));
  CHECK_THROWS_WITH(GeneticOperators(GeneticOperatorConfig{1.0, 1.1, 0.1}), Catch::Contains("mutation_probability"));
  CHECK_THROWS_WITH(GeneticOperators(GeneticOperatorConfig{1.0, std::nan(""), 0.1}),
                    Catch::Contains("mutation_probability"));
  CHECK_THROWS_WITH(GeneticOperators(GeneticOperatorConfig{1.0, 0.1, -0.1}), Catch::Contains("mutation_stddev"));
  CHECK_THROWS_AS(GeneticOperators(GeneticOperatorConfig{1.0, 0.1, INFINITY}), std::invalid_argument);
  const GeneticOperators defaults;
  CHECK(defaults.config().crossover_probability == 1.0);
  CHECK(defaults.config().mutation_probability == 0.1);
  CHECK(defaults.config().mutation_stddev == 0.1);
}
