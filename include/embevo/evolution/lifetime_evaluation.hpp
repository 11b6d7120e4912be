// One lifetime of fixed agents in a World, without evolution: each robot is controlled by one agent with a
// given genotype for one continuous period of `steps` steps (no time-sharing turns), with Algorithm 1's energy
// rules. This is what Section 5's tests of evolved individuals do ("we tested the two solutions ... for a
// lifetime (1200 time steps)", with and without their shaping rewards), and what a within-lifetime learning
// curve of an evolved genotype needs.
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011): Algorithm 1 line 3 (Theta <- 0, the world's begin_lifetime),
// line 7 (E <- E_init), line 12 (the world's step: Controller()), lines 16-18 (death at E < 0: the robot is
// idle from the next step on); Algorithm 2 line 13 (UpdateEnergy, capped at E_max, Section 3.4).
#pragma once

#include <embevo/evolution/config.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/world.hpp>

#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace embevo {

// LifetimeConfig (steps, E_init, E_max) and its validate() are in config.hpp.

// What one robot's agent did in the lifetime.
struct LifetimeRecord {
  int steps_lived = 0;       // steps controlled: `steps`, or up to and including the step in which E fell below 0
  int task_events = 0;       // sum of the world's task_events (battery captures)
  int matings = 0;           // successful matings (the world reported a partner)
  double reward_sum = 0.0;   // sum of the world's rewards
  double final_energy = 0.0;  // E at the end (E_init after 0 steps; 0 for an idle robot)
  bool survived = true;       // never had E < 0 (false for an idle robot)
};

// Ignores every step.
struct IgnoreSteps {
  template <class Slots>
  void operator()(int /*step*/, const Slots& /*slots*/) const noexcept {}
};

// Runs one lifetime: robot r under the agent world.make_agent({r, 0}) with genotypes[r] (world.begin_generation(r, 0)
// if the world has it, then begin_lifetime(agent, genotypes[r], {r, 0})); an empty genotype leaves robot r idle all
// along. `on_step(t, slots)` is called after every step t = 0 .. steps-1 with the robots' slots
// (std::span<const RobotSlot<Agent>>), whose outcomes hold what the world reported. The genotypes must stay valid
// during the call. Throws std::invalid_argument for a genotype count other than world.num_robots(), InvalidField for
// an invalid config (validate(LifetimeConfig)), and std::logic_error if the world reports for a live robot a NaN
// energy change or a mating partner that is not another live robot (as EmbodiedEvolution::run_step).
template <EmbodiedWorld World, class OnStep = IgnoreSteps>
std::vector<LifetimeRecord> evaluate_lifetime(World& world, std::span<const Genotype> genotypes,
                                              const LifetimeConfig& config, OnStep&& on_step = {}) {
  using Agent = typename World::Agent;
  const auto n = static_cast<std::size_t>(world.num_robots());
  if (genotypes.size() != n) {
    throw std::invalid_argument("evaluate_lifetime: expected one genotype per robot (" + std::to_string(n) +
                                "), got " + std::to_string(genotypes.size()));
  }
  validate(config);
  std::vector<Agent> agents;
  agents.reserve(n);
  for (std::size_t r = 0; r < n; ++r) {
    const AgentId id{static_cast<int>(r), 0};
    agents.push_back(world.make_agent(id));
    if (genotypes[r].empty()) continue;
    detail::begin_generation(world, id.robot, 0);
    world.begin_lifetime(agents.back(), genotypes[r], id);
  }
  std::vector<RobotSlot<Agent>> slots(n);
  std::vector<double> energy(n, config.initial_energy);
  std::vector<LifetimeRecord> records(n);
  std::vector<char> alive(n);
  for (std::size_t r = 0; r < n; ++r) {
    alive[r] = genotypes[r].empty() ? 0 : 1;
    records[r].survived = alive[r] != 0;
    records[r].final_energy = alive[r] != 0 ? config.initial_energy : 0.0;
  }
  for (int t = 0; t < config.steps; ++t) {
    for (std::size_t r = 0; r < n; ++r) {
      RobotSlot<Agent>& s = slots[r];
      const bool live = alive[r] != 0;
      s = RobotSlot<Agent>{};
      s.agent = live ? &agents[r] : nullptr;
      s.genotype = live ? &genotypes[r] : nullptr;
      s.energy = energy[r];
      s.max_energy = config.max_energy;
      s.first_step = t == 0;
    }
    world.step(std::span<RobotSlot<Agent>>(slots));
    for (std::size_t r = 0; r < n; ++r) {  // what the world reported, checked before anything is counted
      if (alive[r] != 0) check_step_outcome(std::span<const RobotSlot<Agent>>(slots), r, "evaluate_lifetime");
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (alive[r] == 0) continue;
      const StepOutcome& o = slots[r].outcome;
      energy[r] = updated_energy(energy[r], o.energy_delta, config.max_energy);  // Algorithm 2 line 13
      LifetimeRecord& rec = records[r];
      rec.task_events += o.task_events;
      rec.matings += o.mating_partner >= 0 ? 1 : 0;
      rec.reward_sum += o.reward;
      rec.steps_lived = t + 1;
      rec.final_energy = energy[r];
      if (energy_depleted(energy[r])) {  // Algorithm 1 lines 16-17
        alive[r] = 0;
        rec.survived = false;
      }
    }
    on_step(t, std::span<const RobotSlot<Agent>>(slots));
  }
  return records;
}

}  // namespace embevo
