// The embodied scheme's list O and its turnover (include/embevo/evolution/offspring_list.hpp): Algorithm 1 lines
// 5, 14-15 and 19-21.
#include "support/rl_allocation_probe.hpp"  // first: it replaces operator new

#include <embevo/evolution/offspring_list.hpp>

#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cstddef>
#include <numeric>
#include <set>
#include <span>
#include <vector>

using embevo::Genotype;
using embevo::GenotypeLayout;
using embevo::OffspringList;
using embevo::Rng;

namespace {

GenotypeLayout layout3() {
  GenotypeLayout layout;
  layout.add("g", 3, embevo::UniformInit{0.0, 1.0});
  return layout;
}

// O with offspring whose first gene is its position in O (pure crossover-free copies: p_c = p_m = 0).
OffspringList numbered_list(int count, const GenotypeLayout& layout, Rng& rng) {
  const embevo::GeneticOperators copies(embevo::GeneticOperatorConfig{0.0, 0.0, 0.1});
  OffspringList list;
  for (int k = 0; k < count; k += 2) {
    list.append(Genotype{100.0 + k, 0.5, 0.5}, Genotype{101.0 + k, 0.5, 0.5}, copies, layout, rng);
  }
  return list;
}

}  // namespace

TEST_CASE("append adds GenOps(own, received): two offspring, the same draws as make_offspring") {
  const GenotypeLayout layout = layout3();
  const embevo::GeneticOperators ops;  // the paper's p_c = 1, p_m = 0.1
  const Genotype own{0.1, 0.2, 0.3};
  const Genotype received{0.7, 0.8, 0.9};
  Rng a(5);
  Rng b(5);
  OffspringList list;
  CHECK(list.empty());
  list.append(own, received, ops, layout, a);
  const auto expected = ops.make_offspring(own, received, layout, b);
  REQUIRE(list.size() == 2);
  CHECK(list.entries()[0] == expected[0]);
  CHECK(list.entries()[1] == expected[1]);
  CHECK(a == b);
  list.append(own, received, ops, layout, a);
  CHECK(list.size() == 4);
  list.clear();  // line 5: O <- []
  CHECK(list.empty());
  CHECK(list.entries().empty());
}

TEST_CASE("turn_over with |O| >= N_va: a partial Fisher-Yates draw of distinct entries, in draw order") {
  const GenotypeLayout layout = layout3();
  Rng setup(1);
  OffspringList list = numbered_list(8, layout, setup);
  std::vector<Genotype> subpopulation(3, Genotype{-1.0, -1.0, -1.0});

  // The expected picks, by the documented draws: for k = 0..2, j = k + uniform_below(rng, 8 - k), swap(k, j).
  Rng by_hand(42);
  std::array<int, 8> index{};
  std::iota(index.begin(), index.end(), 0);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t j = k + static_cast<std::size_t>(embevo::uniform_below(by_hand, 8 - k));
    std::swap(index[k], index[j]);
  }
  Rng rng(42);
  list.turn_over(subpopulation, layout, rng);
  for (std::size_t k = 0; k < 3; ++k) CHECK(subpopulation[k][0] == 100.0 + index[k]);
  CHECK(rng == by_hand);  // three draws, nothing else (no random genotype needed)
  CHECK(list.empty());    // O <- []
}

TEST_CASE("turn_over with |O| < N_va: all of O, then random genotypes in agent order") {
  const GenotypeLayout layout = layout3();
  Rng setup(2);
  OffspringList list = numbered_list(2, layout, setup);
  std::vector<Genotype> subpopulation(5, Genotype{-1.0, -1.0, -1.0});
  Rng rng(7);
  Rng by_hand(7);
  (void)embevo::uniform_below(by_hand, 2);
  (void)embevo::uniform_below(by_hand, 1);
  std::vector<Genotype> random;
  for (int k = 0; k < 3; ++k) random.push_back(layout.random(by_hand));
  list.turn_over(subpopulation, layout, rng);
  const std::set<double> picked{subpopulation[0][0], subpopulation[1][0]};
  CHECK(picked == std::set<double>{100.0, 101.0});
  for (std::size_t k = 2; k < 5; ++k) CHECK(subpopulation[k] == random[k - 2]);
  CHECK(rng == by_hand);
  // An empty O: the whole subpopulation is random.
  Rng again(7);
  std::vector<Genotype> fresh(2, Genotype{});
  list.turn_over(fresh, layout, again);
  Rng check(7);
  CHECK(fresh[0] == layout.random(check));
  CHECK(fresh[1] == layout.random(check));
}

TEST_CASE("turn_over draws uniformly without replacement (fixed seed, chi-square)") {
  const GenotypeLayout layout = layout3();
  Rng rng(2011);
  std::array<int, 10> picked{};
  const int turnovers = 2000;
  for (int t = 0; t < turnovers; ++t) {
    OffspringList list = numbered_list(10, layout, rng);
    std::vector<Genotype> subpopulation(4);
    list.turn_over(subpopulation, layout, rng);
    std::set<double> distinct;
    for (const Genotype& g : subpopulation) {
      distinct.insert(g[0]);
      ++picked[static_cast<std::size_t>(g[0] - 100.0)];
    }
    REQUIRE(distinct.size() == 4);
  }
  // 8000 picks over 10 positions, 800 expected each; 9 degrees of freedom: P(chi2 > 27.88) = 0.001.
  double chi2 = 0.0;
  for (const int c : picked) chi2 += (c - 800.0) * (c - 800.0) / 800.0;
  CHECK(chi2 < 27.88);
}

TEST_CASE("storage is reused: once O has grown, a generation's appends and turnover allocate nothing") {
  const GenotypeLayout layout = layout3();
  const embevo::GeneticOperators ops;
  Rng rng(3);
  OffspringList list;
  list.reserve(8);
  std::vector<Genotype> subpopulation(3, Genotype{0.5, 0.5, 0.5});
  const auto generation = [&] {
    for (int k = 0; k < 4; ++k) list.append(subpopulation[0], subpopulation[1], ops, layout, rng);
    list.turn_over(subpopulation, layout, rng);
  };
  generation();  // the list grows to its 8 offspring
  rl_allocation_probe::begin();
  for (int g = 0; g < 5; ++g) generation();
  const auto counts = rl_allocation_probe::end();
  CHECK(counts.operator_new_calls == 0);
  for (const Genotype& x : subpopulation) CHECK(x.size() == 3);
}
