// A virtual agent of the survival task (Sections 3.3-3.5): the paper's two-layered controller (Algorithm 2)
// made of the library's parts — a threshold module selector over five inputs, a foraging and a mating
// Sarsa(lambda) learner with tile coding, their shaping potentials as views into the genotype — plus the
// agent's post-mating cooldown.
#pragma once

#include "survival/arena/mating.hpp"

#include <embevo/control/module_selector.hpp>
#include <embevo/control/module_switch.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/rl/sarsa_lambda.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>

namespace survival {

inline constexpr std::size_t kTilings = 3;      // Section 3.3: three tilings (a compile-time size of the learners)
inline constexpr int kForagingActions = 5;      // Section 3.3
inline constexpr int kMatingActions = 7;        // Section 3.3; action 0 = (0, 0) is the mating action
inline constexpr int kSelectorInputs = 5;       // Section 3.4: x1..x5
inline constexpr int kMatingAction = 0;

using ForagingLearner = embevo::SarsaLambda<kForagingActions, kTilings>;
using MatingLearner = embevo::SarsaLambda<kMatingActions, kTilings>;
using ModuleSelector = embevo::ThresholdModuleSelector<kSelectorInputs>;

inline constexpr int foraging_module = embevo::foraging_module;  // the paper's module 1
inline constexpr int mating_module = embevo::mating_module;      // the paper's module 2

struct SurvivalAgent {
  SurvivalAgent(ForagingLearner foraging_learner, MatingLearner mating_learner, MatingCooldown mating_cooldown)
      : foraging(std::move(foraging_learner)), mating(std::move(mating_learner)), cooldown(mating_cooldown) {}

  ForagingLearner foraging;
  MatingLearner mating;
  embevo::ModuleSwitch module_switch;  // Algorithm 2 lines 2-5: m_old and m
  std::optional<ModuleSelector> selector;       // set by begin_lifetime: a view of w (G1:5)
  std::span<const double> foraging_potential;  // v^1: a view into the genotype (Section 3.5, G6:20)
  std::span<const double> mating_potential;    // v^2: G21:47
  MatingCooldown cooldown;
  bool shaping = true;  // false: Phi = 0 in the updates (the "without shaping" tests of Section 5)
  // What the agent did in the current step, kept between the two halves of the step.
  int module = foraging_module;
  int action = 0;
  std::int64_t last_world_step = -1;  // the world step this agent last controlled its robot in (-1: none yet)
};

}  // namespace survival
