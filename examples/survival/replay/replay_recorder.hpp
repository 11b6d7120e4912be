// Records frames of a survival world into a replay (replay_format.hpp): after each recorded world step, every
// robot's pose, its controller (which lifetime, round and time-sharing, energy, module, action, death,
// reproductive mating), its tail LED, magnet and mating invitation, its captures and mating partner, what its
// camera reports, the state s' of the module that ran with its potential Phi(s') (Eq. 9), and the battery packs.
// It reads the world (and its arena) only through their public const accessors; who controlled which robot comes from
// the run loop (ReplayController), since only the scheduler (Algorithm 1) or a test lifetime's loop knows it.
//
// Every lifetime seen gets its metaparameters, selector weights and its two potentials on a grid of states
// (kPotentialAnglePoints x kPotentialDistancePoints, per selector, plus the special states), evaluated here by
// the world's own RbfPotential, so that the viewer draws Phi without a second implementation of Eq. 9-10.
//
// With a capacity, only the last `capacity` frames are kept (a ring), and so are only the lifetimes they show.
// Recording allocates; a run that records nothing never constructs a recorder.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/replay/replay_format.hpp"
#include "survival/task/survival_agent.hpp"
#include "survival/arena/arena.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/features/feature_state.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace survival {

// Who controlled a robot during one recorded step, and what became of that agent in the step.
struct ReplayController {
  const SurvivalAgent* agent = nullptr;        // nullptr: the robot stood idle
  const embevo::Genotype* genotype = nullptr;  // the agent's genotype
  int index = -1;                              // its index in the robot's subpopulation
  int generation = 1;                          // 1-based, as in generations.csv
  int round = 0;                               // time-sharing round i, 1..N_ts
  int time_sharing = 0;                        // the robot's K-th time-sharing of the generation, 1-based
  double energy = 0.0;                         // after the step (NaN: not known)
  bool died = false;                           // E fell below 0 in this step (Algorithm 1 line 16)
  bool reproductive = false;                   // a mating for which ReprodCond() held (line 13)
};

class ReplayRecorder {
 public:
  // capacity: keep only the last `capacity` frames; 0 keeps all. Throws ReplayError when the layout lacks a
  // segment the replay shows.
  ReplayRecorder(const SurvivalConfig& config, const embevo::GenotypeLayout& layout, std::size_t capacity = 0)
      : robots_(config.robots),
        batteries_(config.batteries.count),
        capacity_(capacity),
        genes_(segments(layout)) {}

  // Appends the frame after world step `step` (the run's 0-based step count); controllers[r] says who
  // controlled robot r during it. Call after the step, before anything changes the world. Throws ReplayError
  // when the world does not match the configuration or a step does not fit the format.
  void record(std::int64_t step, const SurvivalWorld& world, std::span<const ReplayController> controllers) {
    if (world.num_robots() != robots_ || world.batteries().count() != batteries_ ||
        controllers.size() != static_cast<std::size_t>(robots_)) {
      throw ReplayError("replay: the world does not match the recorder's robots and battery packs");
    }
    if (step < 0 || step > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
      throw ReplayError("replay: step " + std::to_string(step) + " does not fit the format's 32 bits");
    }
    if (!foraging_potential_) {
      check_potentials(world);
      foraging_potential_.emplace(world.foraging_potential());
      mating_potential_.emplace(world.mating_potential());
    }
    const std::size_t slot = next_slot();
    const std::uint64_t seq = recorded_++;
    steps_[slot] = static_cast<std::uint32_t>(step);
    for (int b = 0; b < batteries_; ++b) {
      const Vec2 p = world.batteries().position(b);
      packs_[slot * pack_stride() + 2 * static_cast<std::size_t>(b)] = static_cast<float>(p.x);
      packs_[slot * pack_stride() + 2 * static_cast<std::size_t>(b) + 1] = static_cast<float>(p.y);
    }
    for (int r = 0; r < robots_; ++r) {
      robot_frames_[slot * static_cast<std::size_t>(robots_) + static_cast<std::size_t>(r)] =
          robot_frame(world, r, controllers[static_cast<std::size_t>(r)], slot, seq);
    }
  }

  // Frames held (at most the capacity).
  [[nodiscard]] std::size_t frames() const noexcept { return held_; }
  // Frames recorded in all (the ones a capacity dropped included).
  [[nodiscard]] std::uint64_t recorded() const noexcept { return recorded_; }

  // The replay of the frames held, oldest first, with the lifetimes they show in the order they first appear.
  // `info` goes into the header as it is (program, source run, stretch, config).
  [[nodiscard]] ReplayData finish(nlohmann::ordered_json info = nlohmann::ordered_json::object()) const {
    ReplayData d;
    d.robots = robots_;
    d.batteries = batteries_;
    d.info = std::move(info);
    std::map<std::uint64_t, std::uint32_t> dense;  // lifetime id -> index in d.lifetimes
    const std::size_t first = head_;  // the oldest slot (0 until a capacity is reached)
    for (std::size_t k = 0; k < held_; ++k) {
      const std::size_t slot = (first + k) % steps_.size();
      d.steps.push_back(steps_[slot]);
      for (std::size_t b = 0; b < pack_stride(); ++b) d.packs.push_back(packs_[slot * pack_stride() + b]);
      for (int r = 0; r < robots_; ++r) {
        ReplayRobot x = robot_frames_[slot * static_cast<std::size_t>(robots_) + static_cast<std::size_t>(r)];
        if (x.lifetime != kIdleLifetime) {
          const std::uint64_t id = ids_[slot * static_cast<std::size_t>(robots_) + static_cast<std::size_t>(r)];
          auto [it, added] = dense.try_emplace(id, static_cast<std::uint32_t>(d.lifetimes.size()));
          if (added) d.lifetimes.push_back(lifetime_record(lifetimes_.at(id)));
          x.lifetime = it->second;
        }
        d.robot_frames.push_back(x);
      }
    }
    return d;
  }

 private:
  struct Lifetime {
    int robot = 0;
    int agent = 0;
    int generation = 0;
    embevo::Genotype genotype;
    std::uint64_t last_seq = 0;  // the last frame that shows it
  };
  using LifetimeKey = std::tuple<int, int, int>;  // robot, agent, generation
  struct Current {
    LifetimeKey key{};
    std::uint64_t id = 0;
    Lifetime* lifetime = nullptr;  // a node of lifetimes_ (stable in a std::map)
  };

  static PaperSegments segments(const embevo::GenotypeLayout& layout) {
    try {
      return PaperSegments(layout);
    } catch (const std::invalid_argument& e) {
      throw ReplayError(std::string("replay: ") + e.what());
    }
  }

  static void check_potentials(const SurvivalWorld& world) {
    const auto& f = world.foraging_potential().config();
    const auto& m = world.mating_potential().config();
    if (f.specials != kPotentialSpecials || m.specials != kPotentialSpecials || f.selectors != 1 || m.selectors != 2) {
      throw ReplayError("replay: the format expects a foraging potential of 1 grid and a mating potential of 2, each "
                        "with 3 special states");
    }
  }

  [[nodiscard]] std::size_t pack_stride() const noexcept { return 2 * static_cast<std::size_t>(batteries_); }

  // The slot the next frame goes to: appended while there is no capacity or room, else the oldest one.
  std::size_t next_slot() {
    if (capacity_ == 0 || steps_.size() < capacity_) {
      steps_.emplace_back();
      packs_.resize(packs_.size() + pack_stride());
      robot_frames_.resize(robot_frames_.size() + static_cast<std::size_t>(robots_));
      ids_.resize(ids_.size() + static_cast<std::size_t>(robots_));
      ++held_;
      return steps_.size() - 1;
    }
    const std::size_t slot = head_;
    head_ = (head_ + 1) % capacity_;
    if (++dropped_since_prune_ >= capacity_) prune();
    return slot;
  }

  // Forgets the lifetimes no held frame shows (only a capacity drops frames).
  void prune() {
    dropped_since_prune_ = 0;
    const std::uint64_t oldest = recorded_ - held_;  // the sequence number of the oldest frame still held
    for (auto it = lifetimes_.begin(); it != lifetimes_.end();) {
      if (it->second.last_seq < oldest) {
        keys_.erase(LifetimeKey{it->second.robot, it->second.agent, it->second.generation});
        it = lifetimes_.erase(it);
      } else {
        ++it;
      }
    }
  }

  // The id of the lifetime controlling `robot`: looked up only when it changes (a robot keeps its agent for a
  // whole time-sharing), the last frame showing it updated every step.
  std::uint64_t lifetime_id(const ReplayController& c, int robot, std::uint64_t seq) {
    const LifetimeKey key{robot, c.index, c.generation};
    Current& cur = current_[static_cast<std::size_t>(robot)];
    if (cur.lifetime == nullptr || cur.key != key) {
      auto it = keys_.find(key);
      if (it == keys_.end()) {
        const std::uint64_t id = next_id_++;
        it = keys_.emplace(key, id).first;
        lifetimes_.emplace(id, Lifetime{robot, c.index, c.generation, *c.genotype, seq});
      }
      cur = Current{key, it->second, &lifetimes_.at(it->second)};
    }
    cur.lifetime->last_seq = seq;  // the current lifetimes are never pruned: they show in the newest frame
    return cur.id;
  }

  ReplayRobot robot_frame(const SurvivalWorld& world, int r, const ReplayController& c, std::size_t slot,
                          std::uint64_t seq) {
    const std::size_t i = static_cast<std::size_t>(r);
    const Arena& arena = world.arena();
    ReplayRobot x;
    const Pose& pose = world.poses()[i];
    x.x = static_cast<float>(pose.position.x);
    x.y = static_cast<float>(pose.position.y);
    x.heading = static_cast<float>(pose.heading);
    if (world.tail_led_on(r)) x.flags |= replay_flag::tail_led;
    const Percept& seen = world.percept(r);
    const auto sighting = [&](const Sighting& s, std::uint8_t bit, std::array<float, 2>& out) {
      if (!s.visible) return;
      x.sightings |= bit;
      out = {static_cast<float>(s.angle), static_cast<float>(s.distance)};
    };
    sighting(seen.battery, replay_sighting::battery, x.battery);
    sighting(seen.tail, replay_sighting::tail_led, x.tail);
    sighting(seen.face, replay_sighting::face, x.face);
    std::uint64_t id = 0;
    if (c.agent != nullptr) {
      if (c.genotype == nullptr) throw ReplayError("replay: a controlled robot without a genotype");
      id = lifetime_id(c, r, seq);
      x.lifetime = 0;  // any index but kIdleLifetime: finish() replaces it
      x.flags |= replay_flag::controlled;
      x.energy = static_cast<float>(c.energy);
      x.round = static_cast<std::uint8_t>(std::min(c.round, 255));
      x.time_sharing = static_cast<std::uint16_t>(std::min(c.time_sharing, 65535));
      x.action = static_cast<std::uint8_t>(c.agent->action);
      if (arena.magnet_was_on(r)) x.flags |= replay_flag::magnet;
      if (arena.initiated(r)) x.flags |= replay_flag::invitation;
      if (arena.captured(r) > 0) x.flags |= replay_flag::capture;
      if (c.reproductive) x.flags |= replay_flag::reproductive;
      if (c.died) x.flags |= replay_flag::death;
      x.partner = static_cast<std::int8_t>(arena.partner(r));
      const bool mating = c.agent->module == mating_module;
      if (mating) x.flags |= replay_flag::mating_module;
      // The state s' the module's learner ended the step with (Algorithm 3 line 16), and the genotype's Phi(s').
      const embevo::FeatureState<2> s = mating ? world.mating_state_of(r) : world.foraging_state_of(r);
      if (s.is_special()) {
        x.state = static_cast<std::uint8_t>(kSpecialStateBit | s.special);
      } else {
        x.state = static_cast<std::uint8_t>(s.selector);
        x.state_value = {static_cast<float>(s.x[0]), static_cast<float>(s.x[1])};
      }
      x.phi = static_cast<float>(mating ? phi(*mating_potential_, s, view(*c.genotype, genes_.v_mating))
                                        : phi(*foraging_potential_, s, view(*c.genotype, genes_.v_foraging)));
    }
    ids_[slot * static_cast<std::size_t>(robots_) + i] = id;
    return x;
  }

  static std::span<const double> view(const embevo::Genotype& g, const embevo::Segment& s) noexcept {
    return {g.data() + s.offset, static_cast<std::size_t>(s.size)};
  }

  // Phi(s, v) (Eq. 9), from one call site kept out of line: more calls of RbfPotential::value in the program
  // would change how the compiler inlines it into the simulation's hot loop, which must not change when
  // nothing is recorded.
  [[gnu::noinline]] static double phi(const SurvivalWorld::Potential& p, const embevo::FeatureState<2>& s,
                                      std::span<const double> v) noexcept {
    return p.value(s, v);
  }

  [[nodiscard]] ReplayLifetime lifetime_record(const Lifetime& l) const {
    ReplayLifetime out;
    out.robot = l.robot;
    out.agent = l.agent;
    out.generation = l.generation;
    const auto gene = [&](int offset) { return l.genotype[static_cast<std::size_t>(offset)]; };
    out.alpha = gene(genes_.alpha);
    out.gamma = gene(genes_.gamma);
    out.lambda = gene(genes_.lambda);
    out.tau = gene(genes_.tau);
    const auto w = view(l.genotype, genes_.w);
    out.w.assign(w.begin(), w.end());
    out.potential.reserve(kPotentialValues);
    const auto grid = [&](const SurvivalWorld::Potential& p, std::span<const double> v, int selector) {
      for (int j = 0; j < kPotentialDistancePoints; ++j) {
        for (int i = 0; i < kPotentialAnglePoints; ++i) {
          const double x0 = static_cast<double>(i) / (kPotentialAnglePoints - 1);
          const double x1 = static_cast<double>(j) / (kPotentialDistancePoints - 1);
          out.potential.push_back(
              static_cast<float>(phi(p, embevo::FeatureState<2>::continuous({x0, x1}, selector), v)));
        }
      }
    };
    const auto specials = [&](const SurvivalWorld::Potential& p, std::span<const double> v) {
      for (int k = 0; k < kPotentialSpecials; ++k) {
        out.potential.push_back(static_cast<float>(phi(p, embevo::FeatureState<2>::special_state(k), v)));
      }
    };
    const auto vf = view(l.genotype, genes_.v_foraging);
    const auto vm = view(l.genotype, genes_.v_mating);
    grid(*foraging_potential_, vf, 0);
    grid(*mating_potential_, vm, mating_selector::face);
    grid(*mating_potential_, vm, mating_selector::tail_led);
    specials(*foraging_potential_, vf);
    specials(*mating_potential_, vm);
    return out;
  }

  int robots_;
  int batteries_;
  std::size_t capacity_;
  PaperSegments genes_;
  std::optional<SurvivalWorld::Potential> foraging_potential_;
  std::optional<SurvivalWorld::Potential> mating_potential_;

  // Frame slots (a ring once the capacity is reached): steps, packs, robots, and each robot's lifetime id.
  std::vector<std::uint32_t> steps_;
  std::vector<float> packs_;
  std::vector<ReplayRobot> robot_frames_;
  std::vector<std::uint64_t> ids_;
  std::size_t head_ = 0;  // with a full ring: the oldest slot, overwritten next
  std::size_t held_ = 0;
  std::uint64_t recorded_ = 0;
  std::size_t dropped_since_prune_ = 0;

  std::map<LifetimeKey, std::uint64_t> keys_;
  std::map<std::uint64_t, Lifetime> lifetimes_;
  std::array<Current, kMaxRobots> current_{};
  std::uint64_t next_id_ = 0;
};

}  // namespace survival
