// The survival task's world (Sections 3.1-3.5): the arena (arena/arena.hpp: robots, packs, cameras, infrared)
// under the virtual agents' two-layered controllers (Algorithm 2: the module selector of Section 3.4 over the
// foraging and mating Sarsa(lambda) modules of Algorithm 3). It implements embevo::EmbodiedWorld, so the
// library's scheduler (Algorithm 1) runs it without knowing what an arena is. One step() advances every robot
// by 240 ms under the agent that controls it:
//
//   1. decide  — each controlled robot: selector input x (Section 3.4), module m (Algorithm 2 lines 2-7),
//                the module's state, tiles and potential, and Algorithm 3 lines 2-13 give the action;
//   2. move    — the arena moves all robots together (motion.hpp);
//   3. events  — the arena's battery captures and matings; rewards, energy changes, cooldowns and tail LEDs;
//   4. sense   — the arena's cameras (with noise) and not-visible memories;
//   5. learn   — each agent's learner finishes Algorithm 3 (lines 14-23) with the reward and the new state.
//
// The agents on robot r draw their action selection from robot r's random stream (Arena::robot_rng).
#pragma once

#include "survival/arena/arena.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/task/genotype_layout.hpp"
#include "survival/task/survival_agent.hpp"

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/world.hpp>
#include <embevo/features/rbf_potential.hpp>
#include <embevo/features/tile_coder.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>

namespace survival {

class SurvivalWorld {
 public:
  using Agent = SurvivalAgent;
  using Slot = embevo::RobotSlot<Agent>;
  using Coder = embevo::TileCoder<2, kTilings>;
  using Potential = embevo::RbfPotential<2>;

  SurvivalWorld(const SurvivalConfig& config, const embevo::GenotypeLayout& layout, std::uint64_t seed)
      : config_(config),
        arena_(arena_setup(config), seed),
        foraging_coder_(coder_config(config.learning, 1)),
        mating_coder_(coder_config(config.learning, 2)),
        foraging_potential_(potential_config(config.learning, 1)),
        mating_potential_(potential_config(config.learning, 2)),
        traces_(config.learning.traces),
        genes_(layout) {
    survival::validate(config_.encoder);
    check_segments(genes_, foraging_potential_.num_parameters(), mating_potential_.num_parameters());
    for (std::size_t a = 0; a < foraging_arcs_.size(); ++a) foraging_arcs_[a] = arc(config_.task.foraging_actions[a]);
    for (std::size_t a = 0; a < mating_arcs_.size(); ++a) mating_arcs_[a] = arc(config_.task.mating_actions[a]);
  }

  // Every check the constructor makes, without building the arena or any agent: the arena's setup
  // (Arena::validate), the encoder, both modules' tile coder and potential configurations, and the layout's
  // segments w, v^1 and v^2 against the selector's inputs and the potentials' parameters. Throws
  // std::invalid_argument naming the first problem.
  static void validate(const SurvivalConfig& config, const embevo::GenotypeLayout& layout) {
    Arena::validate(arena_setup(config));
    survival::validate(config.encoder);
    (void)Coder(coder_config(config.learning, 1));
    (void)Coder(coder_config(config.learning, 2));
    check_segments(PaperSegments(layout), Potential(potential_config(config.learning, 1)).num_parameters(),
                   Potential(potential_config(config.learning, 2)).num_parameters());
  }

  [[nodiscard]] int num_robots() const noexcept { return arena_.num_robots(); }

  // Every agent starts alike, whichever robot it belongs to.
  [[nodiscard]] Agent make_agent(embevo::AgentId /*id*/) const {
    Agent agent(ForagingLearner(foraging_coder_.num_features(), traces_),
                MatingLearner(mating_coder_.num_features(), traces_),
                MatingCooldown(config_.task.mating_cooldown_steps));
    agent.shaping = config_.learning.shaping;
    for_each_learner(agent, [&](auto& learner) { learner.set_step_divisor(config_.learning.step_divisor); });
    return agent;
  }

  // A new genotype enters the agent (Algorithm 1 line 3: Theta <- 0): the selector's weights, the potentials'
  // parameters and the metaparameters are views of / values from the genotype (Section 3.5): the genotype must
  // outlive the agent's steps.
  void begin_lifetime(Agent& agent, const embevo::Genotype& genotype, embevo::AgentId /*id*/) const {
    agent.selector.emplace(view(genotype, genes_.w));
    agent.foraging_potential = view(genotype, genes_.v_foraging);
    agent.mating_potential = view(genotype, genes_.v_mating);
    const embevo::LearningRates rates{genotype[static_cast<std::size_t>(genes_.alpha)],
                                      genotype[static_cast<std::size_t>(genes_.gamma)],
                                      genotype[static_cast<std::size_t>(genes_.lambda)]};
    const double tau = genotype[static_cast<std::size_t>(genes_.tau)];
    for_each_learner(agent, [&](auto& learner) {
      learner.set_rates(rates);
      learner.policy().set_tau(tau);
      learner.policy().set_greedy_threshold(config_.learning.greedy_threshold);
      learner.reset_weights();
    });
    agent.cooldown.reset();
    agent.module_switch = embevo::ModuleSwitch{};
    agent.last_world_step = -1;
    agent.mating.set_allowed_actions(embevo::all_actions);
  }

  // Checkpoints (embevo::CheckpointableWorld): the arena's state and the world's clock; an agent's learners,
  // module switch, cooldown and the step's module and action. load_agent first rebuilds the agent's views of its
  // genotype and its rates as begin_lifetime does, then restores the rest.
  void save_state(embevo::StateWriter& out) const {
    arena_.save_state(out);
    out.put(rewards_);
    out.put(world_steps_);
  }
  void load_state(embevo::StateReader& in) {
    arena_.load_state(in);
    in.get_into(rewards_, "SurvivalWorld");
    in.get_into(world_steps_, "SurvivalWorld");
  }
  void save_agent(const Agent& agent, embevo::StateWriter& out) const {
    agent.foraging.save_state(out);
    agent.mating.save_state(out);
    agent.module_switch.save_state(out);
    out.put(agent.cooldown);
    out.put(agent.shaping);
    out.put(agent.module);
    out.put(agent.action);
    out.put(agent.last_world_step);
  }
  void load_agent(Agent& agent, const embevo::Genotype& genotype, embevo::AgentId id, embevo::StateReader& in) const {
    begin_lifetime(agent, genotype, id);
    agent.foraging.load_state(in);
    agent.mating.load_state(in);
    agent.module_switch.load_state(in);
    const auto cooldown = in.get<MatingCooldown>("SurvivalAgent cooldown");
    embevo::expect_saved(cooldown.steps(), agent.cooldown.steps(), "SurvivalAgent cooldown steps");
    agent.cooldown = cooldown;
    in.get_into(agent.shaping, "SurvivalAgent");
    in.get_into(agent.module, "SurvivalAgent");
    in.get_into(agent.action, "SurvivalAgent");
    in.get_into(agent.last_world_step, "SurvivalAgent");
    if (agent.module != foraging_module && agent.module != mating_module) {
      throw embevo::StateError("SurvivalAgent: a module out of range");
    }
  }

  void step(std::span<Slot> slots) {
    decide(slots);
    arena_.move();
    events(slots);
    arena_.sense();
    learn(slots);
    ++world_steps_;
  }

  // --- observation, for tests, rendering and analysis ---
  [[nodiscard]] const Arena& arena() const noexcept { return arena_; }
  [[nodiscard]] Arena& mutable_arena() noexcept { return arena_; }
  [[nodiscard]] std::span<const Pose> poses() const noexcept { return arena_.poses(); }
  [[nodiscard]] std::span<Pose> mutable_poses() noexcept { return arena_.mutable_poses(); }
  [[nodiscard]] const BatteryField& batteries() const noexcept { return arena_.batteries(); }
  [[nodiscard]] BatteryField& mutable_batteries() noexcept { return arena_.mutable_batteries(); }
  [[nodiscard]] bool tail_led_on(int r) const noexcept { return arena_.tail_led_on(r); }
  [[nodiscard]] const Percept& percept(int r) const noexcept { return arena_.percept(r); }
  [[nodiscard]] const SurvivalConfig& config() const noexcept { return config_; }
  [[nodiscard]] const Coder& foraging_coder() const noexcept { return foraging_coder_; }
  [[nodiscard]] const Coder& mating_coder() const noexcept { return mating_coder_; }
  [[nodiscard]] const Potential& foraging_potential() const noexcept { return foraging_potential_; }
  [[nodiscard]] const Potential& mating_potential() const noexcept { return mating_potential_; }
  // Re-senses every robot (after a test moved robots or packs by hand).
  void refresh_senses() noexcept { arena_.refresh_senses(); }

  // Section 3.4's selector input for robot r under an agent with energy E.
  [[nodiscard]] Eigen::Matrix<double, 5, 1> selector_input(int r, double energy, double max_energy) const noexcept {
    return network_input(arena_.percept(r), energy, max_energy, config_.encoder);
  }
  [[nodiscard]] embevo::FeatureState<2> foraging_state_of(int r) const noexcept {
    return foraging_state(arena_.percept(r).battery, arena_.battery_memory(r), config_.encoder);
  }
  [[nodiscard]] embevo::FeatureState<2> mating_state_of(int r) const noexcept {
    const Percept& p = arena_.percept(r);
    return mating_state(p.face, p.tail, arena_.robot_memory(r), config_.encoder);
  }

 private:
  static constexpr std::size_t index(int r) noexcept { return static_cast<std::size_t>(r); }

  // The mating module's actions while an agent cools down under CooldownMating::mating_without_mating_action.
  static constexpr embevo::ActionMask kWithoutMatingAction = ~(embevo::ActionMask{1} << kMatingAction);

  template <class F>
  static void for_each_learner(Agent& agent, F&& f) {
    f(agent.foraging);
    f(agent.mating);
  }

  [[nodiscard]] CommandArc arc(const WheelPair& wheels) const noexcept {
    return arena_.arc(WheelCommand{wheels[0], wheels[1]});
  }

  static Coder::Config coder_config(const LearningConfig& l, int selectors) {
    Coder::Config c;
    c.tiles = {l.angle_tiles, l.distance_tiles};
    c.selectors = selectors;
    c.specials = 3;  // the three not-visible states (Section 3.3)
    c.offsets = l.tiling_offsets;
    c.special_tiles = l.special_tiles;
    return c;
  }

  static Potential::Config potential_config(const LearningConfig& l, int selectors) {
    Potential::Config c;
    c.centres = {l.angle_centres, l.distance_centres};
    c.sigma = l.rbf_sigma;
    c.selectors = selectors;
    c.specials = 3;
    return c;
  }

  static void check_segments(const PaperSegments& genes, int foraging_parameters, int mating_parameters) {
    check_segment(genes.w, kSelectorInputs, "w");
    check_segment(genes.v_foraging, foraging_parameters, "v_foraging");
    check_segment(genes.v_mating, mating_parameters, "v_mating");
  }

  static void check_segment(const embevo::Segment& s, int expected, const char* name) {
    if (s.size != expected) {
      throw std::invalid_argument(std::string("genotype segment ") + name + ": has " + std::to_string(s.size) +
                                  " genes, the survival task needs " + std::to_string(expected));
    }
  }

  static std::span<const double> view(const embevo::Genotype& g, const embevo::Segment& s) noexcept {
    return {g.data() + s.offset, static_cast<std::size_t>(s.size)};
  }

  // The module's current state, its active tiles and its potential (0 without shaping).
  template <class Learner>
  struct ModuleInput {
    typename Learner::Features features;
    double phi = 0.0;
  };

  [[nodiscard]] ModuleInput<ForagingLearner> foraging_input(int r, const Agent& agent) const noexcept {
    const auto s = foraging_state_of(r);
    return {foraging_coder_.active(s), agent.shaping ? foraging_potential_.value(s, agent.foraging_potential) : 0.0};
  }
  [[nodiscard]] ModuleInput<MatingLearner> mating_input(int r, const Agent& agent) const noexcept {
    const auto s = mating_state_of(r);
    return {mating_coder_.active(s), agent.shaping ? mating_potential_.value(s, agent.mating_potential) : 0.0};
  }

  // Step 1: Algorithm 2 lines 2-8 and Algorithm 3 lines 2-13 for every controlled robot; the arena gets each
  // robot's action, magnet, initiative and receptiveness.
  void decide(std::span<Slot> slots) noexcept {
    for (int r = 0; r < num_robots(); ++r) {
      Slot& slot = slots[index(r)];
      if (slot.agent == nullptr) continue;  // idle: stands still, answers nobody (the arena's default)
      Agent& agent = *slot.agent;
      const TaskConfig& task = config_.task;
      if (slot.first_step) {
        agent.module_switch.begin_time_sharing();
        if (!task.cooldown_carries_over) agent.cooldown.reset();
        // The world's clock: the cooldown ran on while other agents controlled the robot.
        if (task.cooldown_clock == CooldownClock::world && agent.last_world_step >= 0) {
          agent.cooldown.advance(static_cast<int>(std::min<std::int64_t>(
              world_steps_ - agent.last_world_step - 1, std::numeric_limits<int>::max())));
        }
      }
      int m = agent.selector->select(selector_input(r, slot.energy, slot.max_energy));
      // Section 3.3: during the cooldown an agent cannot execute its mating behaviour: by default the mating
      // module (it forages instead), or only the mating action (CooldownMating).
      const bool cooling = agent.cooldown.active();
      const bool masked = task.cooldown_mating == CooldownMating::mating_without_mating_action;
      if (m == mating_module && cooling && !masked) m = foraging_module;
      const bool reinitialize = agent.module_switch.select(m);
      embevo::Rng& rng = arena_.robot_rng(r);
      agent.module = m;
      const bool receptive = !cooling || task.cooldown_answers;
      // The module's state is needed only when it (re)starts (Algorithm 3 lines 2-7); otherwise the learner
      // continues from the s' it stored at the end of the previous step.
      if (m == foraging_module) {
        if (reinitialize) {
          const auto in = foraging_input(r, agent);
          agent.action = agent.foraging.restart(in.features, in.phi, rng);
        } else {
          agent.action = agent.foraging.continue_step();
        }
        // Section 3.3: the magnet is on whenever the foraging module runs
        arena_.command(r, foraging_arcs_[static_cast<std::size_t>(agent.action)], true, false, receptive);
      } else {
        if (masked) agent.mating.set_allowed_actions(cooling ? kWithoutMatingAction : embevo::all_actions);
        if (reinitialize) {
          const auto in = mating_input(r, agent);
          agent.action = agent.mating.restart(in.features, in.phi, rng);
        } else {
          agent.action = agent.mating.continue_step();
        }
        arena_.command(r, mating_arcs_[static_cast<std::size_t>(agent.action)], false, agent.action == kMatingAction,
                       receptive);
      }
    }
  }

  // Step 3 (after the move): captures, then matings; rewards, energy changes, cooldowns, LEDs.
  void events(std::span<Slot> slots) {
    arena_.resolve_events();
    const TaskConfig& task = config_.task;
    for (int r = 0; r < num_robots(); ++r) {
      const std::size_t i = index(r);
      Slot& slot = slots[i];
      if (slot.agent == nullptr) {
        arena_.set_tail_led(r, false);  // an idle robot shows no tail LED: it cannot mate (docs/MODEL.md)
        continue;
      }
      Agent& agent = *slot.agent;
      const int captured = arena_.captured(r);
      const int partner = arena_.partner(r);
      const bool mated = partner >= 0;
      agent.cooldown.tick();
      if (captured > 0) agent.cooldown.on_battery_captured();
      if (mated) agent.cooldown.start();
      rewards_[i] = task.battery_reward * captured + (mated ? task.mating_reward : 0.0);
      slot.outcome.reward = rewards_[i];
      slot.outcome.energy_delta = -task.energy_per_step + task.battery_energy * captured;
      slot.outcome.task_events = captured;
      slot.outcome.mating_partner = partner;
      agent.last_world_step = world_steps_;
      arena_.set_tail_led(r, !agent.cooldown.active());
    }
  }

  // Step 5: Algorithm 3 lines 14-23 with the reward and the next state of the module that acted.
  void learn(std::span<Slot> slots) noexcept {
    for (int r = 0; r < num_robots(); ++r) {
      const std::size_t i = index(r);
      if (slots[i].agent == nullptr) continue;
      Agent& agent = *slots[i].agent;
      embevo::Rng& rng = arena_.robot_rng(r);
      if (agent.module == foraging_module) {
        const auto in = foraging_input(r, agent);
        agent.foraging.end_step(rewards_[i], in.features, in.phi, rng);
      } else {
        const auto in = mating_input(r, agent);
        // Line 19 chooses the next step's action: without the mating action if the agent is cooling down then.
        if (config_.task.cooldown_mating == CooldownMating::mating_without_mating_action) {
          agent.mating.set_allowed_actions(agent.cooldown.active() ? kWithoutMatingAction : embevo::all_actions);
        }
        agent.mating.end_step(rewards_[i], in.features, in.phi, rng);
      }
    }
  }

  SurvivalConfig config_;
  Arena arena_;
  Coder foraging_coder_;
  Coder mating_coder_;
  Potential foraging_potential_;
  Potential mating_potential_;
  embevo::TraceKind traces_;
  PaperSegments genes_;
  std::array<double, kMaxRobots> rewards_{};
  std::int64_t world_steps_ = 0;  // completed step() calls (the cooldown's world clock)
  std::array<CommandArc, kForagingActions> foraging_arcs_{};
  std::array<CommandArc, kMatingActions> mating_arcs_{};
};

static_assert(embevo::EmbodiedWorld<SurvivalWorld> && embevo::CheckpointableWorld<SurvivalWorld>);
static_assert(std::tuple_size_v<decltype(TaskConfig::foraging_actions)> == kForagingActions &&
              std::tuple_size_v<decltype(TaskConfig::mating_actions)> == kMatingActions);

}  // namespace survival
