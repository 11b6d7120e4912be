// The battery packs of the survival arena (Section 3.2): eight packs lie in the arena; a virtual agent captures
// one by turning on its robot's latching magnet (always on while the foraging module runs, Section 3.3), and a
// captured pack moves at once to a new, randomly selected position. The paper leaves the capture geometry and
// "randomly selected" open; our choices (docs/MODEL.md, "Battery packs", gives the reasons):
//   - capture: the magnet is on and the pack's centre is within capture_distance of the robot's jaw point (the
//     nose, RobotGeometry::jaw); of several such packs the closest is taken; at most one pack per robot per step;
//   - robots are served in a caller-given order (the step's random permutation), so when two jaws reach one
//     pack the earlier robot gets it and the pack is gone before the later one looks;
//   - a "free" position for a new pack: its centre at least wall_margin from every wall, its footprint (a disc
//     of `radius`) touching no robot body and no other pack, and its centre farther than capture_distance from
//     every jaw (so a relocated pack cannot be captured in the step it appears). The position is uniform over
//     the free set (rejection sampling).
//   - packs are not obstacles: robots drive over them (motion.hpp), so a pack can lie under a robot later on.
#pragma once

#include "survival/arena/geometry.hpp"
#include "survival/arena/motion.hpp"

#include <embevo/checkpoint/state_stream.hpp>
#include <embevo/math/backend.hpp>
#include <embevo/random/distributions.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

namespace survival {

// Most packs a field holds (fixed storage, no allocation).
inline constexpr int kMaxBatteries = 32;

struct BatteryConfig {
  int count = 8;                   // packs in the arena (Section 3.2; Section 5's hardware arena: 6)
  double radius = 0.04;            // m, footprint of a pack, used to keep new packs off robots and apart
  // m, largest distance from the jaw point to a pack's centre for a capture: the pack's radius plus 7 cm of half
  // jaw width (docs/MODEL.md, "Capture rule"; chosen by the screen of docs/RESULTS.md; the second model: 0.08)
  double capture_distance = 0.11;
  // rad: the pack's centre must also lie within this angle of the heading, seen from the robot's centre (the
  // jaw opens forward). pi: no angular condition (any pack within capture_distance of the jaw point).
  double capture_half_angle = std::numbers::pi;
  double wall_margin = 0.04;       // m, least distance from a pack's centre to a wall (= radius: inside the arena)
  // m: a new pack's centre keeps at least this distance from every robot's centre (0: only its footprint must be
  // off the bodies), so that a relocated pack can appear "away from the robots".
  double relocation_clearance = 0.0;
  int max_placement_tries = 100000;  // rejection-sampling draws before a placement gives up
};

// Throws std::invalid_argument naming the first invalid parameter of `config`: the count out of
// [0, kMaxBatteries], a length that is not positive (or, for the margin and clearance, negative), an angle out of
// (0, pi], no placement tries.
inline void validate(const BatteryConfig& config) {
  if (config.count < 0 || config.count > kMaxBatteries)
    throw std::invalid_argument("BatteryConfig::count must be in [0, " + std::to_string(kMaxBatteries) + "]");
  if (!(std::isfinite(config.radius) && config.radius > 0.0))
    throw std::invalid_argument("BatteryConfig::radius must be a positive length (m)");
  if (!(std::isfinite(config.capture_distance) && config.capture_distance > 0.0))
    throw std::invalid_argument("BatteryConfig::capture_distance must be a positive length (m)");
  if (!(config.capture_half_angle > 0.0 && config.capture_half_angle <= std::numbers::pi))
    throw std::invalid_argument("BatteryConfig::capture_half_angle must be in (0, pi] rad");
  if (!(std::isfinite(config.wall_margin) && config.wall_margin >= 0.0))
    throw std::invalid_argument("BatteryConfig::wall_margin must be a non-negative length (m)");
  if (!(std::isfinite(config.relocation_clearance) && config.relocation_clearance >= 0.0))
    throw std::invalid_argument("BatteryConfig::relocation_clearance must be a non-negative length (m)");
  if (config.max_placement_tries < 1)
    throw std::invalid_argument("BatteryConfig::max_placement_tries must be at least 1");
}

// Throws std::invalid_argument unless the wall margin leaves room for a pack in `arena`.
inline void check_room_for_packs(const BatteryConfig& config, const ArenaConfig& arena) {
  if (!(arena.width > 2.0 * config.wall_margin && arena.height > 2.0 * config.wall_margin))
    throw std::invalid_argument("BatteryConfig::wall_margin must be less than half the arena's width and height");
}

class BatteryField {
 public:
  // Throws std::invalid_argument naming the first invalid parameter. The packs have no positions until
  // place_all() (or set_position()) gives them some.
  explicit BatteryField(const BatteryConfig& config = {}) : config_(config) { validate(config_); }

  [[nodiscard]] const BatteryConfig& config() const noexcept { return config_; }
  [[nodiscard]] int count() const noexcept { return config_.count; }

  // The packs' positions, for checkpoints (embevo/checkpoint/state_stream.hpp).
  void save_state(embevo::StateWriter& out) const { out.put(positions_); }
  void load_state(embevo::StateReader& in) { in.get_into(positions_, "BatteryField positions"); }
  [[nodiscard]] Vec2 position(int battery) const noexcept {
    assert(battery >= 0 && battery < count());
    return positions_[static_cast<std::size_t>(battery)];
  }
  [[nodiscard]] std::span<const Vec2> positions() const noexcept {
    return {positions_.data(), static_cast<std::size_t>(count())};
  }
  // Puts a pack at a given position, unchecked: for scenarios and tests.
  void set_position(int battery, Vec2 p) noexcept {
    assert(battery >= 0 && battery < count());
    positions_[static_cast<std::size_t>(battery)] = p;
  }

  // Whether `p` is a free position for pack `battery` (see the header comment), given the robots and the other
  // packs, of which only the first `packs_placed` count (all of them by default).
  [[nodiscard]] bool is_free(Vec2 p, int battery, std::span<const Pose> robots, const RobotGeometry& geometry,
                             const ArenaConfig& arena, int packs_placed = kMaxBatteries) const noexcept {
    const double m = config_.wall_margin;
    if (p.x < m || p.x > arena.width - m || p.y < m || p.y > arena.height - m) return false;
    const double off_body = std::max(geometry.body_radius + config_.radius, config_.relocation_clearance);
    const double off_jaw = config_.capture_distance;
    for (const Pose& robot : robots) {
      if ((p - robot.position).norm_squared() < off_body * off_body) return false;
      if ((p - robot.to_world(geometry.jaw)).norm_squared() <= off_jaw * off_jaw) return false;
    }
    const double apart = 2.0 * config_.radius;
    const int others = std::min(packs_placed, count());
    for (int j = 0; j < others; ++j)
      if (j != battery && (p - positions_[static_cast<std::size_t>(j)]).norm_squared() < apart * apart) return false;
    return true;
  }

  // Gives every pack a free position, one after the other (each free of the robots and the packs before it).
  // Throws std::invalid_argument when the margin leaves no room, std::runtime_error when a pack finds no free
  // position in max_placement_tries draws.
  template <embevo::RandomEngine64 G>
  void place_all(std::span<const Pose> robots, const RobotGeometry& geometry, const ArenaConfig& arena, G& rng) {
    check_arena(arena);
    for (int k = 0; k < count(); ++k) {
      positions_[static_cast<std::size_t>(k)] = draw_free(k, k, robots, geometry, arena, rng);
    }
  }

  // Moves pack `battery` to a free position (uniform over the free set). Throws as place_all does.
  template <embevo::RandomEngine64 G>
  void relocate(int battery, std::span<const Pose> robots, const RobotGeometry& geometry, const ArenaConfig& arena,
                G& rng) {
    assert(battery >= 0 && battery < count());
    check_arena(arena);
    positions_[static_cast<std::size_t>(battery)] = draw_free(battery, count(), robots, geometry, arena, rng);
  }

  // One step of captures. For each robot order[k] in turn whose magnet is on, the closest pack whose centre is
  // within capture_distance of its jaw point is captured: captures_out[robot] = 1 and the pack relocates at once
  // (a free position, so no later robot in the order can take it). Robots that capture nothing get 0. Returns
  // the number of captures. The caller adds the energy (+100) and the reward (+1) per capture.
  template <embevo::RandomEngine64 G>
  int capture(std::span<const Pose> robots, std::span<const std::uint8_t> magnet_on, std::span<int> captures_out,
              std::span<const int> order, const RobotGeometry& geometry, const ArenaConfig& arena, G& rng) {
    return capture(robots, {}, magnet_on, captures_out, order, geometry, arena, rng);
  }

  // The same with each robot's heading unit vector (cos, sin) given (`directions`, one per robot; empty: computed
  // here from the poses).
  template <embevo::RandomEngine64 G>
  int capture(std::span<const Pose> robots, std::span<const Vec2> directions, std::span<const std::uint8_t> magnet_on,
              std::span<int> captures_out, std::span<const int> order, const RobotGeometry& geometry,
              const ArenaConfig& arena, G& rng) {
    assert(directions.empty() || directions.size() == robots.size());
    assert(magnet_on.size() == robots.size() && captures_out.size() == robots.size());
    assert(order.size() == robots.size() && robots.size() <= kMaxRobots);
    for (int& c : captures_out) c = 0;
    const double reach = config_.capture_distance * config_.capture_distance;
    const bool windowed = config_.capture_half_angle < std::numbers::pi;
    // Only a window narrower than all around needs its cosine (one libm call per step saved otherwise).
    const double cos_window = windowed ? embevo::DefaultMath::cos(config_.capture_half_angle) : -1.0;
    int total = 0;
    for (const int i : order) {
      assert(i >= 0 && static_cast<std::size_t>(i) < robots.size());
      const auto robot = static_cast<std::size_t>(i);
      if (!magnet_on[robot]) continue;
      const Vec2 direction = directions.empty() ? robots[robot].heading_direction() : directions[robot];
      const Vec2 jaw = robots[robot].to_world(geometry.jaw, direction);
      int closest = -1;
      double closest_d2 = reach;
      for (int j = 0; j < count(); ++j) {
        const Vec2 pack = positions_[static_cast<std::size_t>(j)];
        const double d2 = (pack - jaw).norm_squared();
        if (d2 <= closest_d2 && (!windowed || in_window(pack - robots[robot].position, direction, cos_window))) {
          closest = j;
          closest_d2 = d2;
        }
      }
      if (closest < 0) continue;
      captures_out[robot] = 1;
      ++total;
      relocate(closest, robots, geometry, arena, rng);
    }
    return total;
  }

 private:
  // Whether `offset` (pack centre minus robot centre) is within the window around the heading `direction`:
  // the angle between them is at most acos(cos_window) (a pack at the centre itself counts as inside).
  static bool in_window(Vec2 offset, Vec2 direction, double cos_window) noexcept {
    const double along = offset.dot(direction);
    const double n2 = offset.norm_squared();
    if (cos_window >= 0.0) return along >= 0.0 && along * along >= cos_window * cos_window * n2;
    return along >= 0.0 || along * along <= cos_window * cos_window * n2;
  }

  void check_arena(const ArenaConfig& arena) const { check_room_for_packs(config_, arena); }

  template <embevo::RandomEngine64 G>
  Vec2 draw_free(int battery, int packs_placed, std::span<const Pose> robots, const RobotGeometry& geometry,
                 const ArenaConfig& arena, G& rng) const {
    const double m = config_.wall_margin;
    for (int attempt = 0; attempt < config_.max_placement_tries; ++attempt) {
      const Vec2 p{embevo::uniform_real(rng, m, arena.width - m), embevo::uniform_real(rng, m, arena.height - m)};
      if (is_free(p, battery, robots, geometry, arena, packs_placed)) return p;
    }
    throw std::runtime_error("BatteryField: no free position for battery " + std::to_string(battery) + " in " +
                             std::to_string(config_.max_placement_tries) + " tries");
  }

  BatteryConfig config_;
  std::array<Vec2, kMaxBatteries> positions_{};
};

}  // namespace survival
