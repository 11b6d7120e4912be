// The genetic operations GenOps() of Algorithm 1 line 14 (paper Section 3.5): one-point crossover of the
// virtual agent's own genotype and the one it received, applied with probability p_c = 1 "by switching
// substrings of the genotypes at a randomly selected crossover gene", then Gaussian mutation of both new
// genotypes: each gene, with probability p_m = 0.1, gets a value drawn from N(0, 0.1^2) added. The
// metaparameter genes are then limited to their bounds (GenotypeLayout::clamp). The same operations serve
// the centralized selection of Section 3.6.
#pragma once

#include <embevo/evolution/config.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/distributions.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>

namespace embevo {

// GeneticOperatorConfig (p_c, p_m, sigma) is in config.hpp.

// Swaps the tails a[cut..n) and b[cut..n). cut = 0 or cut = n changes nothing.
inline void one_point_crossover_at(Genotype& a, Genotype& b, int cut) noexcept {
  assert(a.size() == b.size());
  assert(cut >= 0 && static_cast<std::size_t>(cut) <= a.size());
  std::swap_ranges(a.begin() + cut, a.end(), b.begin() + cut);
}

// With probability `probability`: a cut point c uniform on {1, ..., n-1}, then the genes from c on are swapped
// between a and b, so each child holds at least one gene of each parent. Otherwise a and b are unchanged
// (the children are copies of the parents). Genotypes of fewer than two genes are never changed. Draws one
// uniform for the decision and, when crossing, one integer for the cut.
template <RandomEngine64 G>
void one_point_crossover(Genotype& a, Genotype& b, double probability, G& rng) noexcept {
  assert(a.size() == b.size());
  assert(probability >= 0.0 && probability <= 1.0);
  const int n = static_cast<int>(a.size());
  if (n < 2) return;
  if (!bernoulli(rng, probability)) return;
  one_point_crossover_at(a, b, uniform_int(rng, 1, n - 1));
}

// Each gene independently, with probability `probability`, gets + N(0, stddev^2); then every gene is clamped
// to the layout's bounds. Draws one uniform per gene plus one normal per mutated gene.
template <RandomEngine64 G>
void gaussian_mutation(Genotype& g, const GenotypeLayout& layout, double probability, double stddev,
                       G& rng) noexcept {
  assert(static_cast<int>(g.size()) == layout.size());
  assert(probability >= 0.0 && probability <= 1.0);
  assert(stddev >= 0.0);
  for (double& gene : g) {
    if (bernoulli(rng, probability)) gene += normal(rng, 0.0, stddev);
  }
  layout.clamp(g);
}

class GeneticOperators {
 public:
  // Throws InvalidField (a std::invalid_argument naming the field) if a probability is outside [0, 1] or the
  // stddev is negative or not finite: validate(GeneticOperatorConfig).
  explicit GeneticOperators(GeneticOperatorConfig config = {}) : config_(config) { validate(config_); }

  // p_c, p_m and sigma.
  [[nodiscard]] const GeneticOperatorConfig& config() const noexcept { return config_; }

  // Mutation alone (the odd one out of the centralized pairing).
  template <RandomEngine64 G>
  void mutate(Genotype& g, const GenotypeLayout& layout, G& rng) const noexcept {
    gaussian_mutation(g, layout, config_.mutation_probability, config_.mutation_stddev, rng);
  }

  // In place: crossover of a and b, then mutation of a, then of b.
  template <RandomEngine64 G>
  void recombine(Genotype& a, Genotype& b, const GenotypeLayout& layout, G& rng) const noexcept {
    one_point_crossover(a, b, config_.crossover_probability, rng);
    mutate(a, layout, rng);
    mutate(b, layout, rng);
  }

  // GenOps(G_n, G_rec): two offspring from the agent's own genotype and the one it received.
  template <RandomEngine64 G>
  [[nodiscard]] std::array<Genotype, 2> make_offspring(const Genotype& own, const Genotype& received,
                                                       const GenotypeLayout& layout, G& rng) const {
    std::array<Genotype, 2> children{own, received};
    recombine(children[0], children[1], layout, rng);
    return children;
  }

  // Same, into existing storage: no allocation when the children's capacities suffice. The children must not
  // be the parents' objects, except child1 may be `own` and child2 may be `received`.
  template <RandomEngine64 G>
  void make_offspring(const Genotype& own, const Genotype& received, const GenotypeLayout& layout,
                      Genotype& child1, Genotype& child2, G& rng) const {
    assert(&child1 != &received && &child2 != &own && &child1 != &child2);
    assert(own.size() == received.size());
    if (&child1 != &own) child1 = own;  // copy assignment reuses child1's storage when its capacity suffices
    if (&child2 != &received) child2 = received;
    recombine(child1, child2, layout, rng);
  }

 private:
  GeneticOperatorConfig config_;
};

}  // namespace embevo
