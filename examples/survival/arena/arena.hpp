// The survival arena as a physical world (Sections 3.1-3.3): N_sub Cyber Rodents and the battery packs in a
// walled arena, with the robots' cameras, not-visible memories, jaws and infrared ports. It knows nothing of
// agents, learners or evolution: a controller (the survival task's Algorithm 2 in task/survival_world.hpp, or a
// hand-written one, bounds/controllers.hpp) tells it each step what every robot does, and reads back what
// happened and what each robot sees. One step, in this order:
//
//   command(r, ...)   for each robot: its action's arc, magnet, mating initiative and receptiveness;
//   move()            all robots, in a fresh random order for the contested space (motion.hpp);
//   resolve_events()  battery captures (robots in a fresh random order), then matings judged on the poses
//                     before and after the move (mating.hpp); read captured(r) and partner(r);
//   set_tail_led(r)   the controller's LEDs for the next camera frame;
//   sense()           every robot's camera (with noise) and its not-visible memories.
//
// No robot is favoured: the movement and capture orders are fresh random permutations every step, and mating
// initiators are processed in random order. Each robot has its own random stream (its camera's noise; the
// survival task also draws its agents' action selection from it, robot_rng()); the arena has one more for the
// orders and the battery relocation (both derived from the arena's seed: arena/random_streams.hpp). Nothing here
// allocates after construction.
#pragma once

#include "survival/arena/batteries.hpp"
#include "survival/arena/geometry.hpp"
#include "survival/arena/kinematics.hpp"
#include "survival/arena/mating.hpp"
#include "survival/arena/motion.hpp"
#include "survival/arena/perception.hpp"
#include "survival/arena/random_streams.hpp"
#include "survival/arena/vision.hpp"

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace survival {

// Everything physical the arena is made of.
struct ArenaSetup {
  int robots = 4;  // N_sub (Section 3.5)
  ArenaConfig arena{};
  BatteryConfig batteries{};
  RobotGeometry robot{};
  VisionConfig vision{};
  InfraredConfig infrared{};
  MatingTargetRule mating_target = MatingTargetRule::face_first;  // what the robot memory follows (perception.hpp)
};

class Arena {
 public:
  // Places the robots (uniform free poses) and the packs (batteries.hpp) from the arena's stream, then takes a
  // first camera frame. Throws std::invalid_argument naming the first invalid parameter.
  Arena(const ArenaSetup& setup, std::uint64_t seed)
      : setup_(validated(setup)),
        vision_(setup.vision),
        num_robots_(setup.robots),
        world_rng_(arena_layout_seed(seed)) {
    for (int r = 0; r < num_robots_; ++r) robot_rng_[index(r)] = embevo::Rng(arena_robot_seed(seed, r));
    idle_arc_ = CommandArc(WheelCommand{}, setup_.robot.wheel_base, setup_.arena.step_seconds);
    arcs_.fill(&idle_arc_);
    direction_bits_.fill(~std::uint64_t{0});  // a NaN's bits, which no heading has: nothing computed yet
    for (int r = 0; r < num_robots_; ++r) {
      poses_[index(r)] = random_free_pose(std::span<const Pose>(poses_.data(), index(r)), setup_.robot,
                                          setup_.arena, world_rng_);
      led_on_[index(r)] = 1;
    }
    batteries_ = BatteryField(setup_.batteries);
    batteries_.place_all(poses(), setup_.robot, setup_.arena, world_rng_);
    refresh_directions();
    sense();
  }

  // Every check the constructor makes of `setup` before it places anything: the arena, robot, vision, infrared
  // and battery parameters, the robot count and the packs' room. Throws std::invalid_argument naming the first
  // invalid parameter. (Whether a placement finds free positions depends on the draws: config validation's
  // area rule keeps that likely.)
  static void validate(const ArenaSetup& setup) {
    (void)validated(setup);
    survival::validate(setup.batteries);
    check_room_for_packs(setup.batteries, setup.arena);
  }

  [[nodiscard]] const ArenaSetup& setup() const noexcept { return setup_; }
  [[nodiscard]] int num_robots() const noexcept { return num_robots_; }

  // The arc of a wheel command over one step, for controllers that precompute their actions' arcs.
  [[nodiscard]] CommandArc arc(WheelCommand command) const noexcept {
    return CommandArc(command, setup_.robot.wheel_base, setup_.arena.step_seconds);
  }

  // --- one step ---

  // What robot r does this step: follows `arc` (which must outlive the step), with its magnet on or off,
  // initiating a mating or not, receptive to invitations or not (a robot that is not receptive neither initiates
  // nor answers, mating.hpp). A robot not commanded since the last resolve_events() stands still, magnet off,
  // not receptive.
  void command(int r, const CommandArc& arc, bool magnet_on, bool initiates, bool receptive) noexcept {
    const std::size_t i = index(r);
    arcs_[i] = &arc;
    magnet_on_[i] = magnet_on ? 1 : 0;
    initiates_[i] = initiates ? 1 : 0;
    receptive_[i] = receptive ? 1 : 0;
  }

  // All robots move, in a fresh random order (motion.hpp); the poses before are kept for the mating rule.
  void move() noexcept {
    refresh_directions();
    before_ = poses_;
    before_directions_ = directions_;
    fresh_order();
    for (const int r : order()) {
      const std::size_t i = index(r);
      (void)move_robot(mutable_poses(), i, *arcs_[i], directions_[i], setup_.robot, setup_.arena);
    }
    refresh_directions();
  }

  // Battery captures first (robots with the magnet on, in a fresh random order), then matings judged on the
  // poses before and after the move. Then the commands are cleared: the next step starts idle.
  void resolve_events() {
    const std::size_t n = index(num_robots_);
    fresh_order();
    batteries_.capture(poses(), std::span<const Vec2>(directions_.data(), n),
                       std::span<const std::uint8_t>(magnet_on_.data(), n), std::span<int>(captures_.data(), n),
                       order(), setup_.robot, setup_.arena, world_rng_);
    resolve_matings(std::span<const Pose>(before_.data(), n), poses(),
                    std::span<const Vec2>(before_directions_.data(), n), std::span<const Vec2>(directions_.data(), n),
                    std::span<const std::uint8_t>(initiates_.data(), n),
                    std::span<const std::uint8_t>(receptive_.data(), n), std::span<int>(partner_.data(), n),
                    setup_.robot, setup_.infrared, world_rng_);
    for (std::size_t i = 0; i < n; ++i) {
      stepped_initiates_[i] = initiates_[i];
      stepped_magnet_[i] = magnet_on_[i];
      arcs_[i] = &idle_arc_;
      magnet_on_[i] = 0;
      initiates_[i] = 0;
      receptive_[i] = 0;
    }
  }

  // Robot r's tail LED, as the cameras will see it from the next sense() on.
  void set_tail_led(int r, bool on) noexcept { led_on_[index(r)] = on ? 1 : 0; }

  // Every robot's camera and its not-visible memories. Each robot's body points (camera, face, tail LED) are
  // computed once per step and shared by all observers.
  void sense() noexcept {
    const std::size_t n = index(num_robots_);
    for (std::size_t i = 0; i < n; ++i) bodies_[i] = body_points(poses_[i], directions_[i], setup_.robot);
    for (std::size_t i = 0; i < n; ++i) {
      percepts_[i] = vision_.perceive(static_cast<int>(i), std::span<const BodyPoints>(bodies_.data(), n),
                                      std::span<const std::uint8_t>(led_on_.data(), n), batteries_.positions(),
                                      setup_.robot, robot_rng_[i]);
      battery_memory_[i].update(percepts_[i].battery);
      robot_memory_[i].update(mating_target(percepts_[i].face, percepts_[i].tail, setup_.mating_target));
    }
  }

  // Re-senses every robot (after a test or a scenario moved robots or packs by hand).
  void refresh_senses() noexcept {
    refresh_directions();
    sense();
  }

  // Everything that changes as the arena steps, saved between two steps for checkpoints
  // (embevo/checkpoint/state_stream.hpp): the engines, the poses (and those before the last move), the packs,
  // the body points, camera frames and memories, the LEDs and the last step's commands and events, the orders and
  // the cached heading directions. The setup is the arena's configuration and is not saved: load_state is given
  // an arena built with the same setup.
  void save_state(embevo::StateWriter& out) const {
    out.put(num_robots_);
    out.put(world_rng_);
    out.put(robot_rng_);
    out.put(poses_);
    out.put(before_);
    batteries_.save_state(out);
    out.put(bodies_);
    for (const Percept& p : percepts_) {
      for (const Sighting* seen : {&p.battery, &p.tail, &p.face}) {  // field by field: no padding bytes written
        out.put(seen->visible);
        out.put(seen->angle);
        out.put(seen->distance);
      }
    }
    out.put(battery_memory_);
    out.put(robot_memory_);
    out.put(led_on_);
    out.put(initiates_);
    out.put(receptive_);
    out.put(magnet_on_);
    out.put(stepped_initiates_);
    out.put(stepped_magnet_);
    out.put(captures_);
    out.put(partner_);
    out.put(order_);
    out.put(directions_);
    out.put(direction_bits_);
    out.put(before_directions_);
  }
  void load_state(embevo::StateReader& in) {
    embevo::expect_saved(in.get<int>("Arena robots"), num_robots_, "Arena robots");
    in.get_into(world_rng_, "Arena");
    in.get_into(robot_rng_, "Arena");
    in.get_into(poses_, "Arena");
    in.get_into(before_, "Arena");
    batteries_.load_state(in);
    in.get_into(bodies_, "Arena");
    for (Percept& p : percepts_) {
      for (Sighting* seen : {&p.battery, &p.tail, &p.face}) {
        in.get_into(seen->visible, "Arena percepts");
        in.get_into(seen->angle, "Arena percepts");
        in.get_into(seen->distance, "Arena percepts");
      }
    }
    in.get_into(battery_memory_, "Arena");
    in.get_into(robot_memory_, "Arena");
    in.get_into(led_on_, "Arena");
    in.get_into(initiates_, "Arena");
    in.get_into(receptive_, "Arena");
    in.get_into(magnet_on_, "Arena");
    in.get_into(stepped_initiates_, "Arena");
    in.get_into(stepped_magnet_, "Arena");
    in.get_into(captures_, "Arena");
    in.get_into(partner_, "Arena");
    in.get_into(order_, "Arena");
    in.get_into(directions_, "Arena");
    in.get_into(direction_bits_, "Arena");
    in.get_into(before_directions_, "Arena");
    arcs_.fill(&idle_arc_);  // between two steps every robot is uncommanded (resolve_events)
  }

  // --- what happened and what is seen ---

  // Packs robot r captured in the last resolve_events() (0 or 1), and its mating partner there (-1: none).
  [[nodiscard]] int captured(int r) const noexcept { return captures_[index(r)]; }
  [[nodiscard]] int partner(int r) const noexcept { return partner_[index(r)]; }
  // Whether robot r initiated a mating / had its magnet on in the step last resolved.
  [[nodiscard]] bool initiated(int r) const noexcept { return stepped_initiates_[index(r)] != 0; }
  [[nodiscard]] bool magnet_was_on(int r) const noexcept { return stepped_magnet_[index(r)] != 0; }
  // The last camera frame of robot r, and its not-visible memories.
  [[nodiscard]] const Percept& percept(int r) const noexcept { return percepts_[index(r)]; }
  [[nodiscard]] const TargetMemory& battery_memory(int r) const noexcept { return battery_memory_[index(r)]; }
  [[nodiscard]] const TargetMemory& robot_memory(int r) const noexcept { return robot_memory_[index(r)]; }

  [[nodiscard]] std::span<const Pose> poses() const noexcept { return {poses_.data(), index(num_robots_)}; }
  [[nodiscard]] std::span<Pose> mutable_poses() noexcept { return {poses_.data(), index(num_robots_)}; }
  // The poses at the start of the step last moved.
  [[nodiscard]] std::span<const Pose> poses_before() const noexcept { return {before_.data(), index(num_robots_)}; }
  [[nodiscard]] const BatteryField& batteries() const noexcept { return batteries_; }
  [[nodiscard]] BatteryField& mutable_batteries() noexcept { return batteries_; }
  [[nodiscard]] bool tail_led_on(int r) const noexcept { return led_on_[index(r)] != 0; }

  // Robot r's random stream (its camera's noise; the survival task's agents on robot r draw their actions from
  // it too), and the arena's own (orders, battery relocation).
  [[nodiscard]] embevo::Rng& robot_rng(int r) noexcept { return robot_rng_[index(r)]; }
  [[nodiscard]] embevo::Rng& arena_rng() noexcept { return world_rng_; }

 private:
  static constexpr std::size_t index(int r) noexcept { return static_cast<std::size_t>(r); }

  static const ArenaSetup& validated(const ArenaSetup& s) {
    survival::validate(s.arena, s.robot);
    survival::validate(s.vision);
    survival::validate(s.infrared);
    if (s.robots < 1 || s.robots > static_cast<int>(kMaxRobots)) {
      throw std::invalid_argument("robots: expected 1.." + std::to_string(kMaxRobots));
    }
    return s;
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

  void fresh_order() noexcept {
    for (int r = 0; r < num_robots_; ++r) order_[index(r)] = r;
    embevo::shuffle(order_.begin(), order_.begin() + num_robots_, world_rng_);
  }
  [[nodiscard]] std::span<const int> order() const noexcept { return {order_.data(), index(num_robots_)}; }

  ArenaSetup setup_;
  Vision vision_;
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
  std::array<std::uint8_t, kMaxRobots> stepped_initiates_{};
  std::array<std::uint8_t, kMaxRobots> stepped_magnet_{};
  std::array<int, kMaxRobots> captures_{};
  std::array<int, kMaxRobots> partner_{};
  std::array<int, kMaxRobots> order_{};
  std::array<const CommandArc*, kMaxRobots> arcs_{};  // this step's action of each robot
  CommandArc idle_arc_{};
  std::array<Vec2, kMaxRobots> directions_{};             // (cos, sin) of each robot's heading ...
  std::array<std::uint64_t, kMaxRobots> direction_bits_{};  // ... of the heading with these bits
  std::array<Vec2, kMaxRobots> before_directions_{};
};

}  // namespace survival
