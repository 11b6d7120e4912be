// Records a stretch of an evolutionary run (ReplayStretch) while the scheduler (Algorithm 1) runs it. The run
// loop calls before_step() and after_step() around every EmbodiedEvolution::run_step(), and the scheduler's
// observer hands on_agent_record() every AgentRecord (run_evolution's RunRecorder does; ReplayObserver wraps any
// other observer). A run that records nothing does neither (run_evolution keeps its plain evolution.run()), so
// recording costs nothing when it is off.
//
// Who controlled robot r in a step is read from the scheduler before the step (controlling_agent, generation,
// round, the genotype, the reproductive matings so far); what became of that agent after it:
//   - normally the scheduler's own values: energy(r, n) (UpdateEnergy, Algorithm 2 line 13), alive(r, n)
//     (line 16) and reproductive_matings(r, n) one more than before (ReprodCond() held, line 13);
//   - when the step ended the robot's generation (lines 19-21 then reset E, A and the counts), the agent's
//     AgentRecord, which the scheduler reports to the observer just before the reset;
//   - a generation the scheduler does not report (a robot's generations after the run's last, which it runs
//     only while the other robots finish) leaves the energy of that one step unknown (NaN) and no death or
//     reproductive mating recorded in it.
// A robot's time-sharings are counted from the steps: a new one starts whenever its (generation, round, agent)
// changes, since an agent controls its robot once per round.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/replay/replay_format.hpp"
#include "survival/replay/replay_recorder.hpp"
#include "survival/replay/replay_request.hpp"
#include "survival/task/survival_agent.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/observer.hpp>

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

namespace survival {

class EvolutionReplay {
 public:
  // Records `request.stretch` of a run with this configuration. Throws ReplayError for a layout the format
  // cannot show.
  EvolutionReplay(const ReplayRequest& request, const SurvivalConfig& config)
      : request_(request),
        num_robots_(config.robots),
        recorder_(config, survival::paper_genotype_layout(config.genotype),
                  request.stretch.kind == ReplayStretch::Kind::last_steps
                      ? static_cast<std::size_t>(request.stretch.steps)
                      : 0) {}

  // Before every run_step(): who controls each robot, and whether the step is in the stretch.
  template <class Evolution>
  void before_step(const Evolution& e) {
    for (int r = 0; r < num_robots_; ++r) {
      Before& b = before_[index(r)];
      b.agent = e.controlling_agent(r);
      b.generation = e.generation(r);
      b.round = e.round(r);
      reported_[index(r)].valid = false;
      TimeSharing& ts = time_sharing_[index(r)];
      if (b.agent < 0) continue;
      if (b.generation != ts.generation || b.round != ts.round || b.agent != ts.agent) {
        if (b.generation != ts.generation) ts.count = 0;
        ++ts.count;
        ts.generation = b.generation;
        ts.round = b.round;
        ts.agent = b.agent;
        // A copy: the step that ends a generation replaces the scheduler's genotypes before after_step() reads
        // this one (lines 19-21; centralized selection swaps in a new population).
        genotypes_[index(r)] = e.subpopulation(r)[static_cast<std::size_t>(b.agent)];
      }
      b.reproductive_matings = e.reproductive_matings(r, b.agent);
      b.agent_state = &e.agent(r, b.agent);
      b.genotype = &genotypes_[index(r)];
    }
    in_stretch_ = in_stretch();
  }

  // After every run_step(): the frame, when the step is in the stretch.
  template <class Evolution>
  void after_step(const Evolution& e, const SurvivalWorld& world) {
    if (!in_stretch_) return;
    for (int r = 0; r < num_robots_; ++r) {
      const Before& b = before_[index(r)];
      ReplayController& c = controllers_[index(r)];
      c = ReplayController{};
      if (b.agent < 0) continue;
      c.agent = b.agent_state;
      c.genotype = b.genotype;
      c.index = b.agent;
      c.generation = b.generation + 1;
      c.round = b.round;
      c.time_sharing = time_sharing_[index(r)].count;
      const Reported& rep = reported_[index(r)];
      if (rep.valid) {
        c.energy = rep.final_energy;
        c.died = !rep.survived;  // it was alive when the step began, since it controlled the robot
        c.reproductive = rep.reproductive_matings > b.reproductive_matings;
      } else if (e.generation(r) != b.generation) {
        c.energy = std::numeric_limits<double>::quiet_NaN();  // an unreported generation ended here
      } else {
        c.energy = e.energy(r, b.agent);
        c.died = !e.alive(r, b.agent);
        c.reproductive = e.reproductive_matings(r, b.agent) > b.reproductive_matings;
      }
    }
    recorder_.record(e.world_steps() - 1, world,
                     std::span<const ReplayController>(controllers_.data(), index(num_robots_)));
  }

  // The scheduler's report of an agent whose robot ends its generation (through ReplayObserver).
  void on_agent_record(const embevo::AgentRecord& record) noexcept {
    const std::size_t r = index(record.robot);
    if (record.robot < 0 || record.robot >= num_robots_ || before_[r].agent != record.index) return;
    reported_[r] = Reported{true, record.final_energy, record.survived, record.reproductive_matings};
  }

  [[nodiscard]] const ReplayRequest& request() const noexcept { return request_; }
  [[nodiscard]] const ReplayRecorder& recorder() const noexcept { return recorder_; }

 private:
  struct Before {
    int agent = -1;
    int generation = 0;
    int round = 0;
    int reproductive_matings = 0;
    const SurvivalAgent* agent_state = nullptr;
    const embevo::Genotype* genotype = nullptr;
  };
  struct Reported {
    bool valid = false;
    double final_energy = 0.0;
    bool survived = true;
    int reproductive_matings = 0;
  };
  struct TimeSharing {
    int generation = -1;
    int round = -1;
    int agent = -1;
    int count = 0;
  };

  static constexpr std::size_t index(int r) noexcept { return static_cast<std::size_t>(r); }

  [[nodiscard]] bool in_stretch() const noexcept {
    const ReplayStretch& s = request_.stretch;
    if (s.kind == ReplayStretch::Kind::last_steps) return true;
    const Before& b = before_[index(s.robot)];
    if (b.agent < 0 || b.generation != s.generation - 1) return false;
    if (s.kind == ReplayStretch::Kind::lifetime) return b.agent == s.agent;
    return s.time_sharing == 0 || time_sharing_[index(s.robot)].count == s.time_sharing;
  }

  ReplayRequest request_;
  int num_robots_;
  ReplayRecorder recorder_;
  std::array<Before, kMaxRobots> before_{};
  std::array<Reported, kMaxRobots> reported_{};
  std::array<TimeSharing, kMaxRobots> time_sharing_{};
  std::array<ReplayController, kMaxRobots> controllers_{};
  std::array<embevo::Genotype, kMaxRobots> genotypes_{};  // each robot's controlling genotype, copied
  bool in_stretch_ = false;
};

// The scheduler's observer for a recorded run: the run's own observer, and the replay told of each ending
// lifetime's AgentRecord (EvolutionReplay::on_agent_record).
template <class Inner>
struct ReplayObserver {
  Inner inner;
  EvolutionReplay* replay = nullptr;

  void on_agent_record(const embevo::AgentRecord& record) {
    inner.on_agent_record(record);
    replay->on_agent_record(record);
  }
  void on_generation_complete(const embevo::GenerationSummary& summary) { inner.on_generation_complete(summary); }
};

}  // namespace survival
