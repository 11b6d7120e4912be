// The scheduler's reporting (observer.hpp's records and summaries), apart from the scheduling: robots end their
// generations asynchronously (Section 2.1), so each robot's AgentRecords go to the observer at once and into the
// GenerationSummary of their generation, and a summary goes to the observer only when every robot has completed
// that generation (Figure 4 plots one point per generation over all N_sub x N_va agents).
//
// Only generations 0 .. generations-1 are reported: a robot that has completed config.generations keeps running
// until every robot has (embodied_evolution.hpp), and its later generations are dropped here.
#pragma once

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/evolution/observer.hpp>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <type_traits>
#include <utility>

namespace embevo {

// The records and per-generation summaries of one run, for an observer (observer.hpp).
template <class Observer>
  requires EvolutionObserver<Observer>
class GenerationReport {
 public:
  // Reports generations 0 .. generations-1 to `observer`, which the report owns.
  explicit GenerationReport(int generations, Observer observer = {})
      : generations_(generations), observer_(std::move(observer)) {}

  // One agent's record at the end of its robot's generation record.generation: observer.on_agent_record(record)
  // and the record's share of that generation's summary. Ignored for generations >= generations.
  void record(const AgentRecord& record) {
    const int g = record.generation;
    if (g < 0 || g >= generations_ || g < first_pending_) return;
    while (first_pending_ + static_cast<int>(pending_.size()) <= g) {
      GenerationSummary summary;
      summary.generation = first_pending_ + static_cast<int>(pending_.size());
      pending_.push_back(summary);
    }
    pending_[static_cast<std::size_t>(g - first_pending_)].add(record);
    observer_.on_agent_record(record);
  }

  // Every robot has completed `completed` generations: the summaries of generations < completed not yet sent go to
  // observer.on_generation_complete, in order, each with agent_steps (the scheduler's count at this moment).
  void complete(int completed, std::int64_t agent_steps) {
    while (!pending_.empty() && first_pending_ < completed) {
      pending_.front().agent_steps = agent_steps;
      observer_.on_generation_complete(pending_.front());
      pending_.pop_front();
      ++first_pending_;
    }
  }

  // The pending summaries and, when it has them, the observer's save_state / load_state (CheckpointableObserver),
  // for checkpoints. An observer without them must hold no state (std::is_empty_v), or a restored run would
  // report what it lost.
  void save_state(StateWriter& out) const {
    static_assert(CheckpointableObserver<Observer> || std::is_empty_v<Observer>,
                  "a stateful observer needs save_state(StateWriter&) const and load_state(StateReader&)");
    out.put(first_pending_);
    out.put<std::uint64_t>(pending_.size());
    for (const GenerationSummary& s : pending_) {  // field by field: no padding bytes written
      for (const int v : {s.generation, s.agents, s.survivors}) out.put(v);
      for (const std::int64_t v : {s.matings, s.reproductive_matings, s.task_events, s.steps_lived, s.agent_steps}) {
        out.put(v);
      }
      out.put(s.reward_sum);
      out.put(s.final_energy_sum);
    }
    if constexpr (CheckpointableObserver<Observer>) observer_.save_state(out);
  }
  void load_state(StateReader& in) {
    in.get_into(first_pending_, "GenerationReport");
    const std::size_t n = in.get_count(static_cast<std::size_t>(generations_) + 1, "GenerationReport");
    pending_.clear();
    for (std::size_t k = 0; k < n; ++k) {
      GenerationSummary& s = pending_.emplace_back();
      for (int* v : {&s.generation, &s.agents, &s.survivors}) in.get_into(*v, "GenerationReport");
      for (std::int64_t* v : {&s.matings, &s.reproductive_matings, &s.task_events, &s.steps_lived, &s.agent_steps}) {
        in.get_into(*v, "GenerationReport");
      }
      in.get_into(s.reward_sum, "GenerationReport");
      in.get_into(s.final_energy_sum, "GenerationReport");
    }
    if constexpr (CheckpointableObserver<Observer>) observer_.load_state(in);
  }

  // The observer the records and summaries go to.
  [[nodiscard]] Observer& observer() noexcept { return observer_; }
  [[nodiscard]] const Observer& observer() const noexcept { return observer_; }
  // The generations reported (0 .. generations() - 1).
  [[nodiscard]] int generations() const noexcept { return generations_; }

 private:
  int generations_;
  Observer observer_;
  std::deque<GenerationSummary> pending_;  // generations first_pending_ .. not yet completed by every robot
  int first_pending_ = 0;
};

}  // namespace embevo
