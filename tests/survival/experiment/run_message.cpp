// A finished run as one message (examples/survival/experiment/run_message.hpp): the bytes by hand, the round
// trip, and damaged messages refused.
#include "survival/experiment/run_message.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

using namespace survival;
using namespace survival::mpi;

TEST_CASE("run message: little-endian lengths and the bytes, by hand", "[run_message]") {
  FinishedRun run;
  run.index = 3;
  run.agent_steps = 258;  // 0x0102
  run.files = {{"a", "xy"}};
  const std::string bytes = pack(run);
  std::string expected;
  expected += std::string("\x03\0\0\0\0\0\0\0", 8);  // index
  expected += std::string("\x02\x01\0\0\0\0\0\0", 8);  // agent-steps
  expected += std::string("\x01\0\0\0\0\0\0\0", 8);  // one file
  expected += std::string("\x01\0\0\0\0\0\0\0", 8) + "a";
  expected += std::string("\x02\0\0\0\0\0\0\0", 8) + "xy";
  CHECK(bytes == expected);
}

TEST_CASE("run message: round trip, empty and binary contents included", "[run_message]") {
  FinishedRun run;
  run.index = 41;
  run.agent_steps = 123456789012LL;
  run.files = {{"populations/embodied_run000_gen0001.json", "{\"a\": 1}\n"},
               {"runs/embodied_run000.csv", std::string("with\0nul", 8)},
               {"runs/empty", ""}};
  const FinishedRun back = unpack(pack(run));
  CHECK(back.index == 41);
  CHECK(back.agent_steps == 123456789012LL);
  REQUIRE(back.files.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(back.files[i].path == run.files[i].path);
    CHECK(back.files[i].content == run.files[i].content);
  }
}

TEST_CASE("run message: a truncated or overlong message is refused", "[run_message]") {
  FinishedRun run;
  run.files = {{"runs/x.json", "content"}};
  const std::string bytes = pack(run);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    INFO("cut at " << cut);
    CHECK_THROWS_AS(unpack(bytes.substr(0, cut)), std::runtime_error);
  }
  CHECK_THROWS_AS(unpack(bytes + "z"), std::runtime_error);
  std::string huge = bytes;
  huge[24 + 8 + 11] = '\x7f';  // the content's length byte 0: far beyond the message
  CHECK_THROWS_AS(unpack(huge), std::runtime_error);
}
