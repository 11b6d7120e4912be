// The interface between the embodied-evolution scheduler (embodied_evolution.hpp) and a world in which
// N_sub robots act: what the scheduler tells the world about each robot before a step (which virtual agent
// controls it, with which genotype and energy) and what the world reports back after it.
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011), Appendix A (Algorithm 1) and Appendix B (Algorithm 2).
// The world plays the part of Controller() (Algorithm 1 line 12, Algorithm 2): it observes, selects a module,
// learns, detects a successful mating and reports the energy change of UpdateEnergy() (Algorithm 2 line 13).
// The scheduler owns everything of Algorithm 1 itself: the energies E (and the cap E_max), the alive flags A,
// the time-sharing order, ReprodCond()/GenOps() (lines 13-15), death (lines 16-18) and the new generation
// (lines 19-21). The scheduler knows nothing of arenas, sensors or learners.
#pragma once

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/evolution/genotype.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

namespace embevo {

// What the world reports for one robot after one step. The scheduler resets it to StepOutcome{} before every
// step, so a world writes only what happened. The scheduler checks it (embodied_evolution.hpp, run_step): a NaN
// energy_delta, or a mating_partner that is not another robot's index, is an error of the world.
struct StepOutcome {
  double energy_delta = 0.0;  // dE of UpdateEnergy (Algorithm 2 line 13): the controlling agent's energy change
  double reward = 0.0;        // global reward the agent received (statistics only; the world's learners used it)
  int mating_partner = -1;    // index of another robot with which a mating (genotype exchange) succeeded, or -1
  int task_events = 0;        // task events to count (e.g. the survival task's battery captures)
};

// Which virtual agent: agent `index` (0 .. N_va-1) of robot `robot`'s subpopulation (0 .. N_sub-1).
struct AgentId {
  int robot = 0;
  int index = 0;

  friend constexpr bool operator==(const AgentId&, const AgentId&) = default;
};

// One robot as the world sees it during one step.
template <class Agent>
struct RobotSlot {
  Agent* agent = nullptr;              // the virtual agent controlling this robot now; nullptr: the robot is idle
                                       // (centralized selection, waiting for the other robots) and should stand still
  const Genotype* genotype = nullptr;  // the controlling agent's genotype (nullptr when idle)
  double energy = 0.0;                 // its energy E before the step (the selector input E/E_max)
  double max_energy = 0.0;             // E_max
  bool first_step = false;             // first step of this agent's time-sharing: the controller must set
                                       // m_old = -1 (Algorithm 2 lines 2-3) before selecting a module
  StepOutcome outcome;                 // written by the world
};

// UpdateEnergy (Algorithm 2 line 13) with the cap of Section 3.4: E <- min(E + dE, E_max). A NaN dE gives NaN
// (the scheduler rejects it before).
[[nodiscard]] constexpr double updated_energy(double energy, double delta, double max_energy) noexcept {
  const double e = energy + delta;
  return max_energy < e ? max_energy : e;  // std::min(e, max_energy)
}

// Algorithm 1 lines 16-17: an agent whose energy fell below 0 dies.
[[nodiscard]] constexpr bool energy_depleted(double energy) noexcept { return energy < 0.0; }

// What a world reported for robot r, which an agent controlled in that step: the scheduler and
// evaluate_lifetime check it in every build, before they change anything. The energy change must not be NaN
// (NaN would make the agent immortal; an infinite change caps its energy or kills it); the mating partner is -1
// or another robot that an agent controlled in the same step (a self-mating would count as reproductive against
// Section 3.3's rule; an index past the robots would read past the slots). Throws std::logic_error naming
// `caller`, the robot and the value.
namespace detail {

// The message of a bad report (out of line and cold: the check's fast path stays a few compares).
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_bad_step_outcome(const char* caller, std::size_t r,
                                                                           const StepOutcome& out,
                                                                           std::size_t num_robots, bool idle) {
  const std::string where = std::string(caller) + ": the world's step reported for robot " + std::to_string(r) + " ";
  if (std::isnan(out.energy_delta)) throw std::logic_error(where + "a NaN energy_delta");
  const int p = out.mating_partner;
  const std::string why = p == static_cast<int>(r) ? std::string("a robot cannot mate with itself")
                          : idle                   ? std::string("that robot is idle")
                                                   : "expected -1 or a robot index (0.." +
                                                         std::to_string(num_robots - 1) + ")";
  throw std::logic_error(where + "mating_partner " + std::to_string(p) + ": " + why);
}

}  // namespace detail

template <class Agent>
void check_step_outcome(std::span<const RobotSlot<Agent>> slots, std::size_t r, const char* caller) {
  const StepOutcome& out = slots[r].outcome;
  const int p = out.mating_partner;
  const bool in_range = p >= 0 && static_cast<std::size_t>(p) < slots.size();
  const bool idle = in_range && slots[static_cast<std::size_t>(p)].agent == nullptr;
  if (std::isnan(out.energy_delta) || (p != -1 && (!in_range || idle || static_cast<std::size_t>(p) == r)))
      [[unlikely]] {
    detail::throw_bad_step_outcome(caller, r, out, slots.size(), idle);
  }
}

// A world that N_sub robots act in, each under the virtual agent the scheduler assigns to it.
//  - Agent: the per-virtual-agent controller state (learners, selector, cooldowns...), move-constructible (the
//    scheduler keeps them in a std::vector). The scheduler allocates N_sub x N_va of them once, with
//    make_agent(id) for every AgentId in robot-major order, and keeps them for the whole run.
//  - begin_lifetime(a, g, id): a new generation starts for agent a (= agent id) with genotype g: the learners'
//    Theta <- 0 (Algorithm 1 line 3) and any task state of the agent reset. g stays valid and unchanged for the
//    lifetime.
//  - step(slots): advances ALL robots together by one step (robots act simultaneously), robot r under
//    slots[r].agent, and writes slots[r].outcome. A robot may only report as mating partner another robot that
//    is controlled by an agent in the same step (slots[partner].agent != nullptr).
//  - Optionally, begin_generation(robot, generation) (GenerationHookWorld): robot `robot` starts generation
//    `generation` (from 0), called before the begin_lifetime of its agents. Under embodied selection robots
//    start their generations asynchronously, under centralized selection all together (in robot order).
template <class W>
concept EmbodiedWorld =
    // A movable Agent: the scheduler keeps its agents in a std::vector.
    requires { typename W::Agent; } && std::move_constructible<typename W::Agent> &&
    requires(W& w, const W& cw, typename W::Agent& a, const Genotype& g, AgentId id,
             std::span<RobotSlot<typename W::Agent>> slots) {
      { cw.num_robots() } -> std::convertible_to<int>;
      { w.make_agent(id) } -> std::same_as<typename W::Agent>;
      w.begin_lifetime(a, g, id);
      w.step(slots);
    };

// A world with the optional generation-boundary hook begin_generation(robot, generation).
template <class W>
concept GenerationHookWorld = requires(W& w, int robot, int generation) { w.begin_generation(robot, generation); };

// A world whose state can be saved between two steps and restored, for checkpoints of a whole run
// (EmbodiedEvolution::save_state / load_state, checkpoint/state_stream.hpp):
//  - save_state(out) / load_state(in): the world's own mutable state (bodies, objects, random engines, clocks);
//    load_state is given a world built with the same configuration and seed.
//  - save_agent(a, out) / load_agent(a, g, id, in): agent a's mutable controller state. load_agent is given an
//    agent made by make_agent(id) and its current genotype g, which stays valid as begin_lifetime's does (views
//    of it are rebuilt there, not saved).
template <class W>
concept CheckpointableWorld =
    EmbodiedWorld<W> && requires(W& w, const W& cw, typename W::Agent& a, const typename W::Agent& ca,
                                 const Genotype& g, AgentId id, StateWriter& out, StateReader& in) {
      cw.save_state(out);
      w.load_state(in);
      cw.save_agent(ca, out);
      w.load_agent(a, g, id, in);
    };

namespace detail {

// The hook, if the world has one.
template <class W>
void begin_generation(W& world, int robot, int generation) {
  if constexpr (GenerationHookWorld<W>) world.begin_generation(robot, generation);
}

}  // namespace detail

}  // namespace embevo
