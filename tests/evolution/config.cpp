// The evolution module's configuration types (include/embevo/evolution/config.hpp): the paper's defaults, and
// validate() with a stable field identifier for every rejected field.
#include <embevo/evolution/config.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

using embevo::CentralizedSelectionConfig;
using embevo::EmbodiedEvolutionConfig;
using embevo::GeneticOperatorConfig;
using embevo::InvalidField;
using embevo::LifetimeConfig;
using embevo::SelectionScheme;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The InvalidField that `call` throws (fails the test if it throws nothing or something else).
InvalidField caught(const std::function<void()>& call) {
  try {
    call();
  } catch (const InvalidField& e) {
    return e;
  }
  FAIL("no InvalidField thrown");
  return InvalidField("", "", "");
}

}  // namespace

TEST_CASE("the defaults are the paper's values (Sections 3.4-3.6)") {
  const EmbodiedEvolutionConfig c;
  CHECK(c.num_virtual_agents == 20);  // N_va
  CHECK(c.num_time_sharings == 3);    // N_ts
  CHECK(c.time_sharing_steps == 400); // T_ts
  CHECK(c.initial_energy == 400.0);   // E_init
  CHECK(c.max_energy == 500.0);       // E_max
  CHECK(c.generations == 400);
  CHECK(c.selection == SelectionScheme::embodied);
  CHECK(c.genetic_operators.crossover_probability == 1.0);
  CHECK(c.genetic_operators.mutation_probability == 0.1);
  CHECK(c.genetic_operators.mutation_stddev == 0.1);
  CHECK(c.centralized.elite_fraction == 0.1);
  CHECK(c.centralized.tournament_size == 2);
  CHECK_FALSE(c.centralized.recombine_elites);
  const LifetimeConfig l;
  CHECK(l.steps == 1200);  // N_ts x T_ts, Section 5's test lifetime
  CHECK(l.initial_energy == 400.0);
  CHECK(l.max_energy == 500.0);
  CHECK_NOTHROW(embevo::validate(c, 4, 51));
  CHECK_NOTHROW(embevo::validate(l));
}

TEST_CASE("InvalidField: one line of scope, field and requirement; field() is the member path") {
  const InvalidField e("EmbodiedEvolutionConfig", "genetic_operators.mutation_stddev", "must be finite (got nan)");
  CHECK(std::string(e.what()) == "EmbodiedEvolutionConfig.genetic_operators.mutation_stddev must be finite (got nan)");
  CHECK(e.scope() == "EmbodiedEvolutionConfig");
  CHECK(e.field() == "genetic_operators.mutation_stddev");
  CHECK(e.requirement() == "must be finite (got nan)");
  const std::invalid_argument& base = e;  // callers that catch std::invalid_argument still see it
  CHECK(std::string(base.what()).find('\n') == std::string::npos);
}

TEST_CASE("validate(EmbodiedEvolutionConfig): every field, its identifier and what was expected") {
  struct Case {
    std::function<void(EmbodiedEvolutionConfig&)> change;
    const char* field;
    const char* requirement;
  };
  const Case cases[] = {
      {[](auto& c) { c.num_virtual_agents = 0; }, "num_virtual_agents", "must be >= 1 (got 0)"},
      {[](auto& c) { c.num_time_sharings = -3; }, "num_time_sharings", "must be >= 1 (got -3)"},
      {[](auto& c) { c.time_sharing_steps = 0; }, "time_sharing_steps", "must be >= 1 (got 0)"},
      {[](auto& c) { c.generations = 0; }, "generations", "must be >= 1 (got 0)"},
      {[](auto& c) { c.max_energy = 0.0; }, "max_energy", "must be finite and > 0 (got 0)"},
      {[](auto& c) { c.max_energy = inf; }, "max_energy", "must be finite and > 0 (got inf)"},
      {[](auto& c) { c.initial_energy = 600.0; }, "initial_energy", "must be in [0, max_energy = 500] (got 600)"},
      {[](auto& c) { c.initial_energy = -0.5; }, "initial_energy", "must be in [0, max_energy = 500] (got -0.5)"},
      {[](auto& c) { c.initial_energy = std::nan(""); }, "initial_energy",
       "must be in [0, max_energy = 500] (got nan)"},
      {[](auto& c) { c.selection = static_cast<SelectionScheme>(7); }, "selection", "must be embodied or centralized"},
      {[](auto& c) { c.genetic_operators.crossover_probability = 1.5; }, "genetic_operators.crossover_probability",
       "must be in [0, 1] (got 1.5)"},
      {[](auto& c) { c.genetic_operators.mutation_probability = -0.1; }, "genetic_operators.mutation_probability",
       "must be in [0, 1] (got -0.1)"},
      {[](auto& c) { c.genetic_operators.mutation_stddev = inf; }, "genetic_operators.mutation_stddev",
       "must be finite and >= 0 (got inf)"},
      {[](auto& c) {
         c.selection = SelectionScheme::centralized;
         c.centralized.elite_fraction = 1.25;
       },
       "centralized.elite_fraction", "must be in [0, 1] (got 1.25)"},
      {[](auto& c) {
         c.selection = SelectionScheme::centralized;
         c.centralized.tournament_size = 81;  // 4 robots x 20 agents = 80
       },
       "centralized.tournament_size", "must be in [1, population size 80] (got 81)"},
  };
  for (const Case& k : cases) {
    INFO(k.field);
    EmbodiedEvolutionConfig c;
    k.change(c);
    const InvalidField e = caught([&] { embevo::validate(c, 4, 51); });
    CHECK(e.scope() == "EmbodiedEvolutionConfig");
    CHECK(e.field() == k.field);
    CHECK(e.requirement() == k.requirement);
  }
  // The centralized config is only checked when it is the scheme in use.
  EmbodiedEvolutionConfig embodied;
  embodied.centralized.tournament_size = 1000;
  CHECK_NOTHROW(embevo::validate(embodied, 4, 51));
  // The two arguments: the world's robots and the layout's genes.
  const InvalidField robots = caught([] { embevo::validate(EmbodiedEvolutionConfig{}, 0, 51); });
  CHECK(robots.scope() == "EmbodiedEvolution");
  CHECK(robots.field() == "num_robots");
  const InvalidField genes = caught([] { embevo::validate(EmbodiedEvolutionConfig{}, 4, 0); });
  CHECK(genes.field() == "genes");
  // N_sub x N_va beyond int under centralized selection.
  EmbodiedEvolutionConfig huge;
  huge.selection = SelectionScheme::centralized;
  huge.num_virtual_agents = 2000000000;
  CHECK(caught([&] { embevo::validate(huge, 4, 51); }).field() == "num_virtual_agents");
}

TEST_CASE("validate(GeneticOperatorConfig), validate(CentralizedSelectionConfig) and validate(LifetimeConfig)") {
  const InvalidField ops = caught([] { embevo::validate(GeneticOperatorConfig{0.5, 2.0, 0.1}); });
  CHECK(ops.scope() == "GeneticOperatorConfig");
  CHECK(ops.field() == "mutation_probability");
  CHECK(caught([] { embevo::validate(GeneticOperatorConfig{0.5, 0.1, -1.0}); }).field() == "mutation_stddev");
  CHECK_NOTHROW(embevo::validate(GeneticOperatorConfig{0.0, 1.0, 0.0}));  // the closed ranges' ends

  const InvalidField tournament = caught([] { embevo::validate(CentralizedSelectionConfig{0.1, 0, false}, 10); });
  CHECK(tournament.scope() == "CentralizedSelectionConfig");
  CHECK(tournament.field() == "tournament_size");
  CHECK(tournament.requirement() == "must be in [1, population size 10] (got 0)");
  CHECK_NOTHROW(embevo::validate(CentralizedSelectionConfig{1.0, 10, true}, 10));

  CHECK(caught([] { embevo::validate(LifetimeConfig{-1, 400.0, 500.0}); }).field() == "steps");
  CHECK(caught([] { embevo::validate(LifetimeConfig{10, 501.0, 500.0}); }).field() == "initial_energy");
  const InvalidField e_max = caught([] { embevo::validate(LifetimeConfig{10, 0.0, std::nan("")}); });
  CHECK(e_max.scope() == "LifetimeConfig");
  CHECK(e_max.field() == "max_energy");
  CHECK_NOTHROW(embevo::validate(LifetimeConfig{0, 0.0, 1e-300}));
}

TEST_CASE("a selection scheme's one text form, and back") {
  CHECK(embevo::selection_scheme_name(SelectionScheme::embodied) == "embodied");
  CHECK(embevo::selection_scheme_name(SelectionScheme::centralized) == "centralized");
  for (const auto scheme : {SelectionScheme::embodied, SelectionScheme::centralized}) {
    CHECK(embevo::selection_scheme_from_name(embevo::selection_scheme_name(scheme)) == scheme);
  }
  CHECK_THROWS_WITH(embevo::selection_scheme_from_name("Embodied"), Catch::Contains("\"Embodied\""));
  CHECK_THROWS_AS(embevo::selection_scheme_from_name(""), std::invalid_argument);
}
