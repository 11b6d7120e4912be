// The replay file (examples/survival/replay/replay_format.hpp, docs/OUTPUTS.md "Replays"): its byte layout read
// by hand, the round trip, the header's sizes and event totals, and one clear error for every kind of bad file.
#include "survival/replay/replay_format.hpp"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

using namespace survival;

namespace {

// 2 robots, 3 packs, 2 frames, 1 lifetime, with known events:
//   frame 0: robot 0 captures; robot 1 sends an invitation
//   frame 1: both mate with each other, robot 0's is reproductive, robot 1 sends an invitation and dies
ReplayData sample() {
  ReplayData d;
  d.robots = 2;
  d.batteries = 3;
  d.steps = {41, 42};
  for (int f = 0; f < 2; ++f) {
    for (int b = 0; b < 3; ++b) {
      d.packs.push_back(0.5F + static_cast<float>(b) + 0.25F * static_cast<float>(f));
      d.packs.push_back(1.5F - 0.125F * static_cast<float>(b));
    }
  }
  ReplayRobot a;
  a.x = 1.25F;
  a.y = 0.75F;
  a.heading = -0.5F;
  a.energy = 321.5F;
  a.lifetime = 0;
  a.flags = replay_flag::controlled | replay_flag::magnet | replay_flag::capture | replay_flag::tail_led;
  a.action = 3;
  a.round = 2;
  a.partner = -1;
  a.sightings = replay_sighting::battery;
  a.state = 0;
  a.time_sharing = 7;
  a.state_value = {0.25F, 0.5F};
  a.phi = -0.125F;
  a.battery = {0.1F, 0.6F};
  ReplayRobot b;
  b.x = 2.0F;
  b.lifetime = kIdleLifetime;  // the format does not tie flags to a lifetime; the recorder does
  b.flags = replay_flag::invitation;
  b.state = kSpecialStateBit | 2;
  b.sightings = replay_sighting::face | replay_sighting::tail_led;
  b.face = {-0.2F, 0.3F};
  b.tail = {0.4F, 0.9F};
  d.robot_frames = {a, b};
  ReplayRobot a1 = a;
  a1.flags = replay_flag::controlled | replay_flag::mating_module | replay_flag::reproductive;
  a1.partner = 1;
  ReplayRobot b1 = b;
  b1.flags = replay_flag::invitation | replay_flag::death;
  b1.partner = 0;
  b1.energy = std::numeric_limits<float>::quiet_NaN();
  d.robot_frames.push_back(a1);
  d.robot_frames.push_back(b1);
  ReplayLifetime l;
  l.robot = 0;
  l.agent = 5;
  l.generation = 12;
  l.alpha = 0.1;
  l.gamma = 0.9;
  l.lambda = 0.3;
  l.tau = 0.0;
  l.w = {1, 2, 3, 4, 5};
  for (int k = 0; k < kPotentialValues; ++k) l.potential.push_back(static_cast<float>(k) * 0.5F);
  d.lifetimes.push_back(l);
  d.info["program"] = "test";
  return d;
}

std::uint32_t u32_at(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(k)]);
  return v;
}
float f32_at(const std::string& s, std::size_t at) { return std::bit_cast<float>(u32_at(s, at)); }

std::size_t body_start(const std::string& s) { return s.find('\n', kReplayMagic.size()) + 1; }

nlohmann::json header_of(const std::string& s) {
  const std::size_t start = kReplayMagic.size();
  return nlohmann::json::parse(s.substr(start, s.find('\n', start) - start));
}

std::string error_of(const std::string& bytes) {
  try {
    (void)decode_replay(bytes);
  } catch (const ReplayError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("replay sizes: 4 bytes of step, 8 per pack and 64 per robot in every frame") {
  CHECK(replay_frame_bytes(2, 3) == 4 + 24 + 128);
  CHECK(replay_frame_bytes(4, 8) == 324);  // the paper's arena
  CHECK(kPotentialValues == 3 * 31 * 13 + 6);
  // The field table is the record: consecutive, no overlap, 64 bytes in all.
  int end = 0;
  for (const auto& f : kRobotFields) {
    CHECK(f.offset == end);
    end += std::string(f.type) == "f32" || std::string(f.type) == "u32" ? 4 : std::string(f.type) == "u16" ? 2 : 1;
  }
  CHECK(end == kReplayRobotBytes);
}

TEST_CASE("the file: magic line, one JSON header line, a 4-byte aligned body of fixed records") {
  const ReplayData d = sample();
  const std::string s = encode_replay(d);
  REQUIRE(s.rfind("embevo-replay\n", 0) == 0);
  const std::size_t body = body_start(s);
  CHECK(body % 4 == 0);
  const nlohmann::json h = header_of(s);
  CHECK(h["format"] == "embevo-replay");
  CHECK(h["version"] == 1);
  CHECK(h["frames"] == 2);
  CHECK(h["robots"] == 2);
  CHECK(h["batteries"] == 3);
  CHECK(h["frame_bytes"] == 156);
  CHECK(h["program"] == "test");
  CHECK(h["lifetimes"].size() == 1);
  CHECK(h["lifetimes"][0]["agent"] == 5);
  CHECK(h["lifetimes"][0]["generation"] == 12);
  // Events counted by hand from sample(): 1 capture, 2 invitations, 2 matings (one per partner), 1 reproductive,
  // 1 death.
  CHECK(h["events"]["captures"] == 1);
  CHECK(h["events"]["invitations"] == 2);
  CHECK(h["events"]["matings"] == 2);
  CHECK(h["events"]["reproductive_matings"] == 1);
  CHECK(h["events"]["deaths"] == 1);
  CHECK(s.size() == body + 2 * 156 + kPotentialValues * 4);

  // Frame 1 read by hand at the documented offsets.
  const std::size_t f1 = body + 156;
  CHECK(u32_at(s, f1) == 42);
  CHECK(f32_at(s, f1 + 4) == 0.75F);   // pack 0 x in frame 1: 0.5 + 0.25
  CHECK(f32_at(s, f1 + 4 + 8 * 2 + 4) == 1.25F);  // pack 2 y: 1.5 - 0.25
  const std::size_t r0 = f1 + 4 + 24;
  CHECK(f32_at(s, r0 + 0) == 1.25F);
  CHECK(f32_at(s, r0 + 4) == 0.75F);
  CHECK(f32_at(s, r0 + 8) == -0.5F);
  CHECK(f32_at(s, r0 + 12) == 321.5F);
  CHECK(u32_at(s, r0 + 16) == 0);
  CHECK(static_cast<unsigned char>(s[r0 + 20]) ==
        (replay_flag::controlled | replay_flag::mating_module | replay_flag::reproductive));
  CHECK(static_cast<unsigned char>(s[r0 + 21]) == 3);  // action
  CHECK(static_cast<unsigned char>(s[r0 + 22]) == 2);  // round
  CHECK(static_cast<signed char>(s[r0 + 23]) == 1);    // partner
  CHECK(static_cast<unsigned char>(s[r0 + 26]) == 7);  // time-sharing, low byte
  CHECK(static_cast<unsigned char>(s[r0 + 27]) == 0);
  CHECK(f32_at(s, r0 + 28) == 0.25F);
  CHECK(f32_at(s, r0 + 36) == -0.125F);
  CHECK(f32_at(s, r0 + 40) == 0.1F);
  const std::size_t r1 = r0 + 64;
  CHECK(u32_at(s, r1 + 16) == kIdleLifetime);
  CHECK(std::isnan(f32_at(s, r1 + 12)));
  CHECK(static_cast<unsigned char>(s[r1 + 25]) == (kSpecialStateBit | 2));
  CHECK(f32_at(s, r1 + 56) == -0.2F);  // face angle
  CHECK(f32_at(s, r1 + 52) == 0.9F);   // tail distance
  // The potentials follow the frames.
  CHECK(f32_at(s, body + 2 * 156 + 4 * 10) == 5.0F);
}

TEST_CASE("a replay reads back as written") {
  const ReplayData d = sample();
  const ReplayData back = decode_replay(encode_replay(d));
  CHECK(back.robots == 2);
  CHECK(back.batteries == 3);
  CHECK(back.steps == d.steps);
  CHECK(back.packs == d.packs);
  REQUIRE(back.robot_frames.size() == 4);
  CHECK(back.robot_frames[0] == d.robot_frames[0]);
  CHECK(back.robot_frames[1] == d.robot_frames[1]);
  CHECK(back.robot_frames[2] == d.robot_frames[2]);
  CHECK(std::isnan(back.robot_frames[3].energy));  // NaN != NaN: compared apart
  CHECK(back.robot_frames[3].flags == d.robot_frames[3].flags);
  CHECK(back.robot(1, 1).partner == 0);
  CHECK(back.pack(1, 2).y == Approx(1.25));
  REQUIRE(back.lifetimes.size() == 1);
  CHECK(back.lifetimes[0].w == d.lifetimes[0].w);
  CHECK(back.lifetimes[0].potential == d.lifetimes[0].potential);
  CHECK(back.info["program"] == "test");
  CHECK_FALSE(back.info.contains("frames"));  // computed keys are not info
  CHECK(encode_replay(back).size() == encode_replay(d).size());
}

TEST_CASE("a replay of no frames is a valid file") {
  ReplayData d;
  d.robots = 4;
  d.batteries = 8;
  const ReplayData back = decode_replay(encode_replay(d));
  CHECK(back.frames() == 0);
  CHECK(back.robots == 4);
}

TEST_CASE("bad replays fail with one line saying what is wrong") {
  const std::string good = encode_replay(sample());
  CHECK(error_of(good).empty());
  CHECK(error_of("").find("not an embevo replay") != std::string::npos);
  CHECK(error_of("PK\x03\x04 a zip file").find("not an embevo replay") != std::string::npos);
  CHECK(error_of(good.substr(0, good.size() - 1)).find("truncated replay") != std::string::npos);
  CHECK(error_of(good.substr(0, body_start(good) + 10)).find("truncated replay") != std::string::npos);
  CHECK(error_of(good.substr(0, 30)).find("truncated replay: the header line has no end") != std::string::npos);
  CHECK(error_of(good + "x").find("oversized replay") != std::string::npos);
  CHECK(error_of(std::string(kReplayMagic) + "{not json}\n").find("malformed replay header") != std::string::npos);
  CHECK(error_of(std::string(kReplayMagic) + "{\"format\": \"embevo-replay\"}\n").find("malformed replay header") !=
        std::string::npos);
  std::string v2 = good;
  const std::size_t at = v2.find("\"version\":1");
  REQUIRE(at != std::string::npos);
  v2[at + 10] = '2';
  CHECK(error_of(v2).find("replay version 2") != std::string::npos);
  // A frame that refers to a lifetime the header does not list.
  std::string bad_lifetime = good;
  const std::size_t r0 = body_start(good) + 4 + 24;
  bad_lifetime[r0 + 16] = 9;
  CHECK(error_of(bad_lifetime).find("refers to lifetime 9") != std::string::npos);
  for (const std::string& bad : {std::string(""), good.substr(0, good.size() - 1), good + "x"}) {
    const std::string e = error_of(bad);
    CHECK(e.find('\n') == std::string::npos);  // one line
  }
}

TEST_CASE("encode_replay refuses inconsistent data") {
  ReplayData d = sample();
  d.packs.pop_back();
  CHECK_THROWS_AS(encode_replay(d), ReplayError);
  d = sample();
  d.robot_frames[0].lifetime = 1;  // only lifetime 0 exists
  CHECK_THROWS_AS(encode_replay(d), ReplayError);
  d = sample();
  d.lifetimes[0].potential.pop_back();
  CHECK_THROWS_AS(encode_replay(d), ReplayError);
  d = sample();
  d.info["frames"] = 7;  // a key the encoder computes
  CHECK_THROWS_AS(encode_replay(d), ReplayError);
}
