// The --record flags (examples/survival/replay/replay_request.hpp), read as the programs read them: CLI11 options
// declared by define_program (experiment/program_options.hpp), then check_replay_options against the resolved
// configuration. What each flag sets, the stretch they settle on, one error naming the flag and what was
// expected for every bad combination or value, and the replay file's checks (which create nothing).
#include "survival/replay/replay_request.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/program_options.hpp"

#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using namespace survival;

namespace {

struct Parsed {
  ReplayRequest record;
  std::string error;  // "" when accepted
};

// `program` with `args` after a small configuration: 3 runs of 10 generations, 5 agents per robot (N_va x N_ts =
// 15 time-sharings per generation); transfer also 4 trials.
Parsed parse(const std::string& program, std::vector<std::string> args) {
  Parsed p;
  ProgramOptions o;
  CommandLine cli(program, program_description(program));
  define_program(program, cli, o);
  std::vector<std::string> all = {program, "--runs", "3", "--agents", "5"};
  if (program == "survival") {
    all.insert(all.end(), {"--generations", "10"});
  } else {
    all.insert(all.end(), {"--trials", "4"});
  }
  all.insert(all.end(), args.begin(), args.end());
  std::vector<const char*> argv;
  for (const auto& a : all) argv.push_back(a.c_str());
  try {
    if (!cli.parse(static_cast<int>(argv.size()), argv.data())) {
      p.error = "(printed the help)";
      return p;
    }
    const SurvivalConfig config = cli.resolve();
    check_replay_options(program, cli, o, config);
    p.record = o.record;
  } catch (const InputError& e) {
    p.error = e.what();
  }
  return p;
}

std::string error_of(const std::string& program, std::vector<std::string> args) {
  return parse(program, std::move(args)).error;
}

}  // namespace

TEST_CASE("no --record: nothing to record", "[replay_request]") {
  const Parsed p = parse("survival", {});
  REQUIRE(p.error.empty());
  CHECK_FALSE(p.record.enabled());
  CHECK(p.record.flags_given.empty());
}

TEST_CASE("--record alone: the last 1200 steps of run 0 of the first scheme", "[replay_request]") {
  const embevo_test::ScratchDir dir("replay-request-alone");
  const std::string file = (dir.path / "a.replay").string();
  const Parsed p = parse("survival", {"--selection", "both", "--record", file});
  REQUIRE(p.error.empty());
  CHECK(p.record.enabled());
  CHECK(p.record.file == file);
  CHECK(p.record.run == 0);
  CHECK(p.record.selection == "embodied");
  CHECK(p.record.stretch.kind == ReplayStretch::Kind::last_steps);
  CHECK(p.record.stretch.steps == 1200);
  CHECK(stretch_json(p.record.stretch) == nlohmann::ordered_json{{"kind", "last_steps"}, {"steps", 1200}});
  // Without --selection, the config's own scheme.
  CHECK(parse("survival", {"--config", dir.file("c.json", R"({"evolution": {"selection": "centralized"}})"), "--record",
                           file})
            .record.selection == "centralized");
  CHECK_FALSE(std::filesystem::exists(file));  // checked, not created
}

TEST_CASE("the three stretches", "[replay_request]") {
  const embevo_test::ScratchDir dir("replay-request-stretches");
  const std::string f = (dir.path / "f.replay").string();
  SECTION("the last N steps of run K") {
    const Parsed p = parse("survival", {"--record", f, "--record-last", "300", "--record-run", "2"});
    REQUIRE(p.error.empty());
    CHECK(p.record.stretch.kind == ReplayStretch::Kind::last_steps);
    CHECK(p.record.stretch.steps == 300);
    CHECK(p.record.run == 2);
    CHECK(p.record.flags_given == std::vector<std::string>{"--record", "--record-last", "--record-run"});
  }
  SECTION("a generation of a robot, whole or one time-sharing") {
    const Parsed p = parse("survival", {"--selection", "both", "--record", f, "--record-generation", "10",
                                        "--record-robot", "3", "--record-time-sharing", "15"});
    REQUIRE(p.error.empty());
    CHECK(p.record.stretch.kind == ReplayStretch::Kind::generation);
    CHECK(p.record.stretch.generation == 10);
    CHECK(p.record.stretch.robot == 3);
    CHECK(p.record.stretch.time_sharing == 15);
    CHECK(stretch_json(p.record.stretch)["kind"] == "generation");
    const Parsed whole = parse("survival", {"--record", f, "--record-generation", "1"});
    REQUIRE(whole.error.empty());
    CHECK(whole.record.stretch.kind == ReplayStretch::Kind::generation);
    CHECK(whole.record.stretch.time_sharing == 0);
    CHECK(whole.record.stretch.robot == 0);
  }
  SECTION("one agent's lifetime") {
    const Parsed p = parse("survival", {"--selection", "both", "--record", f, "--record-generation", "4",
                                        "--record-agent", "4", "--record-selection", "centralized"});
    REQUIRE(p.error.empty());
    CHECK(p.record.stretch.kind == ReplayStretch::Kind::lifetime);
    CHECK(p.record.stretch.agent == 4);
    CHECK(p.record.selection == "centralized");
    CHECK(stretch_json(p.record.stretch) ==
          nlohmann::ordered_json{{"kind", "lifetime"}, {"generation", 4}, {"robot", 0}, {"agent", 4}});
  }
  SECTION("transfer: one test lifetime") {
    const Parsed p = parse("transfer", {"--record", f, "--record-trial", "3", "--record-shaping", "off"});
    REQUIRE(p.error.empty());
    CHECK(p.record.trial == 3);
    CHECK_FALSE(p.record.shaping);
    CHECK(parse("transfer", {"--record", f}).record.shaping);
  }
}

TEST_CASE("bad --record flags: one error naming the flag and what was expected", "[replay_request]") {
  const embevo_test::ScratchDir dir("replay-request-bad");
  const std::string f = (dir.path / "f.replay").string();
  const auto s = [](std::vector<std::string> args) { return error_of("survival", std::move(args)); };
  const auto t = [](std::vector<std::string> args) { return error_of("transfer", std::move(args)); };
  CHECK(s({"--record-last", "5"}) ==
        "--record-last: expected --record FILE with it (it only says what a replay records), got no --record");
  CHECK(s({"--record-run", "0", "--record-agent", "1"}).rfind("--record-run: expected --record FILE", 0) == 0);
  CHECK(s({"--record", ""}) == "--record: expected a file name, got an empty string");
  CHECK(s({"--record", f, "--record-last", "0"}) == "--record-last: expected an integer in [1, 1000000000], got \"0\"");
  CHECK(s({"--record", f, "--record-last", "12x"}) ==
        "--record-last: expected an integer in [1, 1000000000], got \"12x\"");
  CHECK(s({"--record", f, "--record-run", "3"}) ==
        "--record-run: expected a run in [0, 2] (run.runs is 3), got 3: run 3 does not exist");
  CHECK(s({"--record", f, "--record-selection", "both"}) ==
        "--record-selection: expected one of embodied, centralized, got \"both\"");
  CHECK(s({"--record", f, "--record-selection", "centralized"}) ==
        "--record-selection: expected a scheme the program runs (embodied; see --selection), got centralized");
  for (const std::string flag : {"--record-robot", "--record-agent", "--record-time-sharing"}) {
    CHECK(s({"--record", f, flag, "1"}) ==
          flag + ": expected --record-generation G with it (it chooses within a generation), got none");
  }
  CHECK(s({"--record", f, "--record-generation", "2", "--record-last", "9"}) ==
        "--record-last: expected either --record-last or --record-generation, not both");
  CHECK(s({"--record", f, "--record-generation", "2", "--record-agent", "1", "--record-time-sharing", "1"}) ==
        "--record-agent: expected either --record-time-sharing or --record-agent, not both");
  CHECK(s({"--record", f, "--record-generation", "11"}) ==
        "--record-generation: expected a generation in [1, 10] (evolution.generations is 10), got 11: it is after "
        "the run's last");
  CHECK(s({"--record", f, "--record-generation", "0"}) ==
        "--record-generation: expected an integer in [1, 1000000000], got \"0\"");
  CHECK(s({"--record", f, "--record-generation", "1", "--record-robot", "4"}) ==
        "--record-robot: expected a robot in [0, 3] (robots is 4), got 4: robot 4 does not exist");
  CHECK(s({"--record", f, "--record-generation", "1", "--record-agent", "5"}) ==
        "--record-agent: expected an agent in [0, 4] (evolution.agents_per_robot is 5), got 5: agent 5 does not exist");
  CHECK(s({"--record", f, "--record-generation", "1", "--record-time-sharing", "16"}) ==
        "--record-time-sharing: expected at most N_va x N_ts = 15 (the time-sharings of a generation), got 16");
  CHECK(s({"--record", f, "--record", f}) == "--record: expected once, given 2 times");
  // Each program has its own flags.
  // (CLI11 lists the unexpected arguments, here the value too: "unexpected argument 1 --record-trial: ...")
  CHECK_THAT(s({"--record", f, "--record-trial", "1"}),
             Catch::StartsWith("unexpected argument") &&
                 Catch::EndsWith("--record-trial: expected only the options of --help"));
  CHECK_THAT(t({"--record", f, "--record-last", "1"}),
             Catch::StartsWith("unexpected argument") &&
                 Catch::EndsWith("--record-last: expected only the options of --help"));
  CHECK(t({"--record", f, "--record-trial", "4"}) ==
        "--record-trial: expected a trial in [0, 3] (--trials is 4), got 4: trial 4 does not exist");
  CHECK(t({"--record", f, "--record-shaping", "yes"}) == "--record-shaping: expected one of on, off, got \"yes\"");
  CHECK(t({"--record-trial", "1"}) ==
        "--record-trial: expected --record FILE with it (it only says what a replay records), got no --record");
  CHECK(std::filesystem::is_empty(dir.path));
}

TEST_CASE("the --record file is checked before anything is written", "[replay_request]") {
  const embevo_test::ScratchDir dir("replay-request-file");
  const std::string old = dir.file("old.replay", "embevo-replay\n");
  const std::string out = (dir.path / "out").string();
  const auto s = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--out", out});
    return error_of("survival", std::move(args));
  };
  // A new file, in a folder that exists or is still to be created (the --out folder among them).
  CHECK(s({"--record", (dir.path / "new.replay").string()}).empty());
  CHECK(s({"--record", (dir.path / "a" / "b" / "new.replay").string()}).empty());
  CHECK(s({"--record", out + "/run.replay"}).empty());
  // An existing file is replaced only with --force.
  CHECK(s({"--record", old}) == "--record: expected a new file for the replay, but \"" + old +
                                    "\" exists; choose another --record, or add --force to replace it");
  CHECK(s({"--record", old, "--force"}).empty());
  // A folder, the --out folder itself, a path through a file.
  CHECK(s({"--record", dir.path.string()}) ==
        "--record: expected a file name for the replay, got \"" + dir.path.string() + "\", which is a folder");
  CHECK(s({"--record", out}) ==
        "--record: expected a file for the replay, got \"" + out + "\", the --out folder itself");
  CHECK(s({"--record", old + "/x.replay"}) ==
        "--record: expected a file in a folder, but \"" + old + "\" in its path is not a folder");
  CHECK(s({"--record", old + "/a/x.replay"}) ==
        "--record: expected a file in a folder, but \"" + old + "\" in its path is not a folder");
  // Nothing was created.
  std::vector<std::string> entries;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) entries.push_back(e.path().filename().string());
  CHECK(entries == std::vector<std::string>{"old.replay"});
}
