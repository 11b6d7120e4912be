// The --record flags (examples/survival/replay/replay_request.hpp): what each sets, the stretch they settle on,
// and one error naming the flag for every bad combination or value.
#include "survival/replay/replay_request.hpp"

#include "survival/config/survival_config.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

using namespace survival;

namespace {

// Feeds (flag, value) pairs to parse_replay_flag as parse_command_line's hook would; returns whether every
// flag was consumed.
bool feed(ReplayRequest& r, const std::vector<std::pair<std::string, std::string>>& flags,
          ReplayProgram program = ReplayProgram::survival) {
  bool all = true;
  for (const auto& [flag, text] : flags) {
    const std::string copy = text;
    all = parse_replay_flag(flag, [&] { return copy; }, r, program) && all;
  }
  return all;
}

SurvivalConfig small_config() {
  SurvivalConfig c;
  c.run.runs = 3;
  c.evolution.generations = 10;
  c.evolution.num_virtual_agents = 5;  // N_va x N_ts = 15 time-sharings per generation
  return c;
}

std::string error_of(std::vector<std::pair<std::string, std::string>> flags,
                     ReplayProgram program = ReplayProgram::survival) {
  try {
    ReplayRequest r;
    feed(r, flags, program);
    check_replay_request(r, small_config(), program, {"embodied"}, 4);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("no --record: nothing to record") {
  ReplayRequest r;
  CHECK_FALSE(feed(r, {{"--generations", "3"}}));  // not a replay flag: left to the program
  check_replay_request(r, small_config(), ReplayProgram::survival, {"embodied"});
  CHECK_FALSE(r.enabled());
}

TEST_CASE("--record alone: the last 1200 steps of run 0 of the first scheme") {
  ReplayRequest r;
  REQUIRE(feed(r, {{"--record", "out/a.replay"}}));
  check_replay_request(r, small_config(), ReplayProgram::survival, {"centralized", "embodied"});
  CHECK(r.enabled());
  CHECK(r.file == "out/a.replay");
  CHECK(r.run == 0);
  CHECK(r.selection == "centralized");
  CHECK(r.stretch.kind == ReplayStretch::Kind::last_steps);
  CHECK(r.stretch.steps == 1200);
  CHECK(stretch_json(r.stretch) == nlohmann::ordered_json{{"kind", "last_steps"}, {"steps", 1200}});
}

TEST_CASE("the three stretches") {
  SECTION("the last N steps of run K") {
    ReplayRequest r;
    REQUIRE(feed(r, {{"--record", "f"}, {"--record-last", "300"}, {"--record-run", "2"}}));
    check_replay_request(r, small_config(), ReplayProgram::survival, {"embodied"});
    CHECK(r.stretch.kind == ReplayStretch::Kind::last_steps);
    CHECK(r.stretch.steps == 300);
    CHECK(r.run == 2);
  }
  SECTION("a generation of a robot, whole or one time-sharing") {
    ReplayRequest r;
    REQUIRE(feed(r, {{"--record", "f"}, {"--record-generation", "10"}, {"--record-robot", "3"},
                     {"--record-time-sharing", "15"}}));
    check_replay_request(r, small_config(), ReplayProgram::survival, {"embodied", "centralized"});
    CHECK(r.stretch.kind == ReplayStretch::Kind::generation);
    CHECK(r.stretch.generation == 10);
    CHECK(r.stretch.robot == 3);
    CHECK(r.stretch.time_sharing == 15);
    CHECK(stretch_json(r.stretch)["kind"] == "generation");
    ReplayRequest whole;
    REQUIRE(feed(whole, {{"--record", "f"}, {"--record-generation", "1"}}));
    check_replay_request(whole, small_config(), ReplayProgram::survival, {"embodied"});
    CHECK(whole.stretch.kind == ReplayStretch::Kind::generation);
    CHECK(whole.stretch.time_sharing == 0);
    CHECK(whole.stretch.robot == 0);
  }
  SECTION("one agent's lifetime") {
    ReplayRequest r;
    REQUIRE(feed(r, {{"--record", "f"}, {"--record-generation", "4"}, {"--record-agent", "4"},
                     {"--record-selection", "centralized"}}));
    check_replay_request(r, small_config(), ReplayProgram::survival, {"embodied", "centralized"});
    CHECK(r.stretch.kind == ReplayStretch::Kind::lifetime);
    CHECK(r.stretch.agent == 4);
    CHECK(r.selection == "centralized");
    CHECK(stretch_json(r.stretch) ==
          nlohmann::ordered_json{{"kind", "lifetime"}, {"generation", 4}, {"robot", 0}, {"agent", 4}});
  }
  SECTION("transfer: one test lifetime") {
    ReplayRequest r;
    REQUIRE(feed(r, {{"--record", "f"}, {"--record-trial", "3"}, {"--record-shaping", "off"}}, ReplayProgram::transfer));
    check_replay_request(r, small_config(), ReplayProgram::transfer, {}, 4);
    CHECK(r.trial == 3);
    CHECK_FALSE(r.shaping);
  }
}

TEST_CASE("bad --record flags: one error naming the flag") {
  const auto names = [](const std::string& e, const std::string& what) {
    INFO(e);
    return e.rfind(what, 0) == 0;
  };
  CHECK(names(error_of({{"--record-last", "5"}}), "--record-last: needs --record FILE"));
  CHECK(names(error_of({{"--record", ""}}), "--record: expected a file name"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-last", "0"}}), "--record-last: expected an integer in [1,"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-last", "12x"}}), "--record-last: expected an integer"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-run", "3"}}), "--record-run: run 3 does not exist (3 run(s))"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-selection", "both"}}), "--record-selection: expected embodied or"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-selection", "centralized"}}),
              "--record-selection: centralized is not among"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-robot", "1"}}), "--record-robot: needs --record-generation"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-agent", "1"}}), "--record-agent: needs --record-generation"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-time-sharing", "1"}}),
              "--record-time-sharing: needs --record-generation"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "2"}, {"--record-last", "9"}}),
              "--record-last: expected either"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "2"}, {"--record-agent", "1"},
                        {"--record-time-sharing", "1"}}),
              "--record-agent: expected either --record-time-sharing or --record-agent"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "11"}}),
              "--record-generation: generation 11 is after the run's last (10)"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "0"}}), "--record-generation: expected an integer"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "1"}, {"--record-robot", "4"}}),
              "--record-robot: robot 4 does not exist (4 robots"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "1"}, {"--record-agent", "5"}}),
              "--record-agent: agent 5 does not exist (5 agents"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-generation", "1"}, {"--record-time-sharing", "16"}}),
              "--record-time-sharing: a generation has at most N_va x N_ts = 15"));
  // Each program has its own flags.
  CHECK(names(error_of({{"--record", "f"}, {"--record-trial", "1"}}), "unknown option \"--record-trial\""));
  CHECK(names(error_of({{"--record", "f"}, {"--record-last", "1"}}, ReplayProgram::transfer),
              "unknown option \"--record-last\""));
  CHECK(names(error_of({{"--record", "f"}, {"--record-trial", "4"}}, ReplayProgram::transfer),
              "--record-trial: trial 4 does not exist (4 trial(s))"));
  CHECK(names(error_of({{"--record", "f"}, {"--record-shaping", "yes"}}, ReplayProgram::transfer),
              "--record-shaping: expected on or off"));
  CHECK(names(error_of({{"--record-trial", "1"}}, ReplayProgram::transfer), "--record-trial: needs --record FILE"));
}
