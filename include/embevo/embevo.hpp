// Umbrella header: every public component of embevo.
#pragma once

// math/: portable elementary functions (the same bits on every platform) and the backends components take
#include <embevo/math/backend.hpp>
#include <embevo/math/batch.hpp>
#include <embevo/math/elementary.hpp>

// checkpoint/: the byte streams a component's state is saved to and restored from
#include <embevo/checkpoint/state_stream.hpp>

// random/: the engine and the library's own distributions
#include <embevo/random/distributions.hpp>
#include <embevo/random/streams.hpp>
#include <embevo/random/xoshiro256.hpp>

// features/: state representation, tile coding (Section 3.3) and RBF potentials (Eq. 9-10)
#include <embevo/features/config.hpp>
#include <embevo/features/feature_state.hpp>
#include <embevo/features/rbf_potential.hpp>
#include <embevo/features/tile_coder.hpp>

// rl/: action selection (Eq. 6) and Sarsa(lambda) (Algorithm 3)
#include <embevo/rl/action_selection.hpp>
#include <embevo/rl/sarsa_lambda.hpp>

// control/: the module selector and switch of the two-layered architecture (Algorithm 2)
#include <embevo/control/module_selector.hpp>
#include <embevo/control/module_switch.hpp>

// evolution/: genotypes, GA operators, reproduction condition, the schedulers (Algorithm 1, Section 3.6)
#include <embevo/evolution/centralized_selection.hpp>
#include <embevo/evolution/config.hpp>
#include <embevo/evolution/embodied_evolution.hpp>
#include <embevo/evolution/generation_report.hpp>
#include <embevo/evolution/genetic_operators.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/lifetime_evaluation.hpp>
#include <embevo/evolution/observer.hpp>
#include <embevo/evolution/offspring_list.hpp>
#include <embevo/evolution/reproduction_condition.hpp>
#include <embevo/evolution/streams.hpp>
#include <embevo/evolution/world.hpp>
