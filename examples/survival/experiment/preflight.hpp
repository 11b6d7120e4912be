// The last check before a program writes anything: build what the run builds from its configuration — the
// world (arena, robots and packs placed, coders, potentials) and the scheduler with all its agents — so that a
// configuration that validate() let through but the run could not use still fails here, before any output.
// validate() is meant to make this check redundant; if it ever fires, its message says so.
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/genotype.hpp>

#include <exception>
#include <new>
#include <string>

namespace survival {

// Builds a world and a scheduler from `config` (with its selection scheme). Throws ConfigError; std::bad_alloc
// passes through.
inline void check_runnable(const SurvivalConfig& config) {
  try {
    const auto layout = survival::paper_genotype_layout(config.genotype);
    SurvivalWorld world(config, layout, 0);
    embevo::EmbodiedEvolution<SurvivalWorld> probe(world, layout, config.evolution, 0);
    (void)probe;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError("", std::string("the configuration cannot run (a check the config reader lacks): ") + e.what());
  }
}

}  // namespace survival
