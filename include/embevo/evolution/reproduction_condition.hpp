// The reproduction condition ReprodCond() of Algorithm 1 line 13: after a successful mating (a genotype was
// received), whether the mating is reproductive, i.e. whether the agent appends two potential offspring to
// its subpopulation's list O. Paper Section 3.5, Equation 11: p_mate = E / E_max, with E the agent's internal
// energy at the mating occasion.
#pragma once

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <cassert>
#include <cmath>
#include <concepts>

namespace embevo {

// A reproduction condition: called as cond(energy, max_energy, rng) with the agent's current energy, the
// maximum energy E_max and the engine, returns whether the mating is reproductive.
template <class C, class G = Rng>
concept ReproductionCondition = RandomEngine64<G> && requires(const C& condition, double energy,
                                                                 double max_energy, G& rng) {
  { condition(energy, max_energy, rng) } -> std::convertible_to<bool>;
};

// Equation 11: reproductive with probability p_mate = E / E_max, clamped to [0, 1] (so E <= 0 never,
// E >= E_max always). Always one uniform draw, whatever E, so the stream does not depend on the energy.
struct EnergyProportionalReproduction {
  // p_mate = E / E_max, clamped to [0, 1].
  [[nodiscard]] static constexpr double probability(double energy, double max_energy) noexcept {
    const double p = energy / max_energy;
    return p < 0.0 ? 0.0 : (p > 1.0 ? 1.0 : p);
  }

  // ReprodCond(E, E_max): one bernoulli(p_mate) draw.
  template <RandomEngine64 G>
  [[nodiscard]] bool operator()(double energy, double max_energy, G& rng) const noexcept {
    assert(max_energy > 0.0);
    assert(!std::isnan(energy));
    return bernoulli(rng, probability(energy, max_energy));
  }
};

// Every successful mating is reproductive (p = 1); draws nothing.
struct AlwaysReproduce {
  template <RandomEngine64 G>
  [[nodiscard]] constexpr bool operator()(double /*energy*/, double /*max_energy*/, G& /*rng*/) const noexcept {
    return true;
  }
};

static_assert(ReproductionCondition<EnergyProportionalReproduction>);
static_assert(ReproductionCondition<AlwaysReproduce>);

}  // namespace embevo
