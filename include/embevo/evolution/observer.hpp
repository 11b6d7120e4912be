// What the embodied-evolution scheduler (embodied_evolution.hpp) reports about a run: one AgentRecord per
// virtual agent and generation, when that agent's robot ends the generation (before the new generation
// replaces the genotypes), and one GenerationSummary when EVERY robot has completed a generation g (so a
// program can write one row per generation although robots turn over asynchronously).
//
// Paper: Elfwing, Uchibe, Doya & Christensen (2011), Section 4.1 / Figure 4: the average number of
// reproductive matings and of battery captures (task events) per virtual agent and generation; Section 3.6:
// the number of reproductive matings is also the fitness of the centralized scheme.
//
// An observer is any type with on_agent_record(const AgentRecord&) and
// on_generation_complete(const GenerationSummary&); the scheduler calls them directly (no virtual call), and
// only at generation ends, never per step.
#pragma once

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/evolution/genotype.hpp>

#include <cstdint>
#include <utility>

namespace embevo {

// One virtual agent's life in one generation.
struct AgentRecord {
  int robot = 0;                 // robot (subpopulation) index, 0 .. N_sub-1
  int index = 0;                 // index of the agent in its subpopulation, 0 .. N_va-1
  int generation = 0;            // generation, counted from 0 (the initial random population)
  int matings = 0;               // successful matings (genotype exchanges)
  int reproductive_matings = 0;  // successful matings for which ReprodCond() held (Algorithm 1 line 13)
  int task_events = 0;           // sum of the world's task_events (battery captures)
  int steps_lived = 0;           // steps the agent controlled its robot: N_ts x T_ts if it survived, else the
                                 // number of steps up to and including the one in which E fell below 0
  bool survived = false;         // alive at the end of the generation (never had E < 0)
  double final_energy = 0.0;     // E at the end of the generation (negative for an agent that died)
  double reward_sum = 0.0;       // sum of the world's reported rewards
  const Genotype& genotype;      // the agent's genotype; valid only during the callback
};

// Totals over all N_sub x N_va agents of one generation.
struct GenerationSummary {
  int generation = 0;
  int agents = 0;     // number of records added (N_sub x N_va)
  int survivors = 0;  // agents that survived the full lifetime
  std::int64_t matings = 0;
  std::int64_t reproductive_matings = 0;
  std::int64_t task_events = 0;
  std::int64_t steps_lived = 0;
  double reward_sum = 0.0;
  double final_energy_sum = 0.0;
  std::int64_t agent_steps = 0;  // the scheduler's total agent-steps when the generation was completed by all

  // Adds one agent's record to the totals.
  void add(const AgentRecord& record) noexcept {
    ++agents;
    survivors += record.survived ? 1 : 0;
    matings += record.matings;
    reproductive_matings += record.reproductive_matings;
    task_events += record.task_events;
    steps_lived += record.steps_lived;
    reward_sum += record.reward_sum;
    final_energy_sum += record.final_energy;
  }

  // Per-agent averages (Figure 4 plots mean_reproductive_matings and mean_task_events); 0 when empty.
  [[nodiscard]] double mean_matings() const noexcept { return per_agent(static_cast<double>(matings)); }
  [[nodiscard]] double mean_reproductive_matings() const noexcept {
    return per_agent(static_cast<double>(reproductive_matings));
  }
  [[nodiscard]] double mean_task_events() const noexcept { return per_agent(static_cast<double>(task_events)); }
  [[nodiscard]] double mean_steps_lived() const noexcept { return per_agent(static_cast<double>(steps_lived)); }
  [[nodiscard]] double mean_reward() const noexcept { return per_agent(reward_sum); }
  [[nodiscard]] double mean_final_energy() const noexcept { return per_agent(final_energy_sum); }
  [[nodiscard]] double survival_rate() const noexcept { return per_agent(static_cast<double>(survivors)); }

 private:
  [[nodiscard]] double per_agent(double total) const noexcept { return agents > 0 ? total / agents : 0.0; }
};

template <class O>
concept EvolutionObserver = requires(O& observer, const AgentRecord& record, const GenerationSummary& summary) {
  observer.on_agent_record(record);
  observer.on_generation_complete(summary);
};

// An observer whose state a checkpoint saves and restores (GenerationReport::save_state, checkpoint/).
template <class O>
concept CheckpointableObserver = requires(const O& co, O& o, StateWriter& out, StateReader& in) {
  co.save_state(out);
  o.load_state(in);
};

// The default: observes nothing.
struct NullObserver {
  void on_agent_record(const AgentRecord& /*record*/) noexcept {}
  void on_generation_complete(const GenerationSummary& /*summary*/) noexcept {}
};

// An observer made of two callables, e.g. lambdas: make_observer([&](const AgentRecord& r) {...},
// [&](const GenerationSummary& s) {...}).
template <class OnAgentRecord, class OnGenerationComplete>
struct CallbackObserver {
  OnAgentRecord agent_record;
  OnGenerationComplete generation_complete;

  void on_agent_record(const AgentRecord& record) { agent_record(record); }
  void on_generation_complete(const GenerationSummary& summary) { generation_complete(summary); }
};

template <class OnAgentRecord, class OnGenerationComplete>
[[nodiscard]] CallbackObserver<OnAgentRecord, OnGenerationComplete> make_observer(OnAgentRecord on_agent_record,
                                                                                  OnGenerationComplete on_generation) {
  return {std::move(on_agent_record), std::move(on_generation)};
}

static_assert(EvolutionObserver<NullObserver>);

}  // namespace embevo
