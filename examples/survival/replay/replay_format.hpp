// The replay file: a recorded stretch of a survival run, for the browser viewer (examples/survival/viewer/) and
// for anyone's own analysis. docs/OUTPUTS.md ("Replays") documents it; this header writes and reads it.
//
//   line 1   the magic "embevo-replay"
//   line 2   the header: one line of JSON (format, version, sizes, the lifetimes' genes, event totals, the
//            stretch, the source run and its whole config), padded with spaces so that the body starts at a
//            multiple of 4 bytes
//   body     `frames` frames of frame_bytes each, then per lifetime kPotentialValues float32 potentials
//
// A frame is the state after one world step: u32 step, then per battery pack (x, y) as float32, then per robot
// a fixed 64-byte record (ReplayRobot; offsets in kRobotFields). All numbers little-endian. Fixed-size records
// were chosen over compression or delta coding: a 1200-step, 4-robot lifetime is 0.4 MB raw, the viewer reads
// frame k at k x frame_bytes without decoding the others (scrubbing), and no library is needed on either side
// (a gzipped replay also opens in the viewer).
#pragma once

#include "survival/arena/geometry.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace survival {

class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view kReplayMagic = "embevo-replay\n";
inline constexpr int kReplayVersion = 1;

// The potential grids of each lifetime: Phi at normalized states (i / (A - 1), j / (D - 1)), angle fastest.
// 31 x 13 puts a point every 5 degrees over -75..75 degrees and every 10 cm over 0..120 cm (d_max 1.2 m).
inline constexpr int kPotentialAnglePoints = 31;
inline constexpr int kPotentialDistancePoints = 13;
inline constexpr int kPotentialGridValues = kPotentialAnglePoints * kPotentialDistancePoints;
inline constexpr int kPotentialSpecials = 3;  // the three not-visible states (Section 3.3)
// Foraging grid, mating grid with a face visible (selector 0), mating grid with only a tail LED (selector 1),
// the foraging potential's three special states, the mating potential's three.
inline constexpr int kPotentialValues = 3 * kPotentialGridValues + 2 * kPotentialSpecials;

// ReplayRobot::flags.
namespace replay_flag {
inline constexpr std::uint8_t controlled = 1U << 0;     // an agent controlled the robot (else it stood idle)
inline constexpr std::uint8_t tail_led = 1U << 1;       // tail LED on after the step
inline constexpr std::uint8_t magnet = 1U << 2;         // magnet on during the step (the foraging module ran)
inline constexpr std::uint8_t mating_module = 1U << 3;  // the mating module ran (else foraging)
inline constexpr std::uint8_t invitation = 1U << 4;     // the mating action (0, 0): a mating invitation
inline constexpr std::uint8_t capture = 1U << 5;        // a battery pack captured
inline constexpr std::uint8_t reproductive = 1U << 6;   // a mating for which ReprodCond() held for this agent
inline constexpr std::uint8_t death = 1U << 7;          // the agent's energy fell below 0 in this step
}  // namespace replay_flag

// ReplayRobot::sightings: which targets the camera reports after the step.
namespace replay_sighting {
inline constexpr std::uint8_t battery = 1U << 0;
inline constexpr std::uint8_t tail_led = 1U << 1;
inline constexpr std::uint8_t face = 1U << 2;
}  // namespace replay_sighting

// ReplayRobot::state: the module's state s' after the step is continuous with this selector (foraging: 0;
// mating: 0 face, 1 tail LED), or special state k (a not-visible state) when kSpecialStateBit is set.
inline constexpr std::uint8_t kSpecialStateBit = 0x80;
inline constexpr std::uint32_t kIdleLifetime = 0xFFFFFFFFU;

// One robot in one frame.
struct ReplayRobot {
  float x = 0.0F;        // m
  float y = 0.0F;        // m
  float heading = 0.0F;  // rad, counter-clockwise from the x axis
  float energy = 0.0F;   // the controlling agent's energy after the step; NaN when the scheduler did not report it
  std::uint32_t lifetime = kIdleLifetime;  // index into the header's lifetimes
  std::uint8_t flags = 0;                  // replay_flag bits
  std::uint8_t action = 0;                 // index into the running module's action set (task.*_action_K)
  std::uint8_t round = 0;                  // time-sharing round i (Algorithm 1 line 8), 1..N_ts
  std::int8_t partner = -1;                // the robot it mated with in this step, or -1
  std::uint8_t sightings = 0;              // replay_sighting bits
  std::uint8_t state = 0;                  // selector or kSpecialStateBit | special
  std::uint16_t time_sharing = 0;          // the robot's K-th time-sharing of the generation, 1-based
  std::array<float, 2> state_value{};      // the continuous state (normalized angle, normalized distance)
  float phi = 0.0F;                        // the genotype's potential Phi(s') of that module (Eq. 9)
  std::array<float, 2> battery{};          // the closest battery as reported: angle (rad), distance (m)
  std::array<float, 2> tail{};             // the closest tail LED
  std::array<float, 2> face{};             // the closest face

  bool operator==(const ReplayRobot&) const = default;
};

// Byte offsets inside the 64-byte record, also written into the header for other readers.
struct ReplayField {
  const char* name;
  int offset;
  const char* type;
};
inline constexpr int kReplayRobotBytes = 64;
inline constexpr std::array<ReplayField, 21> kRobotFields{{
    {"x", 0, "f32"},           {"y", 4, "f32"},           {"heading", 8, "f32"},       {"energy", 12, "f32"},
    {"lifetime", 16, "u32"},   {"flags", 20, "u8"},       {"action", 21, "u8"},        {"round", 22, "u8"},
    {"partner", 23, "i8"},     {"sightings", 24, "u8"},   {"state", 25, "u8"},         {"time_sharing", 26, "u16"},
    {"state_angle", 28, "f32"}, {"state_distance", 32, "f32"}, {"phi", 36, "f32"},
    {"battery_angle", 40, "f32"}, {"battery_distance", 44, "f32"}, {"tail_angle", 48, "f32"},
    {"tail_distance", 52, "f32"}, {"face_angle", 56, "f32"},  {"face_distance", 60, "f32"},
}};

// One lifetime seen in the replay: an agent of a robot in one generation, with the genes the viewer shows.
struct ReplayLifetime {
  int robot = 0;
  int agent = 0;       // index in the robot's subpopulation
  int generation = 0;  // 1-based, as in generations.csv
  double alpha = 0.0;
  double gamma = 0.0;
  double lambda = 0.0;
  double tau = 0.0;
  std::vector<double> w;         // the selector's weights (Section 3.4)
  std::vector<float> potential;  // kPotentialValues values (see kPotentialValues)
};

// Event totals over all robots and frames (each robot's own: a mating appears in both partners' records).
struct ReplayEvents {
  std::int64_t captures = 0;
  std::int64_t invitations = 0;
  std::int64_t matings = 0;
  std::int64_t reproductive_matings = 0;
  std::int64_t deaths = 0;
};

// A replay in memory.
struct ReplayData {
  int robots = 0;
  int batteries = 0;
  std::vector<std::uint32_t> steps;   // per frame: the run's world step (0-based)
  std::vector<ReplayRobot> robot_frames;  // frames x robots, frame by frame
  std::vector<float> packs;               // frames x batteries x (x, y)
  std::vector<ReplayLifetime> lifetimes;
  nlohmann::ordered_json info = nlohmann::ordered_json::object();  // program, source, stretch, config, ...

  [[nodiscard]] std::size_t frames() const noexcept { return steps.size(); }
  [[nodiscard]] const ReplayRobot& robot(std::size_t frame, int r) const {
    return robot_frames[frame * static_cast<std::size_t>(robots) + static_cast<std::size_t>(r)];
  }
  [[nodiscard]] Vec2 pack(std::size_t frame, int b) const {
    const std::size_t i = 2 * (frame * static_cast<std::size_t>(batteries) + static_cast<std::size_t>(b));
    return {packs[i], packs[i + 1]};
  }
};

[[nodiscard]] inline int replay_frame_bytes(int robots, int batteries) noexcept {
  return 4 + 8 * batteries + kReplayRobotBytes * robots;
}

[[nodiscard]] inline ReplayEvents count_events(const ReplayData& d) noexcept {
  ReplayEvents e;
  for (const ReplayRobot& r : d.robot_frames) {
    e.captures += (r.flags & replay_flag::capture) != 0 ? 1 : 0;
    e.invitations += (r.flags & replay_flag::invitation) != 0 ? 1 : 0;
    e.matings += r.partner >= 0 ? 1 : 0;
    e.reproductive_matings += (r.flags & replay_flag::reproductive) != 0 ? 1 : 0;
    e.deaths += (r.flags & replay_flag::death) != 0 ? 1 : 0;
  }
  return e;
}

namespace detail {

// The header keys encode_replay computes; ReplayData::info holds the others.
inline constexpr std::array<std::string_view, 11> kComputedHeaderKeys{
    "format", "version", "frames", "robots", "batteries", "frame_bytes", "robot_bytes", "robot_fields",
    "potential_grid", "lifetimes", "events"};

inline bool computed_header_key(std::string_view key) noexcept {
  for (const std::string_view k : kComputedHeaderKeys) {
    if (k == key) return true;
  }
  return false;
}

// Writes little-endian values at a cursor into a buffer the caller has sized.
struct ByteWriter {
  char* p;
  void u32(std::uint32_t v) noexcept {
    for (int k = 0; k < 4; ++k) *p++ = static_cast<char>((v >> (8 * k)) & 0xFFU);
  }
  void u16(std::uint16_t v) noexcept {
    *p++ = static_cast<char>(v & 0xFFU);
    *p++ = static_cast<char>((v >> 8) & 0xFFU);
  }
  void u8(std::uint8_t v) noexcept { *p++ = static_cast<char>(v); }
  void f32(float v) noexcept { u32(std::bit_cast<std::uint32_t>(v)); }
};

// Reads little-endian values from a byte range whose length the caller has checked.
struct ByteReader {
  const unsigned char* p;
  std::uint32_t u32() noexcept {
    const std::uint32_t v = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                            (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
    p += 4;
    return v;
  }
  std::uint16_t u16() noexcept {
    const auto v = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
    p += 2;
    return v;
  }
  std::uint8_t u8() noexcept { return *p++; }
  float f32() noexcept { return std::bit_cast<float>(u32()); }
};

inline nlohmann::ordered_json events_json(const ReplayEvents& e) {
  return {{"captures", e.captures}, {"invitations", e.invitations}, {"matings", e.matings},
          {"reproductive_matings", e.reproductive_matings}, {"deaths", e.deaths}};
}

}  // namespace detail

// The file's bytes. Throws ReplayError when the data is inconsistent (sizes, lifetime indices).
[[nodiscard]] inline std::string encode_replay(const ReplayData& d) {
  const std::size_t frames = d.frames();
  if (d.robots < 1 || d.batteries < 0 || d.robot_frames.size() != frames * static_cast<std::size_t>(d.robots) ||
      d.packs.size() != 2 * frames * static_cast<std::size_t>(d.batteries)) {
    throw ReplayError("replay: inconsistent frame data");
  }
  for (const ReplayRobot& r : d.robot_frames) {
    if (r.lifetime != kIdleLifetime && r.lifetime >= d.lifetimes.size()) {
      throw ReplayError("replay: a frame refers to lifetime " + std::to_string(r.lifetime) + " of " +
                        std::to_string(d.lifetimes.size()));
    }
  }
  const int frame_bytes = replay_frame_bytes(d.robots, d.batteries);

  nlohmann::ordered_json h;
  h["format"] = "embevo-replay";
  h["version"] = kReplayVersion;
  h["frames"] = frames;
  h["robots"] = d.robots;
  h["batteries"] = d.batteries;
  h["frame_bytes"] = frame_bytes;
  h["robot_bytes"] = kReplayRobotBytes;
  auto& fields = h["robot_fields"] = nlohmann::ordered_json::array();
  for (const ReplayField& f : kRobotFields) {
    fields.push_back({{"name", f.name}, {"offset", f.offset}, {"type", f.type}});
  }
  h["potential_grid"] = {{"angle_points", kPotentialAnglePoints}, {"distance_points", kPotentialDistancePoints},
                         {"specials", kPotentialSpecials}, {"values", kPotentialValues}};
  auto& lifetimes = h["lifetimes"] = nlohmann::ordered_json::array();
  for (const ReplayLifetime& l : d.lifetimes) {
    if (l.potential.size() != static_cast<std::size_t>(kPotentialValues)) {
      throw ReplayError("replay: a lifetime has " + std::to_string(l.potential.size()) +
                        " potential values, expected " + std::to_string(kPotentialValues));
    }
    lifetimes.push_back({{"robot", l.robot}, {"agent", l.agent}, {"generation", l.generation}, {"alpha", l.alpha},
                         {"gamma", l.gamma}, {"lambda", l.lambda}, {"tau", l.tau}, {"w", l.w}});
  }
  h["events"] = detail::events_json(count_events(d));
  for (const auto& [key, value] : d.info.items()) {
    if (detail::computed_header_key(key)) throw ReplayError("replay: info may not set the header key \"" + key + "\"");
    h[key] = value;
  }

  std::string out(kReplayMagic);
  out += h.dump();
  // The body starts at a multiple of 4 bytes (after the header line's newline), so that a reader may view it
  // as float32 arrays.
  while ((out.size() + 1) % 4 != 0) out.push_back(' ');
  out.push_back('\n');
  const std::size_t body = out.size();
  out.resize(body + frames * static_cast<std::size_t>(frame_bytes) + d.lifetimes.size() * kPotentialValues * 4);
  detail::ByteWriter w{out.data() + body};
  for (std::size_t f = 0; f < frames; ++f) {
    w.u32(d.steps[f]);
    for (int b = 0; b < d.batteries; ++b) {
      const Vec2 p = d.pack(f, b);
      w.f32(static_cast<float>(p.x));
      w.f32(static_cast<float>(p.y));
    }
    for (int r = 0; r < d.robots; ++r) {
      const ReplayRobot& x = d.robot(f, r);
      for (const float v : {x.x, x.y, x.heading, x.energy}) w.f32(v);
      w.u32(x.lifetime);
      for (const std::uint8_t v :
           {x.flags, x.action, x.round, static_cast<std::uint8_t>(x.partner), x.sightings, x.state}) {
        w.u8(v);
      }
      w.u16(x.time_sharing);
      for (const float v : {x.state_value[0], x.state_value[1], x.phi, x.battery[0], x.battery[1], x.tail[0], x.tail[1],
                            x.face[0], x.face[1]}) {
        w.f32(v);
      }
    }
  }
  for (const ReplayLifetime& l : d.lifetimes) {
    for (const float v : l.potential) w.f32(v);
  }
  return out;
}

// Reads a replay file's bytes. Throws ReplayError with one line saying what is wrong: not a replay, a header
// that is not JSON or lacks a key, another version, or a body shorter or longer than the header says.
[[nodiscard]] inline ReplayData decode_replay(std::string_view bytes) {
  if (bytes.substr(0, kReplayMagic.size()) != kReplayMagic) {
    throw ReplayError("not an embevo replay (the file does not start with \"embevo-replay\")");
  }
  const std::size_t header_end = bytes.find('\n', kReplayMagic.size());
  if (header_end == std::string_view::npos) throw ReplayError("truncated replay: the header line has no end");
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(bytes.substr(kReplayMagic.size(), header_end - kReplayMagic.size()));
  } catch (const nlohmann::json::parse_error& e) {
    throw ReplayError(std::string("malformed replay header (") + e.what() + ")");
  }
  ReplayData d;
  std::size_t frames = 0;
  std::size_t lifetime_count = 0;
  try {
    if (h.at("format").get<std::string>() != "embevo-replay") throw ReplayError("not an embevo replay header");
    const int version = h.at("version").get<int>();
    if (version != kReplayVersion) {
      throw ReplayError("replay version " + std::to_string(version) + ", this reader knows version " +
                        std::to_string(kReplayVersion));
    }
    frames = h.at("frames").get<std::size_t>();
    d.robots = h.at("robots").get<int>();
    d.batteries = h.at("batteries").get<int>();
    if (d.robots < 1 || d.batteries < 0 ||
        h.at("frame_bytes").get<int>() != replay_frame_bytes(d.robots, d.batteries) ||
        h.at("robot_bytes").get<int>() != kReplayRobotBytes ||
        h.at("potential_grid").at("values").get<int>() != kPotentialValues) {
      throw ReplayError("replay header: sizes do not match version " + std::to_string(kReplayVersion));
    }
    for (const auto& l : h.at("lifetimes")) {
      ReplayLifetime x;
      x.robot = l.at("robot").get<int>();
      x.agent = l.at("agent").get<int>();
      x.generation = l.at("generation").get<int>();
      x.alpha = l.at("alpha").get<double>();
      x.gamma = l.at("gamma").get<double>();
      x.lambda = l.at("lambda").get<double>();
      x.tau = l.at("tau").get<double>();
      x.w = l.at("w").get<std::vector<double>>();
      d.lifetimes.push_back(std::move(x));
    }
    lifetime_count = d.lifetimes.size();
    for (const auto& [key, value] : h.items()) {
      if (!detail::computed_header_key(key)) d.info[key] = value;
    }
  } catch (const nlohmann::json::exception& e) {
    throw ReplayError(std::string("malformed replay header (") + e.what() + ")");
  }
  const std::size_t body = header_end + 1;
  const std::size_t frame_bytes = static_cast<std::size_t>(replay_frame_bytes(d.robots, d.batteries));
  const std::size_t expected = body + frames * frame_bytes + lifetime_count * kPotentialValues * 4;
  if (bytes.size() != expected) {
    throw ReplayError(std::string(bytes.size() < expected ? "truncated" : "oversized") + " replay: the header gives " +
                      std::to_string(expected) + " bytes, the file has " + std::to_string(bytes.size()));
  }
  detail::ByteReader in{reinterpret_cast<const unsigned char*>(bytes.data()) + body};
  d.steps.reserve(frames);
  d.robot_frames.reserve(frames * static_cast<std::size_t>(d.robots));
  d.packs.reserve(2 * frames * static_cast<std::size_t>(d.batteries));
  for (std::size_t f = 0; f < frames; ++f) {
    d.steps.push_back(in.u32());
    for (int b = 0; b < 2 * d.batteries; ++b) d.packs.push_back(in.f32());
    for (int r = 0; r < d.robots; ++r) {
      ReplayRobot x;
      x.x = in.f32();
      x.y = in.f32();
      x.heading = in.f32();
      x.energy = in.f32();
      x.lifetime = in.u32();
      x.flags = in.u8();
      x.action = in.u8();
      x.round = in.u8();
      x.partner = static_cast<std::int8_t>(in.u8());
      x.sightings = in.u8();
      x.state = in.u8();
      x.time_sharing = in.u16();
      x.state_value = {in.f32(), in.f32()};
      x.phi = in.f32();
      x.battery = {in.f32(), in.f32()};
      x.tail = {in.f32(), in.f32()};
      x.face = {in.f32(), in.f32()};
      if (x.lifetime != kIdleLifetime && x.lifetime >= lifetime_count) {
        throw ReplayError("malformed replay: frame " + std::to_string(f) + " refers to lifetime " +
                          std::to_string(x.lifetime) + " of " + std::to_string(lifetime_count));
      }
      d.robot_frames.push_back(x);
    }
  }
  for (ReplayLifetime& l : d.lifetimes) {
    l.potential.resize(kPotentialValues);
    for (float& v : l.potential) v = in.f32();
  }
  return d;
}

}  // namespace survival
