#include <embevo/evolution/centralized_selection.hpp>
#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include "support/section35_layout.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

using embevo::CentralizedSelectionConfig;
using embevo::GaussianInit;
using embevo::GeneticOperatorConfig;
using embevo::GeneticOperators;
using embevo::Genotype;
using embevo::GenotypeLayout;
using embevo::Rng;

namespace {

constexpr int genes = 10;

GenotypeLayout unbounded_layout() {
  GenotypeLayout layout;
  layout.add("x", genes, GaussianInit{0.0, 1.0});
  return layout;
}

// Individual i's genotype is (i, i, ..., i): a copy is recognizable, and so is where its genes went.
std::vector<Genotype> labelled_population(int n) {
  std::vector<Genotype> population;
  for (int i = 0; i < n; ++i) population.emplace_back(genes, static_cast<double>(i));
  return population;
}

// Indices of the individuals whose genotypes appear unchanged in `next`, once per appearance.
std::vector<int> unchanged(const std::vector<Genotype>& next, const std::vector<Genotype>& population) {
  std::vector<int> found;
  for (const Genotype& g : next) {
    for (std::size_t i = 0; i < population.size(); ++i) {
      if (g == population[i]) found.push_back(static_cast<int>(i));
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

double chi_square(const std::vector<int>& counts, const std::vector<double>& expected) {
  double chi2 = 0.0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (expected[k] > 0.0) chi2 += (counts[k] - expected[k]) * (counts[k] - expected[k]) / expected[k];
  }
  return chi2;
}

// Mutation of every gene: no offspring can equal a parent, so the unchanged genotypes are exactly the elites.
const GeneticOperators mutate_everything(GeneticOperatorConfig{1.0, 1.0, 0.1});

}  // namespace

TEST_CASE("elite_count is round(elite_fraction * N)") {
  CHECK(embevo::elite_count(0.1, 80) == 8);  // the paper: 4 robots x 20 agents
  CHECK(embevo::elite_count(0.1, 20) == 2);
  CHECK(embevo::elite_count(0.1, 24) == 2);  // 2.4
  CHECK(embevo::elite_count(0.1, 25) == 3);  // 2.5, halves away from zero
  CHECK(embevo::elite_count(0.0, 80) == 0);
  CHECK(embevo::elite_count(1.0, 7) == 7);
}

TEST_CASE("select_elites returns the fittest, fittest first (distinct fitnesses)") {
  // fitness[i] = 37 i mod 80 is a permutation of 0..79 (gcd(37, 80) = 1).
  std::vector<double> fitness(80);
  for (int i = 0; i < 80; ++i) fitness[static_cast<std::size_t>(i)] = (37 * i) % 80;
  Rng rng(1);
  const std::vector<int> elites = embevo::select_elites(fitness, 8, rng);
  REQUIRE(elites.size() == 8);
  for (int k = 0; k < 8; ++k) CHECK(fitness[static_cast<std::size_t>(elites[static_cast<std::size_t>(k)])] == 79 - k);
}

TEST_CASE("select_elites breaks ties at the boundary uniformly at random") {
  // N = 20, 2 elites: individual 5 is the best (10); 3, 11 and 17 tie for second place (7); the rest have 1.
  std::vector<double> fitness(20, 1.0);
  fitness[5] = 10.0;
  fitness[3] = fitness[11] = fitness[17] = 7.0;
  Rng rng(2);
  std::vector<int> counts(3, 0);
  const int trials = 6000;
  for (int t = 0; t < trials; ++t) {
    const std::vector<int> elites = embevo::select_elites(fitness, 2, rng);
    REQUIRE(elites[0] == 5);
    REQUIRE((elites[1] == 3 || elites[1] == 11 || elites[1] == 17));
    ++counts[elites[1] == 3 ? 0 : (elites[1] == 11 ? 1 : 2)];
  }
  // 2 degrees of freedom: P(chi2 > 13.82) = 0.001.
  CHECK(chi_square(counts, std::vector<double>(3, trials / 3.0)) < 13.82);
}

TEST_CASE("tournament of size 2 without replacement: the i-th best wins with probability 2(N-i)/(N(N-1))") {
  const int n = 10;
  // fitness[i] = 3 i mod 10, a permutation of 0..9; rank i (1 = best) has fitness N - i.
  std::vector<double> fitness(n);
  for (int i = 0; i < n; ++i) fitness[static_cast<std::size_t>(i)] = (3 * i) % n;
  std::vector<int> pool(n);
  std::iota(pool.begin(), pool.end(), 0);
  Rng rng(3);
  const int trials = 90000;
  std::vector<int> wins_by_rank(n, 0);
  for (int t = 0; t < trials; ++t) {
    const int winner = embevo::tournament_select(fitness, 2, std::span<int>(pool), rng);
    const int rank = n - static_cast<int>(fitness[static_cast<std::size_t>(winner)]);  // 1..N
    ++wins_by_rank[static_cast<std::size_t>(rank - 1)];
  }
  // Expected wins of rank i: 90000 * 2 (10 - i) / 90 = 2000 (10 - i): 18000, 16000, ..., 2000, 0.
  std::vector<double> expected(n);
  for (int i = 1; i <= n; ++i) expected[static_cast<std::size_t>(i - 1)] = trials * 2.0 * (n - i) / (n * (n - 1.0));
  CHECK(expected[0] == Approx(18000.0));
  CHECK(wins_by_rank[static_cast<std::size_t>(n - 1)] == 0);  // the worst never wins
  // 9 cells with non-zero expectation, 8 degrees of freedom: P(chi2 > 26.12) = 0.001.
  CHECK(chi_square(wins_by_rank, expected) < 26.12);
  // The pool is still a permutation of 0..N-1.
  std::sort(pool.begin(), pool.end());
  for (int i = 0; i < n; ++i) CHECK(pool[static_cast<std::size_t>(i)] == i);
}

TEST_CASE("tournaments: all tied -> uniform winner; k = N -> the best; k = 1 -> uniform") {
  const int n = 10;
  Rng rng(4);
  const int trials = 20000;
  SECTION("equal fitness: ties broken uniformly") {
    const std::vector<double> fitness(n, 3.0);
    std::vector<int> counts(n, 0);
    for (int t = 0; t < trials; ++t) ++counts[static_cast<std::size_t>(embevo::tournament_select(fitness, 2, rng))];
    // 9 degrees of freedom: P(chi2 > 27.88) = 0.001.
    CHECK(chi_square(counts, std::vector<double>(n, trials / 10.0)) < 27.88);
  }
  SECTION("k = N always picks the best, k = 1 is uniform") {
    std::vector<double> fitness(n);
    for (int i = 0; i < n; ++i) fitness[static_cast<std::size_t>(i)] = (7 * i) % n;  // best: i = 7 (fitness 9)
    std::vector<int> counts(n, 0);
    for (int t = 0; t < 1000; ++t) REQUIRE(embevo::tournament_select(fitness, n, rng) == 7);
    for (int t = 0; t < trials; ++t) ++counts[static_cast<std::size_t>(embevo::tournament_select(fitness, 1, rng))];
    CHECK(chi_square(counts, std::vector<double>(n, trials / 10.0)) < 27.88);
  }
}

TEST_CASE("centralized_selection keeps exactly the top 10% unchanged (distinct fitnesses)") {
  const GenotypeLayout layout = unbounded_layout();
  const std::vector<Genotype> population = labelled_population(80);
  std::vector<double> fitness(80);
  for (int i = 0; i < 80; ++i) fitness[static_cast<std::size_t>(i)] = (37 * i) % 80;
  std::vector<int> top;  // the 8 individuals of fitness 72..79
  for (int i = 0; i < 80; ++i) {
    if (fitness[static_cast<std::size_t>(i)] >= 72) top.push_back(i);
  }
  Rng rng(5);
  for (int run = 0; run < 50; ++run) {
    const std::vector<Genotype> next =
        embevo::centralized_selection(population, fitness, layout, mutate_everything, {}, rng);
    REQUIRE(next.size() == 80);
    for (const Genotype& g : next) REQUIRE(g.size() == static_cast<std::size_t>(genes));
    CHECK(unchanged(next, population) == top);
  }
  // With the paper's operators (p_m = 0.1), the elites are still all there, unchanged.
  const GeneticOperators paper_ops;
  const std::vector<Genotype> next = embevo::centralized_selection(population, fitness, layout, paper_ops, {}, rng);
  const std::vector<int> found = unchanged(next, population);
  for (const int i : top) CHECK(std::count(found.begin(), found.end(), i) >= 1);
}

TEST_CASE("centralized_selection with ties at the elite boundary keeps one of the tied, uniformly") {
  const GenotypeLayout layout = unbounded_layout();
  const std::vector<Genotype> population = labelled_population(80);
  // 7 clear elites (fitness 100..94 at individuals 0..6), individuals 40, 41, 42 tie for the 8th place (50),
  // everybody else has fitness 10.
  std::vector<double> fitness(80, 10.0);
  for (int i = 0; i < 7; ++i) fitness[static_cast<std::size_t>(i)] = 100.0 - i;
  fitness[40] = fitness[41] = fitness[42] = 50.0;
  Rng rng(6);
  std::vector<int> counts(3, 0);
  const int runs = 3000;
  for (int run = 0; run < runs; ++run) {
    const std::vector<int> found =
        unchanged(embevo::centralized_selection(population, fitness, layout, mutate_everything, {}, rng), population);
    REQUIRE(found.size() == 8);
    for (int i = 0; i < 7; ++i) REQUIRE(found[static_cast<std::size_t>(i)] == i);
    REQUIRE((found[7] >= 40 && found[7] <= 42));
    ++counts[static_cast<std::size_t>(found[7] - 40)];
  }
  CHECK(chi_square(counts, std::vector<double>(3, runs / 3.0)) < 13.82);  // 2 df, 0.001
}

TEST_CASE("centralized_selection: tournament winners in the new population follow 2(N-i)/(N(N-1))") {
  // No elites, no crossover, no mutation: the new population is N tournament winners, copied.
  const GenotypeLayout layout = unbounded_layout();
  const int n = 10;
  const std::vector<Genotype> population = labelled_population(n);
  std::vector<double> fitness(n);
  for (int i = 0; i < n; ++i) fitness[static_cast<std::size_t>(i)] = (3 * i) % n;
  const GeneticOperators copies(GeneticOperatorConfig{0.0, 0.0, 0.1});
  CentralizedSelectionConfig config;
  config.elite_fraction = 0.0;
  Rng rng(7);
  std::vector<int> wins_by_rank(n, 0);
  const int runs = 3000;
  for (int run = 0; run < runs; ++run) {
    const std::vector<int> found =
        unchanged(embevo::centralized_selection(population, fitness, layout, copies, config, rng), population);
    REQUIRE(found.size() == static_cast<std::size_t>(n));
    for (const int i : found) {
      ++wins_by_rank[static_cast<std::size_t>(n - 1 - static_cast<int>(fitness[static_cast<std::size_t>(i)]))];
    }
  }
  // 30000 selections; rank i expected 30000 * 2 (10 - i) / 90.
  std::vector<double> expected(n);
  for (int i = 1; i <= n; ++i) expected[static_cast<std::size_t>(i - 1)] = runs * n * 2.0 * (n - i) / (n * (n - 1.0));
  CHECK(wins_by_rank[static_cast<std::size_t>(n - 1)] == 0);
  CHECK(chi_square(wins_by_rank, expected) < 26.12);  // 8 df, 0.001
}

TEST_CASE("centralized_selection places the new population in random order") {
  // Where the best individual's (unchanged) copy lands is uniform over the N positions.
  const GenotypeLayout layout = unbounded_layout();
  const int n = 20;
  const std::vector<Genotype> population = labelled_population(n);
  std::vector<double> fitness(n);
  for (int i = 0; i < n; ++i) fitness[static_cast<std::size_t>(i)] = i;  // best: individual 19
  Rng rng(8);
  std::vector<int> position_counts(n, 0);
  const int runs = 4000;
  for (int run = 0; run < runs; ++run) {
    const std::vector<Genotype> next =
        embevo::centralized_selection(population, fitness, layout, mutate_everything, {}, rng);
    const auto it = std::find(next.begin(), next.end(), population[19]);
    REQUIRE(it != next.end());
    ++position_counts[static_cast<std::size_t>(it - next.begin())];
  }
  // 19 degrees of freedom: P(chi2 > 43.82) = 0.001.
  CHECK(chi_square(position_counts, std::vector<double>(n, runs / static_cast<double>(n))) < 43.82);
}

TEST_CASE("centralized_selection pairs the selected: crossover swaps tails within pairs, an odd one is only mutated") {
  // p_c = 1, p_m = 0, no elites, N = 11 (5 pairs and one odd one out). Every child is (x..x y..y) with the
  // cut inside; a pair (A, B) yields (A..A B..B) and (B..B A..A), so over the new population the multiset of
  // first genes equals the multiset of last genes. Pure children ((x..x), x == y) come from pairs of the same
  // parent (two) or from the odd one out (one): their number is odd.
  const GenotypeLayout layout = unbounded_layout();
  const int n = 11;
  const std::vector<Genotype> population = labelled_population(n);
  std::vector<double> fitness(n);
  for (int i = 0; i < n; ++i) fitness[static_cast<std::size_t>(i)] = i;
  const GeneticOperators crossover_only(GeneticOperatorConfig{1.0, 0.0, 0.1});
  CentralizedSelectionConfig config;
  config.elite_fraction = 0.0;
  Rng rng(9);
  for (int run = 0; run < 500; ++run) {
    const std::vector<Genotype> next =
        embevo::centralized_selection(population, fitness, layout, crossover_only, config, rng);
    REQUIRE(next.size() == static_cast<std::size_t>(n));
    std::vector<double> firsts;
    std::vector<double> lasts;
    int pure = 0;
    for (const Genotype& g : next) {
      std::size_t c = 1;
      while (c < g.size() && g[c] == g[0]) ++c;
      for (std::size_t i = c; i < g.size(); ++i) REQUIRE(g[i] == g.back());  // one cut at most
      firsts.push_back(g.front());
      lasts.push_back(g.back());
      pure += g.front() == g.back() ? 1 : 0;
    }
    std::sort(firsts.begin(), firsts.end());
    std::sort(lasts.begin(), lasts.end());
    REQUIRE(firsts == lasts);
    REQUIRE(pure % 2 == 1);
  }
}

TEST_CASE("centralized_selection mutates the odd one out of the pairing") {
  // N = 11, no elites, every gene mutated: no genotype of the new population, paired or not, is a copy.
  const GenotypeLayout layout = unbounded_layout();
  const std::vector<Genotype> population = labelled_population(11);
  std::vector<double> fitness(11);
  for (int i = 0; i < 11; ++i) fitness[static_cast<std::size_t>(i)] = i;
  CentralizedSelectionConfig config;
  config.elite_fraction = 0.0;
  Rng rng(14);
  for (int run = 0; run < 100; ++run) {
    const std::vector<Genotype> next =
        embevo::centralized_selection(population, fitness, layout, mutate_everything, config, rng);
    REQUIRE(next.size() == 11);
    REQUIRE(unchanged(next, population).empty());
  }
}

TEST_CASE("recombine_elites = true pairs and mutates the elite copies as well") {
  const GenotypeLayout layout = unbounded_layout();
  const std::vector<Genotype> population = labelled_population(20);
  std::vector<double> fitness(20);
  for (int i = 0; i < 20; ++i) fitness[static_cast<std::size_t>(i)] = i;
  CentralizedSelectionConfig config;
  config.recombine_elites = true;
  Rng rng(10);
  const std::vector<Genotype> next =
      embevo::centralized_selection(population, fitness, layout, mutate_everything, config, rng);
  CHECK(next.size() == 20);
  CHECK(unchanged(next, population).empty());
}

TEST_CASE("centralized_selection is reproducible from the seed") {
  const GenotypeLayout layout = support::section35_layout();
  Rng init(11);
  std::vector<Genotype> population;
  std::vector<double> fitness;
  for (int i = 0; i < 80; ++i) {
    population.push_back(layout.random(init));
    fitness.push_back(static_cast<double>(i % 7));  // integer fitness (reproductive matings): many ties
  }
  const GeneticOperators ops;
  Rng a(12);
  Rng b(12);
  const auto next_a = embevo::centralized_selection(population, fitness, layout, ops, {}, a);
  const auto next_b = embevo::centralized_selection(population, fitness, layout, ops, {}, b);
  CHECK(next_a == next_b);
  for (const Genotype& g : next_a) CHECK(layout.within_bounds(g));
}

TEST_CASE("centralized_selection rejects invalid input with a message naming it") {
  const GenotypeLayout layout = unbounded_layout();
  const std::vector<Genotype> population = labelled_population(10);
  const std::vector<double> fitness(10, 1.0);
  const GeneticOperators ops;
  Rng rng(13);
  CentralizedSelectionConfig config;
  CHECK_THROWS_WITH(embevo::centralized_selection(std::span<const Genotype>(), std::span<const double>(), layout, ops,
                                                  config, rng),
                    Catch::Contains("population must not be empty"));
  CHECK_THROWS_WITH(embevo::centralized_selection(population, std::vector<double>(9, 1.0), layout, ops, config, rng),
                    Catch::Contains("fitness has 9 values"));
  std::vector<double> with_nan = fitness;
  with_nan[3] = std::nan("");
  CHECK_THROWS_WITH(embevo::centralized_selection(population, with_nan, layout, ops, config, rng),
                    Catch::Contains("fitness[3]"));
  std::vector<Genotype> short_one = population;
  short_one[2].pop_back();
  CHECK_THROWS_WITH(embevo::centralized_selection(short_one, fitness, layout, ops, config, rng),
                    Catch::Contains("population[2]"));
  config.elite_fraction = 1.5;
  CHECK_THROWS_WITH(embevo::centralized_selection(population, fitness, layout, ops, config, rng),
                    Catch::Contains("elite_fraction"));
  config = {};
  config.tournament_size = 0;
  CHECK_THROWS_WITH(embevo::centralized_selection(population, fitness, layout, ops, config, rng),
                    Catch::Contains("tournament_size"));
  config.tournament_size = 11;
  CHECK_THROWS_WITH(embevo::centralized_selection(population, fitness, layout, ops, config, rng),
                    Catch::Contains("tournament_size"));
}
