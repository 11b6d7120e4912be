// The configuration types of the evolution module and their checks, apart from the algorithms: what a program's
// configuration reads, writes and validates without including the scheduler. Every default is the paper's value.
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011): Section 3.4 (E_init, E_max), Section 3.5 (N_va, N_ts, T_ts,
// GenOps' p_c, p_m, sigma; 400 generations), Section 3.6 (the centralized baseline's elitism and tournaments).
//
// Errors: every check throws embevo::InvalidField (a std::invalid_argument) whose what() is one line naming the
// struct and the field, and whose field() is a stable identifier of the field (its member path in the struct
// validated, e.g. "initial_energy" or "genetic_operators.mutation_stddev"), so that a program can report the error
// under its own name for the field (a JSON key, a flag).
#pragma once

#include <embevo/detail/format.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace embevo {

// A configuration field outside its valid range. what() = scope() + "." + field() + " " + requirement(), e.g.
// "EmbodiedEvolutionConfig.initial_energy must be in [0, max_energy = 500] (got 600)".
class InvalidField : public std::invalid_argument {
 public:
  // scope: the struct (or component) validated; field: the member path inside it; requirement: what was expected
  // and what was given.
  InvalidField(std::string scope, std::string field, std::string requirement)
      : std::invalid_argument(scope + "." + field + " " + requirement),
        scope_(std::move(scope)),
        field_(std::move(field)),
        requirement_(std::move(requirement)) {}

  // The struct or component whose field is invalid ("EmbodiedEvolutionConfig").
  [[nodiscard]] const std::string& scope() const noexcept { return scope_; }
  // The field's member path inside scope() ("genetic_operators.mutation_stddev"); stable across releases.
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  // The rest of the message: what was expected, and the value given ("must be >= 1 (got 0)").
  [[nodiscard]] const std::string& requirement() const noexcept { return requirement_; }

 private:
  std::string scope_;
  std::string field_;
  std::string requirement_;
};

// The two ways a new generation is made.
enum class SelectionScheme {
  embodied,     // the paper's scheme: offspring list O per robot, asynchronous turnover (Section 2.1)
  centralized,  // the baseline of Section 3.6: elitism + tournaments over the whole population
};

// "embodied" or "centralized": the one text form of a scheme (configs, outputs).
[[nodiscard]] constexpr std::string_view selection_scheme_name(SelectionScheme scheme) noexcept {
  return scheme == SelectionScheme::centralized ? "centralized" : "embodied";
}

// The scheme whose selection_scheme_name() is `text`; throws std::invalid_argument for any other text.
[[nodiscard]] inline SelectionScheme selection_scheme_from_name(std::string_view text) {
  if (text == selection_scheme_name(SelectionScheme::embodied)) return SelectionScheme::embodied;
  if (text == selection_scheme_name(SelectionScheme::centralized)) return SelectionScheme::centralized;
  throw std::invalid_argument("unknown selection scheme \"" + std::string(text) +
                              "\" (expected embodied or centralized)");
}

// GenOps() of Algorithm 1 line 14 (Section 3.5): one-point crossover, then per-gene Gaussian mutation.
struct GeneticOperatorConfig {
  double crossover_probability = 1.0;  // p_c
  double mutation_probability = 0.1;   // p_m, per gene
  double mutation_stddev = 0.1;        // sigma of the added N(0, sigma^2)
};

// The centralized baseline of Section 3.6.
struct CentralizedSelectionConfig {
  double elite_fraction = 0.1;    // share of the new population copied unchanged from the fittest
  int tournament_size = 2;        // k, individuals drawn without replacement per tournament
  bool recombine_elites = false;  // false: elites pass unchanged; true: elite copies are paired and mutated too
};

// The scheduler of Algorithm 1 (embodied_evolution.hpp).
struct EmbodiedEvolutionConfig {
  int num_virtual_agents = 20;    // N_va, virtual agents per robot
  int num_time_sharings = 3;      // N_ts, time-sharings per agent and generation
  int time_sharing_steps = 400;   // T_ts, steps per time-sharing
  double initial_energy = 400.0;  // E_init
  double max_energy = 500.0;      // E_max
  int generations = 400;          // the termination condition of Algorithm 1 line 2
  SelectionScheme selection = SelectionScheme::embodied;
  GeneticOperatorConfig genetic_operators{};  // GenOps() (also used by the centralized scheme)
  CentralizedSelectionConfig centralized{};   // used only when selection == centralized
};

// One lifetime of fixed agents (lifetime_evaluation.hpp): Section 5's test of evolved individuals.
struct LifetimeConfig {
  int steps = 1200;               // N_ts x T_ts of the paper (Section 3.5)
  double initial_energy = 400.0;  // E_init (Section 3.4)
  double max_energy = 500.0;      // E_max (Section 3.4)
};

namespace detail {

// The checks, for a config found at `prefix` inside the struct `scope` (prefix "" or "genetic_operators.").
inline void check_genetic_operators(const GeneticOperatorConfig& c, const std::string& scope,
                                    const std::string& prefix) {
  const auto probability = [&](double p, const char* field) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw InvalidField(scope, prefix + field, "must be in [0, 1] (got " + format_double(p) + ")");
    }
  };
  probability(c.crossover_probability, "crossover_probability");
  probability(c.mutation_probability, "mutation_probability");
  if (!std::isfinite(c.mutation_stddev) || c.mutation_stddev < 0.0) {
    throw InvalidField(scope, prefix + "mutation_stddev",
                       "must be finite and >= 0 (got " + format_double(c.mutation_stddev) + ")");
  }
}

inline void check_centralized(const CentralizedSelectionConfig& c, int population_size, const std::string& scope,
                              const std::string& prefix) {
  if (!(c.elite_fraction >= 0.0 && c.elite_fraction <= 1.0)) {
    throw InvalidField(scope, prefix + "elite_fraction",
                       "must be in [0, 1] (got " + format_double(c.elite_fraction) + ")");
  }
  if (c.tournament_size < 1 || c.tournament_size > population_size) {
    throw InvalidField(scope, prefix + "tournament_size",
                       "must be in [1, population size " + std::to_string(population_size) + "] (got " +
                           std::to_string(c.tournament_size) + ")");
  }
}

// E_max finite and > 0, 0 <= E_init <= E_max.
inline void check_energies(double initial_energy, double max_energy, const std::string& scope) {
  if (!(std::isfinite(max_energy) && max_energy > 0.0)) {
    throw InvalidField(scope, "max_energy", "must be finite and > 0 (got " + format_double(max_energy) + ")");
  }
  if (!(std::isfinite(initial_energy) && initial_energy >= 0.0 && initial_energy <= max_energy)) {
    throw InvalidField(scope, "initial_energy",
                       "must be in [0, max_energy = " + format_double(max_energy) + "] (got " +
                           format_double(initial_energy) + ")");
  }
}

}  // namespace detail

// Throws InvalidField (scope "GeneticOperatorConfig") for a probability outside [0, 1] or a negative or
// non-finite mutation_stddev.
inline void validate(const GeneticOperatorConfig& config) {
  detail::check_genetic_operators(config, "GeneticOperatorConfig", "");
}

// Throws InvalidField (scope "CentralizedSelectionConfig") for an elite fraction outside [0, 1] or a tournament
// size outside [1, population_size].
inline void validate(const CentralizedSelectionConfig& config, int population_size) {
  detail::check_centralized(config, population_size, "CentralizedSelectionConfig", "");
}

// Everything the scheduler checks before it starts, for a world of `num_robots` robots and a genotype layout of
// `genes` genes: counts >= 1, E_max finite and > 0, 0 <= E_init <= E_max, a known scheme, the GenOps config
// (fields "genetic_operators.*") and, under centralized selection only, the centralized config against a
// population of num_robots x N_va (fields "centralized.*"). Throws InvalidField with scope
// "EmbodiedEvolutionConfig"; the two arguments are reported as fields "num_robots" and "genes" of scope
// "EmbodiedEvolution".
inline void validate(const EmbodiedEvolutionConfig& c, int num_robots, int genes) {
  const std::string scope = "EmbodiedEvolutionConfig";
  const auto require_positive = [&](int value, const char* field) {
    if (value < 1) throw InvalidField(scope, field, "must be >= 1 (got " + std::to_string(value) + ")");
  };
  require_positive(c.num_virtual_agents, "num_virtual_agents");
  require_positive(c.num_time_sharings, "num_time_sharings");
  require_positive(c.time_sharing_steps, "time_sharing_steps");
  require_positive(c.generations, "generations");
  detail::check_energies(c.initial_energy, c.max_energy, scope);
  if (c.selection != SelectionScheme::embodied && c.selection != SelectionScheme::centralized) {
    throw InvalidField(scope, "selection", "must be embodied or centralized");
  }
  detail::check_genetic_operators(c.genetic_operators, scope, "genetic_operators.");
  if (num_robots < 1) {
    throw InvalidField("EmbodiedEvolution", "num_robots",
                       "(the world's num_robots()) must be >= 1 (got " + std::to_string(num_robots) + ")");
  }
  if (genes < 1) {
    throw InvalidField("EmbodiedEvolution", "genes",
                       "(of the genotype layout) must be >= 1 (got " + std::to_string(genes) + ")");
  }
  if (c.selection == SelectionScheme::centralized) {
    const long long population = static_cast<long long>(num_robots) * c.num_virtual_agents;
    if (population > 0x7fffffffLL) {
      throw InvalidField(scope, "num_virtual_agents", "times num_robots must fit in int (got " +
                                                          std::to_string(population) + ")");
    }
    detail::check_centralized(c.centralized, static_cast<int>(population), scope, "centralized.");
  }
}

// Throws InvalidField (scope "LifetimeConfig") unless steps >= 0, E_max is finite and > 0 and
// 0 <= E_init <= E_max.
inline void validate(const LifetimeConfig& c) {
  if (c.steps < 0) {
    throw InvalidField("LifetimeConfig", "steps", "must be >= 0 (got " + std::to_string(c.steps) + ")");
  }
  detail::check_energies(c.initial_energy, c.max_energy, "LifetimeConfig");
}

}  // namespace embevo
