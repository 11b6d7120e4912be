// Standard centralized selection, the baseline of paper Section 3.6: after every virtual agent of every
// subpopulation has lived a full lifetime, the new population is built from the whole old one by
//   1. elitism: "the fittest 10% of the individuals were transferred directly to the new population";
//   2. tournament selection for the remaining 90%: "two individuals were randomly chosen from the old
//      population and the fittest of the two was then transferred to the new population";
//   3. "The genotypes in the new population were randomly paired and one-point crossover was applied with a
//      probability of 1, and each gene was mutated with a probability of 0.1 (identical to the genetic
//      operations in our proposed framework)";
//   4. "The genotypes in the new population were then randomly placed in the four subpopulations."
// Fitness (the number of reproductive matings in the paper) is computed by the caller.
//
// Modelling decisions: the elites pass unchanged and are not part of the pairing (set recombine_elites to
// pair and mutate them with the rest instead); an odd one out of the pairing is only mutated; the number of
// elites is round(elite_fraction * N), halves away from zero; ties in fitness are broken at random.
#pragma once

#include <embevo/evolution/config.hpp>
#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/distributions.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace embevo {

// CentralizedSelectionConfig and its validate(config, population_size) are in config.hpp.

// The number of elites of a population of `population_size`: round(elite_fraction * N).
[[nodiscard]] inline int elite_count(double elite_fraction, int population_size) noexcept {
  assert(elite_fraction >= 0.0 && elite_fraction <= 1.0);
  assert(population_size >= 0);
  return static_cast<int>(std::lround(elite_fraction * population_size));
}

// The indices of the `count` fittest individuals, fittest first; ties broken uniformly at random (a random
// permutation, then a stable sort by decreasing fitness).
template <RandomEngine64 G>
[[nodiscard]] std::vector<int> select_elites(std::span<const double> fitness, int count, G& rng) {
  assert(count >= 0 && static_cast<std::size_t>(count) <= fitness.size());
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  shuffle(order.begin(), order.end(), rng);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) {
    return fitness[static_cast<std::size_t>(i)] > fitness[static_cast<std::size_t>(j)];
  });
  order.resize(static_cast<std::size_t>(count));
  return order;
}

// One tournament: `tournament_size` distinct individuals drawn uniformly (partial Fisher-Yates over `pool`),
// the fittest wins. `pool` is scratch that must hold a permutation of 0..N-1; it stays one, so it can be
// reused across tournaments without resetting. The contestants come in uniformly random order, so keeping
// the first of equally fit ones breaks ties uniformly at random. Returns the winner's index.
template <RandomEngine64 G>
[[nodiscard]] int tournament_select(std::span<const double> fitness, int tournament_size, std::span<int> pool,
                                    G& rng) noexcept {
  assert(pool.size() == fitness.size());
  assert(tournament_size >= 1 && static_cast<std::size_t>(tournament_size) <= pool.size());
  const std::size_t n = pool.size();
  int winner = -1;
  for (std::size_t i = 0; i < static_cast<std::size_t>(tournament_size); ++i) {
    const std::size_t j = i + static_cast<std::size_t>(uniform_below(rng, n - i));
    std::swap(pool[i], pool[j]);
    const int contestant = pool[i];
    if (winner < 0 || fitness[static_cast<std::size_t>(contestant)] > fitness[static_cast<std::size_t>(winner)]) {
      winner = contestant;
    }
  }
  return winner;
}

// Same, with its own pool (allocates).
template <RandomEngine64 G>
[[nodiscard]] int tournament_select(std::span<const double> fitness, int tournament_size, G& rng) {
  std::vector<int> pool(fitness.size());
  std::iota(pool.begin(), pool.end(), 0);
  return tournament_select(fitness, tournament_size, std::span<int>(pool), rng);
}

// The new population of Section 3.6, of the old population's size, in random order (placing it sequentially
// into the subpopulations is the paper's random placement). Throws std::invalid_argument for an empty
// population, a fitness list of another length, a non-finite fitness, a genotype whose length is not the
// layout's, or an invalid config.
template <RandomEngine64 G>
[[nodiscard]] std::vector<Genotype> centralized_selection(std::span<const Genotype> population,
                                                          std::span<const double> fitness,
                                                          const GenotypeLayout& layout, const GeneticOperators& ops,
                                                          const CentralizedSelectionConfig& config, G& rng) {
  const int n = static_cast<int>(population.size());
  if (n == 0) throw std::invalid_argument("centralized_selection: population must not be empty");
  if (fitness.size() != population.size()) {
    throw std::invalid_argument("centralized_selection: fitness has " + std::to_string(fitness.size()) +
                                " values for a population of " + std::to_string(n));
  }
  for (std::size_t i = 0; i < population.size(); ++i) {
    if (static_cast<int>(population[i].size()) != layout.size()) {
      throw std::invalid_argument("centralized_selection: population[" + std::to_string(i) + "] has " +
                                  std::to_string(population[i].size()) + " genes, the layout " +
                                  std::to_string(layout.size()));
    }
    if (!std::isfinite(fitness[i])) {
      throw std::invalid_argument("centralized_selection: fitness[" + std::to_string(i) + "] must be finite (got " +
                                  detail::format_double(fitness[i]) + ")");
    }
  }
  validate(config, n);

  // 1. Elitism.
  const int n_elite = elite_count(config.elite_fraction, n);
  std::vector<Genotype> next;
  next.reserve(population.size());
  for (const int index : select_elites(fitness, n_elite, rng)) {
    next.push_back(population[static_cast<std::size_t>(index)]);
  }

  // 2. Tournaments for the rest.
  std::vector<int> pool(population.size());
  std::iota(pool.begin(), pool.end(), 0);
  for (int r = n_elite; r < n; ++r) {
    next.push_back(population[static_cast<std::size_t>(tournament_select(fitness, config.tournament_size, pool, rng))]);
  }

  // 3. Random pairing, crossover and mutation; an odd one out is only mutated.
  const auto first = static_cast<std::ptrdiff_t>(config.recombine_elites ? 0 : n_elite);
  shuffle(next.begin() + first, next.end(), rng);
  std::ptrdiff_t i = first;
  for (; i + 1 < static_cast<std::ptrdiff_t>(n); i += 2) {
    ops.recombine(next[static_cast<std::size_t>(i)], next[static_cast<std::size_t>(i + 1)], layout, rng);
  }
  if (i < static_cast<std::ptrdiff_t>(n)) ops.mutate(next[static_cast<std::size_t>(i)], layout, rng);

  // 4. Random placement.
  shuffle(next.begin(), next.end(), rng);
  return next;
}

}  // namespace embevo
