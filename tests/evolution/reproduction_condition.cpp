#include <embevo/evolution/reproduction_condition.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

using embevo::AlwaysReproduce;
using embevo::EnergyProportionalReproduction;
using embevo::Rng;

namespace {

struct WrongSignature {
  bool operator()(int) const { return true; }
};

}  // namespace

// The concept accepts the two provided conditions and any callable of the right shape, nothing else.
static_assert(embevo::ReproductionCondition<EnergyProportionalReproduction>);
static_assert(embevo::ReproductionCondition<AlwaysReproduce>);
static_assert(embevo::ReproductionCondition<decltype([](double e, double, Rng&) { return e > 250.0; })>);
static_assert(!embevo::ReproductionCondition<WrongSignature>);
static_assert(!embevo::ReproductionCondition<int>);

TEST_CASE("Equation 11: p_mate = E / E_max, clamped to [0, 1]") {
  // E_max = 500 (Section 3.4): 100/500 = 0.2, 250/500 = 0.5, 400/500 = 0.8.
  CHECK(EnergyProportionalReproduction::probability(100.0, 500.0) == Approx(0.2));
  CHECK(EnergyProportionalReproduction::probability(250.0, 500.0) == 0.5);
  CHECK(EnergyProportionalReproduction::probability(400.0, 500.0) == Approx(0.8));
  CHECK(EnergyProportionalReproduction::probability(0.0, 500.0) == 0.0);
  CHECK(EnergyProportionalReproduction::probability(-3.0, 500.0) == 0.0);
  CHECK(EnergyProportionalReproduction::probability(500.0, 500.0) == 1.0);
  CHECK(EnergyProportionalReproduction::probability(650.0, 500.0) == 1.0);
}

TEST_CASE("reproductive matings occur with frequency E / E_max (fixed seed)") {
  const EnergyProportionalReproduction condition;
  Rng rng(2011);
  const int trials = 100000;
  const std::array<double, 3> energies{100.0, 250.0, 400.0};
  for (const double energy : energies) {
    int reproductive = 0;
    for (int t = 0; t < trials; ++t) reproductive += condition(energy, 500.0, rng) ? 1 : 0;
    const double p = energy / 500.0;
    // Binomial SE = sqrt(p (1 - p) / 100000) <= 0.00158; allow 4.5 SE.
    const double tolerance = 4.5 * std::sqrt(p * (1.0 - p) / trials);
    INFO("E = " << energy);
    CHECK(reproductive / static_cast<double>(trials) == Approx(p).margin(tolerance));
  }
}

TEST_CASE("E <= 0 never reproduces, E >= E_max always does") {
  const EnergyProportionalReproduction condition;
  Rng rng(4);
  for (int t = 0; t < 20000; ++t) {
    REQUIRE_FALSE(condition(0.0, 500.0, rng));
    REQUIRE_FALSE(condition(-1.0, 500.0, rng));
    REQUIRE(condition(500.0, 500.0, rng));
    REQUIRE(condition(501.0, 500.0, rng));
  }
}

TEST_CASE("EnergyProportionalReproduction draws exactly once per call; AlwaysReproduce never draws") {
  const EnergyProportionalReproduction energy_proportional;
  for (const double energy : {0.0, 250.0, 500.0}) {
    Rng rng(9);
    Rng reference(9);
    (void)energy_proportional(energy, 500.0, rng);
    (void)reference();
    CHECK(rng == reference);
  }
  const AlwaysReproduce always;
  Rng rng(9);
  const Rng untouched(9);
  CHECK(always(0.0, 500.0, rng));
  CHECK(always(-10.0, 500.0, rng));
  CHECK(rng == untouched);
}
