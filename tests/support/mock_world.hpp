// A scripted stand-in for the survival world, for testing the embodied-evolution scheduler: its agents
// record what the scheduler did to them, its step() logs every slot it is given and emits a fixed energy
// change per step plus whatever a test's script adds (matings, captures, deaths by large negative deltas).
#pragma once

#include <embevo/evolution/world.hpp>

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace mock {

struct Agent {
  int id = -1;                          // creation order of make_agent()
  embevo::AgentId made_as{-1, -1};      // the AgentId given to make_agent()
  embevo::AgentId lifetime_id{-1, -1};  // the AgentId given at the last begin_lifetime()
  int lifetimes = 0;                    // begin_lifetime() calls
  embevo::Genotype lifetime_genotype;   // the genotype given at the last begin_lifetime()
  long steps = 0;                       // steps this agent controlled a robot
  long first_steps = 0;                 // of which first steps of a time-sharing
};

// One robot's slot as the world saw it in one step (before writing the outcome).
struct Entry {
  long step = 0;  // world step, from 1
  int robot = 0;
  int agent_id = -1;  // -1: idle robot
  bool first_step = false;
  double energy = 0.0;
  double max_energy = 0.0;
  embevo::Genotype genotype;  // a copy, only when log_genotypes is set and the robot is controlled
};

class World {
 public:
  using Agent = mock::Agent;
  using Slot = embevo::RobotSlot<Agent>;
  // Called for every controlled robot after the default energy delta has been written.
  using Script = std::function<void(long step, int robot, const Slot& slot, embevo::StepOutcome& outcome)>;

  explicit World(int robots, double energy_per_step_value = -1.0)
      : energy_per_step(energy_per_step_value), robots_(robots) {}

  [[nodiscard]] int num_robots() const { return robots_; }

  Agent make_agent(embevo::AgentId id) {
    Agent agent;
    agent.id = next_id_++;
    agent.made_as = id;
    return agent;
  }

  void begin_lifetime(Agent& agent, const embevo::Genotype& genotype, embevo::AgentId id) {
    ++agent.lifetimes;
    agent.lifetime_genotype = genotype;
    agent.lifetime_id = id;
  }

  // The generation hook: every (robot, generation) in call order, with the world step it came at.
  void begin_generation(int robot, int generation) {
    generation_starts.push_back({robot, generation, steps_});
  }

  void step(std::span<Slot> slots) {
    ++steps_;
    if (static_cast<int>(slots.size()) != robots_) ++wrong_slot_counts;
    for (std::size_t r = 0; r < slots.size(); ++r) {
      Slot& slot = slots[r];
      const embevo::StepOutcome& o = slot.outcome;
      if (o.energy_delta != 0.0 || o.reward != 0.0 || o.mating_partner != -1 || o.task_events != 0) ++stale_outcomes;
      Entry entry;
      entry.step = steps_;
      entry.robot = static_cast<int>(r);
      entry.agent_id = slot.agent != nullptr ? slot.agent->id : -1;
      entry.first_step = slot.first_step;
      entry.energy = slot.energy;
      entry.max_energy = slot.max_energy;
      if (log_genotypes && slot.genotype != nullptr) entry.genotype = *slot.genotype;
      log.push_back(std::move(entry));
      if (slot.agent == nullptr) continue;
      ++slot.agent->steps;
      if (slot.first_step) ++slot.agent->first_steps;
      slot.outcome.energy_delta = energy_per_step;
      if (script) script(steps_, static_cast<int>(r), slot, slot.outcome);
    }
  }

  [[nodiscard]] long steps() const { return steps_; }

  // The log entry of robot r in world step `step` (steps from 1).
  [[nodiscard]] const Entry& at(long step, int r) const {
    return log[static_cast<std::size_t>((step - 1) * robots_ + r)];
  }

  struct GenerationStart {
    int robot;
    int generation;
    long at_step;  // world steps done when the robot started the generation
  };

  double energy_per_step;
  Script script;
  std::vector<GenerationStart> generation_starts;
  bool log_genotypes = false;
  std::vector<Entry> log;    // robots_ entries per step, in robot order
  int stale_outcomes = 0;    // outcomes not reset to StepOutcome{} before a step
  int wrong_slot_counts = 0;  // steps given a span of another size than num_robots()

 private:
  int robots_;
  int next_id_ = 0;
  long steps_ = 0;
};

static_assert(embevo::EmbodiedWorld<World>);
static_assert(embevo::GenerationHookWorld<World>);

}  // namespace mock
