// The embodied selection scheme of one robot: its list O of potential offspring and the turnover that makes the
// next subpopulation from it.
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011), Algorithm 1 (Appendix A):
//   line 5        O <- []                                                            -> clear()
//   lines 14-15   AppChild(GenOps(G_n, G_rec)): two offspring appended to O            -> append()
//   lines 19-21   G <- min(N_va, |O|) offspring drawn from O without replacement, the rest random genotypes,
//                 O <- []                                                            -> turn_over()
// Section 2.1: the mating scheme is asymmetric, each robot's agents only ever add offspring to their own robot's
// list. The scheduler (embodied_evolution.hpp) keeps one OffspringList per robot.
//
// Storage is reused: the list keeps its genotypes across generations (a turnover swaps the picks into the
// subpopulation and the replaced genotypes' storage back into the list), so once the list has grown to a
// generation's number of offspring, neither append() nor turn_over() allocates.
#pragma once

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/random/distributions.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace embevo {

// One robot's O (Algorithm 1): append() during its generation, turn_over() at its end.
class OffspringList {
 public:
  // Reserves room for `capacity` offspring (the genotypes themselves are allocated when first appended).
  void reserve(std::size_t capacity) { list_.reserve(capacity); }

  // Lines 14-15: GenOps(own, received) (crossover and mutation, genetic_operators.hpp) appends two offspring,
  // drawn from `rng`.
  template <RandomEngine64 G>
  void append(const Genotype& own, const Genotype& received, const GeneticOperators& ops,
              const GenotypeLayout& layout, G& rng) {
    while (list_.size() < count_ + 2) list_.emplace_back();
    ops.make_offspring(own, received, layout, list_[count_], list_[count_ + 1], rng);
    count_ += 2;
  }

  // O: the offspring appended since the last clear() or turn_over().
  [[nodiscard]] std::span<const Genotype> entries() const noexcept { return {list_.data(), count_}; }
  // |O|.
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] bool empty() const noexcept { return count_ == 0; }

  // Line 5: O <- [] (the storage is kept).
  void clear() noexcept { count_ = 0; }

  // O's genotypes, for checkpoints (checkpoint/state_stream.hpp); load_state restores them, each of at most
  // max_genes genes.
  void save_state(StateWriter& out) const {
    out.put<std::uint64_t>(count_);
    for (std::size_t k = 0; k < count_; ++k) out.put_span(std::span<const double>(list_[k]));
  }
  void load_state(StateReader& in, std::size_t max_genes) {
    const std::size_t count = in.get_count(std::size_t{1} << 24, "OffspringList");
    while (list_.size() < count) list_.emplace_back();
    for (std::size_t k = 0; k < count; ++k) in.get_vector(list_[k], max_genes, "OffspringList genotype");
    count_ = count;
  }

  // Lines 19-21: the new subpopulation. A partial Fisher-Yates shuffle draws min(N_va, |O|) distinct entries of O
  // (N_va = subpopulation.size()) into subpopulation[0 ..), in draw order; the remaining agents get random genotypes
  // (layout.randomize, in agent order); then O <- []. Draws |picks| uniform_below values, then the random
  // genotypes' genes, from `rng`.
  template <RandomEngine64 G>
  void turn_over(std::span<Genotype> subpopulation, const GenotypeLayout& layout, G& rng) {
    const std::size_t n_va = subpopulation.size();
    const std::size_t count = count_;
    const std::size_t picks = std::min(n_va, count);
    for (std::size_t k = 0; k < picks; ++k) {
      const std::size_t j = k + static_cast<std::size_t>(uniform_below(rng, count - k));
      std::swap(list_[k], list_[j]);
      std::swap(subpopulation[k], list_[k]);  // the replaced genotype's storage goes back to the list
    }
    for (std::size_t k = picks; k < n_va; ++k) layout.randomize(subpopulation[k], rng);
    count_ = 0;
  }

 private:
  std::vector<Genotype> list_;  // list_[0 .. count_) are O; the rest is storage kept for reuse
  std::size_t count_ = 0;
};

}  // namespace embevo
