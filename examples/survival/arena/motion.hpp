// Motion of the robots in the walled survival arena (Section 3.2: 2.5 m x 2.5 m; Section 5: 1.25 m x 1.75 m),
// one 240 ms learning step at a time (Section 3.3). The paper does not describe its simulator's physics; the
// choices below are ours and docs/MODEL.md ("Collisions") gives the reasons:
//   - a robot's body is a disc of radius r (geometry.hpp); walls and the other robots block it, battery packs
//     do not (a robot drives over a pack; it captures it with the jaw, batteries.hpp);
//   - robots move one after the other in a caller-given order (a fresh random permutation each step, so no
//     robot is favoured when two want the same space); each sees the earlier ones at their new poses;
//   - each robot follows its step's exact arc (kinematics.hpp) up to first contact: it advances the largest
//     fraction of the step whose whole path is free (bisection on the fraction). Then, by ArenaConfig::contacts:
//       stop  (the first model): it stays there; its heading turns by the same fraction of the step's turn, or
//             by the whole turn with blocked_step_turns;
//       slide (a round body against walls and other round bodies): the rest of the step's displacement, less
//             its components into the obstacles it touches, is tried as a straight move that again stops at
//             first contact, and the heading completes the step's turn. No pushing in either model.
//   - the whole path is checked, not only the end pose: a 6 cm step can clip a 0.22 m contact disc, or bulge
//     past a wall, with both ends free. Along an arc the clearance to a wall or a disc is extremal only where
//     the heading takes one value modulo pi, so checking the ends and those few points checks the whole path.
//   - a turn in place never changes the footprint and is always carried out.
#pragma once

#include "survival/arena/geometry.hpp"
#include "survival/arena/kinematics.hpp"

#include <embevo/math/backend.hpp>
#include <embevo/random/distributions.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

namespace survival {

// What a robot does when its step's path meets a wall or another robot (docs/MODEL.md, "Contacts").
enum class ContactModel {
  stop,   // it stops at first contact
  slide,  // it slides along what it touches: the tangential part of the rest of its move is kept
};

struct ArenaConfig {
  double width = 2.5;          // m, x extent (Section 3.2; Section 5's hardware arena: 1.25)
  double height = 2.5;         // m, y extent (Section 3.2; Section 5's hardware arena: 1.75)
  double step_seconds = 0.24;  // s, one learning step (Section 3.3)
  // m: how far a path may graze an obstacle between its end points (floating-point slack for a robot that slides
  // tangentially along a body it touches). End poses never overlap: they satisfy the exact test.
  double contact_tolerance = 1e-12;
  // Bisection steps for the contact fraction: the stop is within 2^-30 of the step (< 1e-10 m) of contact.
  int contact_bisection_iterations = 30;
  ContactModel contacts = ContactModel::slide;  // docs/MODEL.md: the screen's pick; the first model stops
  // Stop model only: whether a step cut short still turns the robot by the step's whole turn (true) or by the
  // fraction it advanced (false: the wheels stall with the body). The slide model always completes the turn.
  bool blocked_step_turns = false;
};

// Most robots one arena moves; the motion code keeps fixed buffers of this size.
inline constexpr std::size_t kMaxRobots = 16;

// Throws std::invalid_argument naming the first invalid parameter.
inline void validate(const ArenaConfig& arena, const RobotGeometry& geometry) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(geometry.body_radius))
    throw std::invalid_argument("RobotGeometry::body_radius must be a positive length (m)");
  if (!positive(geometry.wheel_base))
    throw std::invalid_argument("RobotGeometry::wheel_base must be a positive length (m)");
  if (!positive(arena.width) || arena.width <= 2.0 * geometry.body_radius)
    throw std::invalid_argument("ArenaConfig::width must be finite and larger than the robot's diameter (m)");
  if (!positive(arena.height) || arena.height <= 2.0 * geometry.body_radius)
    throw std::invalid_argument("ArenaConfig::height must be finite and larger than the robot's diameter (m)");
  if (!positive(arena.step_seconds))
    throw std::invalid_argument("ArenaConfig::step_seconds must be a positive duration (s)");
  if (!(arena.contact_tolerance >= 0.0 && arena.contact_tolerance <= 1e-6))
    throw std::invalid_argument("ArenaConfig::contact_tolerance must be in [0, 1e-6] m");
  if (arena.contact_bisection_iterations < 1 || arena.contact_bisection_iterations > kMaxBisectionLevels)
    throw std::invalid_argument("ArenaConfig::contact_bisection_iterations must be in [1, 64]");
  if (arena.contacts != ContactModel::stop && arena.contacts != ContactModel::slide)
    throw std::invalid_argument("ArenaConfig::contacts must be ContactModel::stop or ::slide");
}

// True when a disc of the given radius centred at p lies inside the walls (within `tolerance`).
[[nodiscard]] inline bool disc_inside_walls(Vec2 p, double radius, const ArenaConfig& arena,
                                            double tolerance = 0.0) noexcept {
  return p.x >= radius - tolerance && p.x <= arena.width - radius + tolerance && p.y >= radius - tolerance &&
         p.y <= arena.height - radius + tolerance;
}

// True when two discs of the given radius centred at a and b overlap by more than `tolerance`.
[[nodiscard]] inline bool discs_overlap(Vec2 a, Vec2 b, double radius, double tolerance = 0.0) noexcept {
  const double contact = 2.0 * radius - tolerance;
  return (a - b).norm_squared() < contact * contact;
}

// True when every robot is inside the walls and no two bodies overlap (both within `tolerance`).
[[nodiscard]] inline bool configuration_is_free(std::span<const Pose> poses, const RobotGeometry& geometry,
                                                const ArenaConfig& arena, double tolerance = 0.0) noexcept {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!disc_inside_walls(poses[i].position, geometry.body_radius, arena, tolerance)) return false;
    for (std::size_t j = i + 1; j < poses.size(); ++j)
      if (discs_overlap(poses[i].position, poses[j].position, geometry.body_radius, tolerance)) return false;
  }
  return true;
}

namespace detail {

// A wall or a robot body that one step's path can reach. Its clearance test has two limits: `limit`, exact, for
// end poses; `graze_limit`, looser by the contact tolerance, for the interior points where the clearance along
// the arc is extremal.
struct PathBlocker {
  enum class Kind : std::uint8_t { low_x, high_x, low_y, high_y, disc };
  Kind kind;
  double limit;        // walls: bound on the centre coordinate; disc: squared contact distance (2r)^2
  double graze_limit;  // the same bound, relaxed by the contact tolerance
  Vec2 centre;         // disc only: the other robot's centre
};

[[nodiscard]] inline bool clear_of(const PathBlocker& b, Vec2 p, double limit) noexcept {
  switch (b.kind) {
    case PathBlocker::Kind::low_x: return p.x >= limit;
    case PathBlocker::Kind::high_x: return p.x <= limit;
    case PathBlocker::Kind::low_y: return p.y >= limit;
    case PathBlocker::Kind::high_y: return p.y <= limit;
    case PathBlocker::Kind::disc: return (p - b.centre).norm_squared() >= limit;
  }
  return false;
}

// The earliest fraction f in (0, 1) of the step at which an interior extremum of the clearance to `b` violates
// its graze limit, or 1 if there is none. Along an arc the clearance is extremal where the heading is:
//   walls x = const: theta = pi/2 (mod pi);   walls y = const: theta = 0 (mod pi);
//   disc at c: theta perpendicular to (C - c), C the centre of rotation, i.e. theta = atan2(w) + pi/2 (mod pi)
//   with w = (omega dt)(p0 - c) + (v dt) n0, n0 = (-sin theta0, cos theta0)  [= omega dt (C - c)].
// Below |omega dt| = kStraightTurn the disc's candidate is the straight line's closest approach instead (solving
// for f would divide by omega dt): the path bends by at most |v dt| |omega dt| / 8 < 1e-11 m from that line and
// the clearance is evaluated on the path itself, so the error is second order. The loop runs |omega dt| / pi + 1
// times: at most once for the paper's actions (|omega dt| <= 0.166 rad while translating).
[[nodiscard]] inline double earliest_interior_violation(const StepArc& arc, const PathBlocker& b) noexcept {
  double earliest = 1.0;
  const auto check = [&](double f) {
    if (f > 0.0 && f < earliest && !clear_of(b, arc.position_at(f), b.graze_limit)) earliest = f;
  };
  const double turn = arc.turn();
  double alpha = 0.0;
  switch (b.kind) {
    case PathBlocker::Kind::low_x:
    case PathBlocker::Kind::high_x: alpha = 0.5 * std::numbers::pi; break;
    case PathBlocker::Kind::low_y:
    case PathBlocker::Kind::high_y: alpha = 0.0; break;
    case PathBlocker::Kind::disc: {
      const Vec2 offset = arc.start().position - b.centre;
      if (std::abs(turn) < kStraightTurn) {
        // Closest approach of the straight line p0 + f D u0: f = -(p0 - c).u0 / D.
        check(-(offset.x * arc.cos_start() + offset.y * arc.sin_start()) / arc.distance());
        return earliest;
      }
      const Vec2 w = offset * turn + Vec2{-arc.sin_start(), arc.cos_start()} * arc.distance();
      alpha = embevo::DefaultMath::atan2(w.y, w.x) + 0.5 * std::numbers::pi;
      break;
    }
  }
  if (turn == 0.0) return earliest;  // straight line: a wall's clearance is linear in f
  // Headings theta0 + turn f for f in (0, 1) sweep the open interval between theta0 and theta0 + turn.
  const double theta0 = arc.start().heading;
  const double lowest = std::min(theta0, theta0 + turn);
  const double highest = std::max(theta0, theta0 + turn);
  for (double k = std::ceil((lowest - alpha) / std::numbers::pi);; k += 1.0) {
    const double heading = alpha + k * std::numbers::pi;
    if (heading > highest) break;
    check((heading - theta0) / turn);
  }
  return earliest;
}

}  // namespace detail

namespace detail {

// What one step's path can reach: the walls within reach of p0 and every other robot whose contact disc is.
// Every point of a path of length `reach` lies within `reach` of its start.
struct Blockers {
  std::array<PathBlocker, kMaxRobots + 3> items;  // 4 walls and up to kMaxRobots - 1 robots
  std::size_t count = 0;

  [[nodiscard]] std::span<const PathBlocker> active() const noexcept { return {items.data(), count}; }
};

inline void collect_blockers(std::span<const Pose> poses, std::size_t index, Vec2 p0, double reach,
                             const RobotGeometry& geometry, const ArenaConfig& arena, Blockers& out) noexcept {
  using Kind = PathBlocker::Kind;
  const double r = geometry.body_radius;
  const double tol = arena.contact_tolerance;
  out.count = 0;
  const auto add_wall = [&](Kind kind, double limit, double graze_limit) {
    out.items[out.count++] = {kind, limit, graze_limit, {}};
  };
  if (p0.x - reach <= r) add_wall(Kind::low_x, r, r - tol);
  if (p0.x + reach >= arena.width - r) add_wall(Kind::high_x, arena.width - r, arena.width - r + tol);
  if (p0.y - reach <= r) add_wall(Kind::low_y, r, r - tol);
  if (p0.y + reach >= arena.height - r) add_wall(Kind::high_y, arena.height - r, arena.height - r + tol);
  const double contact = 2.0 * r;
  const double reach_contact = contact + reach;
  for (std::size_t j = 0; j < poses.size(); ++j) {
    if (j == index) continue;
    const Vec2 c = poses[j].position;
    if ((c - p0).norm_squared() <= reach_contact * reach_contact)
      out.items[out.count++] = {Kind::disc, contact * contact, (contact - tol) * (contact - tol), c};
  }
}

// How far along an arc a robot gets before its path meets a blocker.
struct Sweep {
  double fraction = 1.0;  // the largest fraction whose whole path is free (1: no contact)
  Vec2 position;          // the position there
  double blocked = 1.0;   // a fraction just past the contact, where some blocker is violated (when fraction < 1)
};

// The largest fraction f of `arc` whose path [0, f] is free of every blocker, within 2^-iterations of the step,
// and its position (see move_robot). `command`: the CommandArc `arc` was built from (its half turn's cosine and
// sine, and its bisection factors).
inline Sweep sweep(const StepArc& arc, const CommandArc& command, std::span<const PathBlocker> active,
                   const ArenaConfig& arena) noexcept {
  const double cos_end = command.cos_half_turn;
  const double sin_end = command.sin_half_turn;
  for ([[maybe_unused]] const auto& b : active) assert(clear_of(b, arc.start().position, b.graze_limit));
  if (active.empty()) return {1.0, arc.position_at(1.0, cos_end, sin_end), 1.0};

  // hi: a fraction whose path is blocked. Below the earliest violated interior extremum, the path up to f is
  // free exactly when the pose at f is (the clearance's minimum over [0, f] is at an end or at an extremum).
  double hi = 1.0;
  for (const auto& b : active) hi = std::min(hi, earliest_interior_violation(arc, b));
  // No early exit: the bisection's outcomes are unpredictable, the blockers' kinds are not.
  const auto end_is_free = [&](double f, double cos_half, double sin_half) {
    const Vec2 p = arc.position_at(f, cos_half, sin_half);
    bool free = true;
    for (const auto& b : active) free &= clear_of(b, p, b.limit);
    return free;
  };
  // At hi = 1 the half turn's cosine and sine are the command's.
  const auto sc_hi =
      hi == 1.0 ? embevo::math::SinCos{sin_end, cos_end} : embevo::DefaultMath::sincos(arc.half_turn_at(hi));
  double cos_hi = sc_hi.cos;
  double sin_hi = sc_hi.sin;
  if (hi == 1.0 && end_is_free(1.0, cos_hi, sin_hi)) return {1.0, arc.position_at(1.0, cos_hi, sin_hi), 1.0};
  // A robot pressed against an obstacle: if the bisection's smallest probe, hi 2^-n, is blocked, every probe is
  // (the test is monotone below hi) and the bisection would end at 0. One test instead of n.
  const int iterations = arena.contact_bisection_iterations;
  // hi 2^-iterations, exactly (iterations <= 64 and hi in (0, 1]: no subnormal), without ldexp's call.
  const double smallest = hi * std::bit_cast<double>(static_cast<std::uint64_t>(1023 - iterations) << 52);
  const auto sc_smallest = embevo::DefaultMath::sincos(arc.half_turn_at(smallest));
  if (!end_is_free(smallest, sc_smallest.cos, sc_smallest.sin)) {
    return {0.0, arc.start().position, smallest};
  }

  // Bisection on the fraction. The chord direction at the midpoint bisects the directions at the ends, so the
  // midpoint's cosine and sine are the ends' sums divided by 2 cos(span / 2), span the angle between the ends;
  // the span halves at every level, so its cosine follows the half-angle formula, not the probes: no trig per
  // probe and no dependence on the outcomes. A step turning more than pi falls back to a sine and cosine.
  const bool bisect_directions = std::abs(arc.turn()) <= std::numbers::pi;
  double cos_span = cos_hi;  // the ends are f = 0 (direction (1, 0)) and f = hi
  // From hi = 1 the first span is the command's half turn, whose factors the command holds (kinematics.hpp).
  const double* const scales = hi == 1.0 ? command.bisection.scale.data() : nullptr;
  double lo = 0.0;
  double cos_lo = 1.0;
  double sin_lo = 0.0;
  for (int k = 0; k < iterations; ++k) {
    const double mid = 0.5 * (lo + hi);
    double c = 0.0;
    double s = 0.0;
    if (bisect_directions) {
      double scale = 0.0;
      if (scales != nullptr) {
        scale = scales[k];
      } else {
        const BisectionLevel level = next_bisection_level(cos_span);
        cos_span = level.cos_span;
        scale = level.scale;
      }
      c = (cos_lo + cos_hi) * scale;
      s = (sin_lo + sin_hi) * scale;
    } else {
      const auto sc = embevo::DefaultMath::sincos(arc.half_turn_at(mid));
      c = sc.cos;
      s = sc.sin;
    }
    const bool free = end_is_free(mid, c, s);
    lo = free ? mid : lo;
    cos_lo = free ? c : cos_lo;
    sin_lo = free ? s : sin_lo;
    hi = free ? hi : mid;
    cos_hi = free ? cos_hi : c;
    sin_hi = free ? sin_hi : s;
  }
  return {lo, arc.position_at(lo, cos_lo, sin_lo), hi};
}

// The unit normal of blocker b at p, pointing away from it (into the free side).
[[nodiscard]] inline Vec2 outward_normal(const PathBlocker& b, Vec2 p) noexcept {
  switch (b.kind) {
    case PathBlocker::Kind::low_x: return {1.0, 0.0};
    case PathBlocker::Kind::high_x: return {-1.0, 0.0};
    case PathBlocker::Kind::low_y: return {0.0, 1.0};
    case PathBlocker::Kind::high_y: return {0.0, -1.0};
    case PathBlocker::Kind::disc: {
      const Vec2 d = p - b.centre;
      const double n = d.norm();
      return n > 0.0 ? d * (1.0 / n) : Vec2{};
    }
  }
  return {};
}

// The slide model's second move: from `from`, the displacement `rest` less its components into every blocker
// violated at `blocked_at` (the obstacles the first move ran into), as a straight move that stops at first
// contact. Returns the end position.
inline Vec2 slide(std::span<const Pose> poses, std::size_t index, Vec2 from, Vec2 blocked_at, Vec2 rest,
                  std::span<const PathBlocker> touched_candidates, const RobotGeometry& geometry,
                  const ArenaConfig& arena) noexcept {
  std::array<Vec2, kMaxRobots + 3> normals;
  std::size_t touching = 0;
  for (const auto& b : touched_candidates) {
    if (!clear_of(b, blocked_at, b.limit)) normals[touching++] = outward_normal(b, from);
  }
  // Remove the components into the contacts; a second pass catches what removing one reintroduced into another
  // (a corner, or two robots): then the rest is (close to) zero and the straight move below keeps it free.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < touching; ++k) {
      const double into = rest.dot(normals[k]);
      if (into < 0.0) rest = rest - normals[k] * into;
    }
  }
  const double length = rest.norm();
  if (!(length > 1e-12)) return from;
  Blockers blockers;
  collect_blockers(poses, index, from, length, geometry, arena, blockers);
  const CommandArc command = CommandArc::straight_line(length);
  const StepArc straight(Pose{from, 0.0}, rest * (1.0 / length), command);
  return sweep(straight, command, blockers.active(), arena).position;
}

}  // namespace detail

// Moves robot `index` through one step of `command`, treating the walls and every other robot (at its pose in
// `poses`) as obstacles. Returns the fraction of the step's arc it advanced before a contact: 1 when the whole
// arc is free (and for a turn in place), otherwise the largest fraction, found by bisection, whose path up to it
// is free, within 2^-iterations of the step. What follows a contact is arena.contacts' (the header comment).
// Precondition: the start pose is free.
//
// `command_arc` is CommandArc(command, geometry.wheel_base, arena.step_seconds) and `direction` the unit vector
// (cos, sin) of the robot's heading: the survival world computes the first once per action and the second once
// per step (the overload below computes both).
inline double move_robot(std::span<Pose> poses, std::size_t index, const CommandArc& command_arc, Vec2 direction,
                         const RobotGeometry& geometry, const ArenaConfig& arena) noexcept {
  assert(index < poses.size() && poses.size() <= kMaxRobots);
  if (command_arc.distance == 0.0) {  // a turn in place never changes the footprint
    poses[index].heading = detail::add_angle(poses[index].heading, command_arc.turn);
    return 1.0;
  }
  const StepArc arc(poses[index], direction, command_arc);
  detail::Blockers blockers;
  detail::collect_blockers(poses, index, arc.start().position, std::abs(arc.distance()), geometry, arena, blockers);
  const detail::Sweep first =
      detail::sweep(arc, command_arc, blockers.active(), arena);
  if (first.fraction == 1.0) {
    poses[index] = {first.position, arc.heading_at(1.0)};
    return 1.0;
  }
  if (arena.contacts == ContactModel::stop) {
    poses[index] = {first.position, arc.heading_at(arena.blocked_step_turns ? 1.0 : first.fraction)};
    return first.fraction;
  }
  const Vec2 end = arc.position_at(1.0, command_arc.cos_half_turn, command_arc.sin_half_turn);
  const Vec2 blocked_at = arc.position_at(first.blocked);
  const Vec2 slid = detail::slide(poses, index, first.position, blocked_at, end - first.position, blockers.active(),
                                  geometry, arena);
  poses[index] = {slid, arc.heading_at(1.0)};
  return first.fraction;
}

// The same from the command: computes its CommandArc (with its 64 bisection factors, a square root and a division
// each) and the heading's cosine and sine. A loop over steps should build each action's CommandArc once.
inline double move_robot(std::span<Pose> poses, std::size_t index, WheelCommand command,
                         const RobotGeometry& geometry, const ArenaConfig& arena) noexcept {
  assert(index < poses.size());
  return move_robot(poses, index, CommandArc(command, geometry.wheel_base, arena.step_seconds),
                    poses[index].heading_direction(), geometry, arena);
}

// One step for all robots: robot order[k] moves k-th, seeing robots order[0..k-1] at their new poses and the
// rest at their old ones. `order` must be a permutation of 0..N-1; pass a fresh random one each step
// (embevo::shuffle) so that no robot systematically wins contested space.
inline void move_robots(std::span<Pose> poses, std::span<const WheelCommand> commands, std::span<const int> order,
                        const RobotGeometry& geometry, const ArenaConfig& arena) noexcept {
  assert(commands.size() == poses.size() && order.size() == poses.size() && poses.size() <= kMaxRobots);
#ifndef NDEBUG
  std::array<bool, kMaxRobots> seen{};
  for (const int i : order) {
    assert(i >= 0 && static_cast<std::size_t>(i) < poses.size() && !seen[static_cast<std::size_t>(i)]);
    seen[static_cast<std::size_t>(i)] = true;
  }
#endif
  for (const int i : order) {
    const auto index = static_cast<std::size_t>(i);
    (void)move_robot(poses, index, commands[index], geometry, arena);
  }
}

inline constexpr int kDefaultPlacementTries = 100000;

// A pose with its position uniform over the positions where the body lies inside the walls and overlaps none of
// `placed`, and its heading uniform on (-pi, pi]. Rejection sampling: throws std::runtime_error when no free
// position turns up in `max_tries` draws (the arena is too crowded), std::invalid_argument for a bad config.
template <embevo::RandomEngine64 G>
[[nodiscard]] Pose random_free_pose(std::span<const Pose> placed, const RobotGeometry& geometry,
                                    const ArenaConfig& arena, G& rng, int max_tries = kDefaultPlacementTries) {
  validate(arena, geometry);
  if (max_tries < 1) throw std::invalid_argument("random_free_pose: max_tries must be at least 1");
  const double r = geometry.body_radius;
  for (int attempt = 0; attempt < max_tries; ++attempt) {
    const Vec2 p{embevo::uniform_real(rng, r, arena.width - r), embevo::uniform_real(rng, r, arena.height - r)};
    const bool free = std::none_of(placed.begin(), placed.end(),
                                   [&](const Pose& other) { return discs_overlap(p, other.position, r); });
    if (free) return {p, std::numbers::pi - embevo::uniform_real(rng, 0.0, 2.0 * std::numbers::pi)};
  }
  throw std::runtime_error("random_free_pose: no free pose in " + std::to_string(max_tries) + " tries with " +
                           std::to_string(placed.size()) + " robots placed in a " + std::to_string(arena.width) +
                           " x " + std::to_string(arena.height) + " m arena");
}

}  // namespace survival
