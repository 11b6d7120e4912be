// The last check before a program writes anything, made of the components' own public checks and building
// nothing (no arena is placed, no agent allocated): the world's (SurvivalWorld::validate: the arena, the coders,
// the potentials, the genotype's segments) and the scheduler's (embevo::validate of EmbodiedEvolutionConfig for
// the world's robots and the layout's genes). So a configuration that the config reader's validate() let through
// but a component would refuse still fails here, before any output. validate() is meant to make this check
// redundant; if it ever fires, its message says so.
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/task/genotype_layout.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/config.hpp>
#include <embevo/evolution/genotype.hpp>

#include <exception>
#include <new>
#include <string>

namespace survival {

// Runs the world's and the scheduler's checks of `config` (with its selection scheme). Throws ConfigError;
// std::bad_alloc passes through.
inline void check_runnable(const SurvivalConfig& config) {
  try {
    const auto layout = survival::paper_genotype_layout(config.genotype);
    SurvivalWorld::validate(config, layout);
    embevo::validate(config.evolution, config.robots, layout.size());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError("", std::string("the configuration cannot run (a check the config reader lacks): ") + e.what());
  }
}

}  // namespace survival
