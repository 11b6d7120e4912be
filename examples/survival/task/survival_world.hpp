// The survival task's world (Sections 3.1-3.4): N_sub Cyber Rodents and the battery packs in a walled arena.
// It implements embevo::EmbodiedWorld, so the library's scheduler (Algorithm 1) runs it without knowing what an
// arena is. One step() advances every robot by 240 ms under the agent that controls it:
//
//   1. decide  — each controlled robot: selector input x (Section 3.4), module m (Algorithm 2 lines 2-7),
//                the module's state, tiles and potential, and Algorithm 3 lines 2-13 give the action;
//   2. move    — all robots together, in a fresh random order for the contested space (motion.hpp);
//   3. events  — battery captures (magnet on while foraging), then matings judged on the poses before and
//                after the move (mating.hpp); rewards, energy changes, cooldowns and tail LEDs;
//   4. sense   — every robot's camera (with noise) and its not-visible memories;
//   5. learn   — each agent's learner finishes Algorithm 3 (lines 14-23) with the reward and the new state.
//
// No robot is favoured: the movement and capture orders are fresh random permutations every step, and mating
// initiators are processed in random order. Each robot has its own random stream (sensor noise and action
// selection of its agents); the world has one more for the orders and the battery relocation.
#pragma once

#include "survival/arena/batteries.hpp"
#include "survival/arena/geometry.hpp"
#include "survival/arena/kinematics.hpp"
#include "survival/arena/mating.hpp"
#include "survival/arena/motion.hpp"
#include "survival/arena/perception.hpp"
#include "survival/arena/vision.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/task/survival_agent.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/world.hpp>
#include <embevo/features/rbf_potential.hpp>
#include <embevo/features/tile_coder.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <stdexcept>

namespace survival {

namespace detail {

inline embevo::TraceKind trace_kind(const std::string& name) {
  if (name == "replacing_with_clearing") return embevo::TraceKind::replacing_with_clearing;
  if (name == "replacing") return embevo::TraceKind::replacing;
  if (name == "accumulating") return embevo::TraceKind::accumulating;
  throw std::invalid_argument("learning.traces: unknown trace kind \"" + name + "\"");
}

inline embevo::TilingOffsets tiling_offsets(const std::string& name) {
  if (name == "uniform") return embevo::TilingOffsets::uniform;
  if (name == "asymmetric") return embevo::TilingOffsets::asymmetric;
  throw std::invalid_argument("learning.tiling_offsets: unknown offsets \"" + name + "\"");
}

}  // namespace detail

class SurvivalWorld {
 public:
  using Agent = SurvivalAgent;
  using Slot = embevo::RobotSlot<Agent>;
  using Coder = embevo::TileCoder<2, kTilings>;
  using Potential = embevo::RbfPotential<2>;

  SurvivalWorld(const SurvivalConfig& config, const embevo::GenotypeLayout& layout, std::uint64_t seed)
      : config_(config),
        foraging_coder_(coder_config(config.learning, 1)),
        mating_coder_(coder_config(config.learning, 2)),
        foraging_potential_(potential_config(config.learning, 1)),
        mating_potential_(potential_config(config.learning, 2)),
        vision_(config.vision),
        traces_(detail::trace_kind(config.learning.traces)),
        w_(layout.segment(embevo::paper_segment::w)),
        v_foraging_(layout.segment(embevo::paper_segment::v_foraging)),
        v_mating_(layout.segment(embevo::paper_segment::v_mating)),
        alpha_(layout.segment(embevo::paper_segment::alpha).offset),
        gamma_(layout.segment(embevo::paper_segment::gamma).offset),
        lambda_(layout.segment(embevo::paper_segment::lambda).offset),
        tau_(layout.segment(embevo::paper_segment::tau).offset),
        num_robots_(config.robots),
        world_rng_(embevo::derive_seed(seed, static_cast<std::uint64_t>(kMaxRobots))) {
    validate(config_.arena, config_.robot);
    survival::validate(config_.vision);
    survival::validate(config_.encoder);
    survival::validate(config_.infrared);
    if (num_robots_ < 1 || num_robots_ > static_cast<int>(kMaxRobots)) {
      throw std::invalid_argument("robots: expected 1.." + std::to_string(kMaxRobots));
    }
    check_segment(w_, kSelectorInputs, "w");
    check_segment(v_foraging_, foraging_potential_.num_parameters(), "v_foraging");
    check_segment(v_mating_, mating_potential_.num_parameters(), "v_mating");
    for (int r = 0; r < num_robots_; ++r) {
      robot_rng_[index(r)] = embevo::Rng(embevo::derive_seed(seed, static_cast<std::uint64_t>(r)));
    }
    const auto arc = [&](const auto& wheels) {
      return CommandArc(WheelCommand{wheels[0], wheels[1]}, config_.robot.wheel_base, config_.arena.step_seconds);
    };
    for (std::size_t a = 0; a < foraging_arcs_.size(); ++a) foraging_arcs_[a] = arc(config_.task.foraging_actions[a]);
    for (std::size_t a = 0; a < mating_arcs_.size(); ++a) mating_arcs_[a] = arc(config_.task.mating_actions[a]);
    idle_arc_ = CommandArc(WheelCommand{}, config_.robot.wheel_base, config_.arena.step_seconds);
    direction_bits_.fill(~std::uint64_t{0});  // a NaN's bits, which no heading has: nothing computed yet
    partner_.fill(-1);  // no mating before the first step
    for (int r = 0; r < num_robots_; ++r) {
      poses_[index(r)] = random_free_pose(std::span<const Pose>(poses_.data(), index(r)), config_.robot,
                                          config_.arena, world_rng_);
      led_on_[index(r)] = 1;
    }
    batteries_ = BatteryField(config_.batteries);
    batteries_.place_all(poses(), config_.robot, config_.arena, world_rng_);
    refresh_directions();
    sense_all();
  }

  [[nodiscard]] int num_robots() const noexcept { return num_robots_; }

  [[nodiscard]] Agent make_agent() const {
    Agent agent(ForagingLearner(foraging_coder_.num_features(), traces_),
                MatingLearner(mating_coder_.num_features(), traces_), MatingCooldown(config_.task.mating_cooldown_steps));
    agent.shaping = config_.learning.shaping;
    return agent;
  }

  // A new genotype enters the agent (Algorithm 1 line 3: Theta <- 0): the selector's weights, the potentials'
  // parameters and the metaparameters are views of / values from the genotype (Section 3.5).
  void begin_lifetime(Agent& agent, const embevo::Genotype& genotype) const {
    agent.selector.emplace(view(genotype, w_));
    agent.foraging_potential = view(genotype, v_foraging_);
    agent.mating_potential = view(genotype, v_mating_);
    const embevo::LearningRates rates{genotype[static_cast<std::size_t>(alpha_)],
                                      genotype[static_cast<std::size_t>(gamma_)],
                                      genotype[static_cast<std::size_t>(lambda_)]};
    const double tau = genotype[static_cast<std::size_t>(tau_)];
    for_each_learner(agent, [&](auto& learner) {
      learner.set_rates(rates);
      learner.policy().set_tau(tau);
      learner.policy().set_greedy_threshold(config_.learning.greedy_threshold);
      learner.reset_weights();
    });
    agent.cooldown.reset();
    agent.module_switch = embevo::ModuleSwitch{};
  }

  void step(std::span<Slot> slots) {
    decide(slots);
    move();
    events(slots);
    sense_all();
    learn(slots);
  }

  // --- observation, for tests, rendering and analysis ---
  [[nodiscard]] std::span<const Pose> poses() const noexcept { return {poses_.data(), index(num_robots_)}; }
  [[nodiscard]] std::span<Pose> mutable_poses() noexcept { return {poses_.data(), index(num_robots_)}; }
  [[nodiscard]] const BatteryField& batteries() const noexcept { return batteries_; }
  [[nodiscard]] BatteryField& mutable_batteries() noexcept { return batteries_; }
  [[nodiscard]] bool tail_led_on(int r) const noexcept { return led_on_[index(r)] != 0; }
  [[nodiscard]] const Percept& percept(int r) const noexcept { return percepts_[index(r)]; }
  [[nodiscard]] const SurvivalConfig& config() const noexcept { return config_; }
  [[nodiscard]] const Coder& foraging_coder() const noexcept { return foraging_coder_; }
  [[nodiscard]] const Coder& mating_coder() const noexcept { return mating_coder_; }
  [[nodiscard]] const Potential& foraging_potential() const noexcept { return foraging_potential_; }
  [[nodiscard]] const Potential& mating_potential() const noexcept { return mating_potential_; }
  // The last step's commands and events of robot r (what a replay records; before the first step: none).
  // Magnet on: the foraging module ran (Section 3.3).
  [[nodiscard]] bool magnet_on(int r) const noexcept { return magnet_on_[index(r)] != 0; }
  // The agent executed the mating action (0, 0): it sent a mating invitation over infrared (Section 3.3).
  [[nodiscard]] bool initiated_mating(int r) const noexcept { return initiates_[index(r)] != 0; }
  // Battery packs captured (0 or 1).
  [[nodiscard]] int captures(int r) const noexcept { return captures_[index(r)]; }
  // The robot it exchanged genotypes with (a successful mating), or -1.
  [[nodiscard]] int mating_partner(int r) const noexcept { return partner_[index(r)]; }
  // Re-senses every robot (after a test moved robots or packs by hand).
  void refresh_senses() noexcept {
    refresh_directions();
    sense_all();
  }

  // Section 3.4's selector input for robot r under an agent with energy E.
  [[nodiscard]] Eigen::Matrix<double, 5, 1> selector_input(int r, double energy, double max_energy) const noexcept {
    return network_input(percepts_[index(r)], energy, max_energy, config_.encoder);
  }
  [[nodiscard]] embevo::FeatureState<2> foraging_state_of(int r) const noexcept {
    return foraging_state(percepts_[index(r)].battery, battery_memory_[index(r)], config_.encoder);
  }
  [[nodiscard]] embevo::FeatureState<2> mating_state_of(int r) const noexcept {
    const Percept& p = percepts_[index(r)];
    return mating_state(p.face, p.tail, robot_memory_[index(r)], config_.encoder);
  }

 private:
  static constexpr std::size_t index(int r) noexcept { return static_cast<std::size_t>(r); }

  template <class F>
  static void for_each_learner(Agent& agent, F&& f) {
    f(agent.foraging);
    f(agent.mating);
  }

  static Coder::Config coder_config(const LearningConfig& l, int selectors) {
    Coder::Config c;
    c.tiles = {l.angle_tiles, l.distance_tiles};
    c.selectors = selectors;
    c.specials = 3;  // the three not-visible states (Section 3.3)
    c.offsets = detail::tiling_offsets(l.tiling_offsets);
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

  // Step 1: Algorithm 2 lines 2-8 and Algorithm 3 lines 2-13 for every controlled robot.
  void decide(std::span<Slot> slots) noexcept {
    for (int r = 0; r < num_robots_; ++r) {
      const std::size_t i = index(r);
      Slot& slot = slots[i];
      initiates_[i] = 0;
      magnet_on_[i] = 0;
      receptive_[i] = 0;
      arcs_[i] = &idle_arc_;
      if (slot.agent == nullptr) continue;  // idle: stands still, answers nobody
      Agent& agent = *slot.agent;
      if (slot.first_step) agent.module_switch.begin_time_sharing();
      int m = agent.selector->select(selector_input(r, slot.energy, slot.max_energy));
      // Section 3.3: during the cooldown an agent cannot execute its mating behaviour.
      if (m == mating_module && agent.cooldown.active()) m = foraging_module;
      const bool reinitialize = agent.module_switch.select(m);
      embevo::Rng& rng = robot_rng_[i];
      agent.module = m;
      // The module's state is needed only when it (re)starts (Algorithm 3 lines 2-7); otherwise the learner
      // continues from the s' it stored at the end of the previous step.
      if (m == foraging_module) {
        const auto in = reinitialize ? foraging_input(r, agent) : ModuleInput<ForagingLearner>{};
        agent.action = agent.foraging.begin_step(reinitialize, in.features, in.phi, rng);
        arcs_[i] = &foraging_arcs_[static_cast<std::size_t>(agent.action)];
        magnet_on_[i] = 1;  // Section 3.3: the magnet is on whenever the foraging module runs
      } else {
        const auto in = reinitialize ? mating_input(r, agent) : ModuleInput<MatingLearner>{};
        agent.action = agent.mating.begin_step(reinitialize, in.features, in.phi, rng);
        arcs_[i] = &mating_arcs_[static_cast<std::size_t>(agent.action)];
        initiates_[i] = agent.action == kMatingAction ? 1 : 0;
      }
      receptive_[i] = agent.cooldown.active() ? 0 : 1;
    }
  }

  // Step 2: all robots move (as move_robots does); the order decides who gets contested space and is fresh
  // every step.
  void move() noexcept {
    refresh_directions();
    before_ = poses_;
    before_directions_ = directions_;
    fresh_order();
    for (const int r : order()) {
      const std::size_t i = index(r);
      (void)move_robot(mutable_poses(), i, *arcs_[i], directions_[i], config_.robot, config_.arena);
    }
    refresh_directions();
  }

  // Every robot's heading unit vector (cos, sin), recomputed only where the heading changed (a straight step
  // keeps it), so that one step computes one sine and cosine per robot that turned; the move, the captures, the
  // matings and the camera share it. The heading is compared bit for bit, so a pose set by hand is never stale.
  void refresh_directions() noexcept {
    for (std::size_t i = 0; i < index(num_robots_); ++i) {
      const auto bits = std::bit_cast<std::uint64_t>(poses_[i].heading);
      if (bits != direction_bits_[i]) {
        directions_[i] = poses_[i].heading_direction();
        direction_bits_[i] = bits;
      }
    }
  }

  // Step 3: captures, then matings; rewards, energy changes, cooldowns, LEDs.
  void events(std::span<Slot> slots) {
    const std::size_t n = index(num_robots_);
    fresh_order();
    batteries_.capture(poses(), std::span<const Vec2>(directions_.data(), n),
                       std::span<const std::uint8_t>(magnet_on_.data(), n),
                       std::span<int>(captures_.data(), n), order(), config_.robot, config_.arena, world_rng_);
    resolve_matings(std::span<const Pose>(before_.data(), n), poses(),
                    std::span<const Vec2>(before_directions_.data(), n), std::span<const Vec2>(directions_.data(), n),
                    std::span<const std::uint8_t>(initiates_.data(), n),
                    std::span<const std::uint8_t>(receptive_.data(), n), std::span<int>(partner_.data(), n),
                    config_.robot, config_.infrared, world_rng_);
    const TaskConfig& task = config_.task;
    for (int r = 0; r < num_robots_; ++r) {
      const std::size_t i = index(r);
      Slot& slot = slots[i];
      if (slot.agent == nullptr) {
        led_on_[i] = 0;  // an idle robot shows no tail LED: it cannot mate (docs/MODEL.md)
        continue;
      }
      Agent& agent = *slot.agent;
      const int captured = captures_[i];
      const bool mated = partner_[i] >= 0;
      agent.cooldown.tick();
      if (captured > 0) agent.cooldown.on_battery_captured();
      if (mated) agent.cooldown.start();
      rewards_[i] = task.battery_reward * captured + (mated ? task.mating_reward : 0.0);
      slot.outcome.reward = rewards_[i];
      slot.outcome.energy_delta = -task.energy_per_step + task.battery_energy * captured;
      slot.outcome.task_events = captured;
      slot.outcome.mating_partner = partner_[i];
      led_on_[i] = agent.cooldown.active() ? 0 : 1;
    }
  }

  // Step 4: every robot's camera and its not-visible memories. Each robot's body points (camera, face, tail
  // LED) are computed once per step and shared by all observers. The heading vectors must be current
  // (refresh_directions: move() ends with it).
  void sense_all() noexcept {
    const std::size_t n = index(num_robots_);
    for (std::size_t i = 0; i < n; ++i) bodies_[i] = body_points(poses_[i], directions_[i], config_.robot);
    for (std::size_t i = 0; i < n; ++i) {
      percepts_[i] = vision_.perceive(static_cast<int>(i), std::span<const BodyPoints>(bodies_.data(), n),
                                      std::span<const std::uint8_t>(led_on_.data(), n), batteries_.positions(),
                                      config_.robot, robot_rng_[i]);
      battery_memory_[i].update(percepts_[i].battery);
      robot_memory_[i].update(mating_target(percepts_[i].face, percepts_[i].tail));
    }
  }

  // Step 5: Algorithm 3 lines 14-23 with the reward and the next state of the module that acted.
  void learn(std::span<Slot> slots) noexcept {
    for (int r = 0; r < num_robots_; ++r) {
      const std::size_t i = index(r);
      if (slots[i].agent == nullptr) continue;
      Agent& agent = *slots[i].agent;
      if (agent.module == foraging_module) {
        const auto in = foraging_input(r, agent);
        agent.foraging.end_step(rewards_[i], in.features, in.phi, robot_rng_[i]);
      } else {
        const auto in = mating_input(r, agent);
        agent.mating.end_step(rewards_[i], in.features, in.phi, robot_rng_[i]);
      }
    }
  }

  void fresh_order() noexcept {
    for (int r = 0; r < num_robots_; ++r) order_[index(r)] = r;
    embevo::shuffle(order_.begin(), order_.begin() + num_robots_, world_rng_);
  }
  [[nodiscard]] std::span<const int> order() const noexcept { return {order_.data(), index(num_robots_)}; }

  SurvivalConfig config_;
  Coder foraging_coder_;
  Coder mating_coder_;
  Potential foraging_potential_;
  Potential mating_potential_;
  Vision vision_;
  embevo::TraceKind traces_;
  embevo::Segment w_;
  embevo::Segment v_foraging_;
  embevo::Segment v_mating_;
  int alpha_;
  int gamma_;
  int lambda_;
  int tau_;
  int num_robots_;
  embevo::Rng world_rng_;
  std::array<embevo::Rng, kMaxRobots> robot_rng_;
  std::array<Pose, kMaxRobots> poses_{};
  std::array<Pose, kMaxRobots> before_{};
  BatteryField batteries_;
  std::array<BodyPoints, kMaxRobots> bodies_{};
  std::array<Percept, kMaxRobots> percepts_{};
  std::array<TargetMemory, kMaxRobots> battery_memory_;
  std::array<TargetMemory, kMaxRobots> robot_memory_;
  std::array<std::uint8_t, kMaxRobots> led_on_{};
  std::array<std::uint8_t, kMaxRobots> initiates_{};
  std::array<std::uint8_t, kMaxRobots> receptive_{};
  std::array<std::uint8_t, kMaxRobots> magnet_on_{};
  std::array<int, kMaxRobots> captures_{};
  std::array<int, kMaxRobots> partner_{};
  std::array<int, kMaxRobots> order_{};
  std::array<double, kMaxRobots> rewards_{};
  std::array<const CommandArc*, kMaxRobots> arcs_{};  // this step's action of each robot
  std::array<CommandArc, kForagingActions> foraging_arcs_{};
  std::array<CommandArc, kMatingActions> mating_arcs_{};
  CommandArc idle_arc_{};
  std::array<Vec2, kMaxRobots> directions_{};             // (cos, sin) of each robot's heading ...
  std::array<std::uint64_t, kMaxRobots> direction_bits_{};  // ... of the heading with these bits
  std::array<Vec2, kMaxRobots> before_directions_{};
};

static_assert(embevo::EmbodiedWorld<SurvivalWorld>);
static_assert(std::tuple_size_v<decltype(TaskConfig::foraging_actions)> == kForagingActions &&
              std::tuple_size_v<decltype(TaskConfig::mating_actions)> == kMatingActions);

}  // namespace survival
