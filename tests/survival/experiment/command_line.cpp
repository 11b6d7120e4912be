// The programs' command line (examples/survival/experiment/command_line.hpp, program_options.hpp): CLI11 with
// strict, range-checked values; a config file's keys win over the flags' defaults and lose to flags given; the
// issue's bad command lines and a generated set of 200+ over all six programs, each rejected in one line that
// names the flag and what was expected.
#include "survival/experiment/command_line.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/program_options.hpp"

#include "support/bad_command_lines.hpp"
#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <vector>

using namespace survival;

namespace {

struct Parsed {
  bool help = false;
  std::string error;  // the rejection ("" when parsed and resolved)
  SurvivalConfig config;
  ProgramOptions options;
  std::string out;
  bool quiet = false;
  bool force = false;
};

Parsed parse(const std::string& program, std::vector<std::string> args) {
  Parsed p;
  CommandLine cli(program, program_description(program));
  define_program(program, cli, p.options);
  args.insert(args.begin(), program);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    if (!cli.parse(static_cast<int>(argv.size()), argv.data())) {
      p.help = true;
      return p;
    }
    p.config = cli.resolve();
    check_replay_options(program, cli, p.options, p.config);
    p.out = cli.out().string();
    p.quiet = cli.quiet();
    p.force = cli.existing_output() == ExistingOutput::replace;
  } catch (const InputError& e) {
    p.error = e.what();
  }
  return p;
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("command line: a config file's keys win over the flags' defaults; flags given win over the file",
          "[command_line]") {
  const embevo_test::ScratchDir dir("cli-precedence");
  const std::string file = dir.file("c.json", R"({"evolution": {"generations": 100, "agents_per_robot": 9,
                                                   "selection": "centralized"}, "run": {"seed": 5, "runs": 3},
                                                   "robots": 3})");
  SECTION("no flags: every value is the file's (the issue's evolution.selection among them)") {
    const Parsed p = parse("survival", {"--config", file});
    REQUIRE(p.error.empty());
    CHECK(p.config.evolution.generations == 100);
    CHECK(p.config.evolution.num_virtual_agents == 9);
    CHECK(p.config.evolution.selection == embevo::SelectionScheme::centralized);
    CHECK(p.config.run.seed == 5);
    CHECK(p.config.run.runs == 3);
    CHECK(p.config.robots == 3);
    CHECK(p.options.selection.empty());  // --selection not given: survival runs the config's own scheme
    CHECK(p.out == "out");
    CHECK_FALSE(p.quiet);
    CHECK_FALSE(p.force);
  }
  SECTION("flags given override the file, whatever their order") {
    const Parsed p = parse("survival", {"--generations", "7", "--config", file, "--seed", "9", "--threads", "2",
                                        "--save-every", "0", "--selection", "both", "--out", "dir", "--quiet",
                                        "--force"});
    REQUIRE(p.error.empty());
    CHECK(p.config.evolution.generations == 7);
    CHECK(p.config.evolution.num_virtual_agents == 9);  // the file
    CHECK(p.config.run.runs == 3);                      // the file
    CHECK(p.config.run.seed == 9);
    CHECK(p.config.run.threads == 2);
    CHECK(p.config.run.save_every == 0);
    CHECK(p.options.selection == "both");
    CHECK(p.out == "dir");
    CHECK(p.quiet);
    CHECK(p.force);
  }
  SECTION("--name=value is the same as --name value") {
    const Parsed p = parse("survival", {"--agents=4", "--seed=18446744073709551615"});
    REQUIRE(p.error.empty());
    CHECK(p.config.evolution.num_virtual_agents == 4);
    CHECK(p.config.run.seed == 18446744073709551615ULL);
  }
  SECTION("the program's own options") {
    const Parsed t = parse("transfer", {"--phase1", "3", "--phase2", "4", "--trials", "5", "--agents", "2"});
    REQUIRE(t.error.empty());
    CHECK(t.options.phase1 == 3);
    CHECK(t.options.phase2 == 4);
    CHECK(t.options.trials == 5);
    const Parsed a = parse("analyze", {"some/run"});
    REQUIRE(a.error.empty());
    CHECK(a.options.folder == "some/run");
    const Parsed b = parse("bounds", {"--controllers", "random,oracle_mater", "--lifetimes", "3"});
    REQUIRE(b.error.empty());
    CHECK(b.options.controllers == "random,oracle_mater");
    CHECK(b.options.lifetimes == 3);
    const Parsed s = parse("scene", {"--steps", "0", "--file", "x.json", "--force"});
    REQUIRE(s.error.empty());
    CHECK(s.options.steps == 0);
    CHECK(s.options.replace_file);
    const Parsed l = parse("learning_curves", {"--population", "p.json", "--bin", "300"});
    REQUIRE(l.error.empty());
    CHECK(l.options.bin == 300);
    CHECK(l.options.population == "p.json");
  }
  SECTION("--help prints the generated help and asks the program to stop") {
    for (const auto& program : program_names()) CHECK(parse(program, {"--help"}).help);
    CHECK(parse("survival", {"-h"}).help);
  }
}

TEST_CASE("command line: the issue's bad command lines", "[command_line]") {
  const auto error = [](std::vector<std::string> args) { return parse("survival", std::move(args)).error; };
  CHECK(error({"--out", "--quiet"}) ==
        "--out: expected a folder name, got the option \"--quiet\" (its value is missing); write ./--quiet for a name "
        "that starts with '-'");
  CHECK(error({"--runs", "--generations", "1"}) ==
        "--runs: expected an integer in [1, 10000], got the option \"--generations\" (its value is missing)");
  CHECK(error({"--seed", " -1"}) == "--seed: expected an integer in [0, 18446744073709551615], got \" -1\"");
  CHECK(error({"--seed", "-1"}) == "--seed: expected an integer in [0, 18446744073709551615], got \"-1\"");
  CHECK(error({"--seed", "010"}).empty());  // decimal: 10, never octal
  CHECK(parse("survival", {"--seed", "010"}).config.run.seed == 10);
  CHECK(error({"--config", ""}) == "--config: expected a file name, got an empty string");
  CHECK(error({"--out", ""}) == "--out: expected a folder name, got an empty string");
  CHECK(error({"--generations", "0"}) == "--generations: expected an integer in [1, 1000000], got 0");
  CHECK(error({"--runs"}) == "--runs: expected a value (N), got none");
  CHECK(error({"--runs", "2", "--runs", "3"}) == "--runs: expected once, given 2 times");
  CHECK(error({"--quiet=maybe"}) == "--quiet: expected no value (it is a flag), got \"maybe\"");
  CHECK(error({"--frobnicate"}) == "unexpected argument --frobnicate: expected only the options of --help");
  CHECK(error({"--selection", "random"}) ==
        "--selection: expected one of embodied, centralized, both, got \"random\"");
  CHECK(parse("learning_curves", {}).error == "--population: expected a value, got none (it is required)");
}

TEST_CASE("command line: a rule broken by a flag names the flag", "[command_line]") {
  const embevo_test::ScratchDir dir("cli-rules");
  const std::string file = dir.file("c.json", R"({"evolution": {"selection": "centralized", "tournament_size": 30}})");
  // 4 robots x 5 agents = 20 < 30: the file's value is at fault once --agents 5 shrinks the population.
  const Parsed p = parse("survival", {"--config", file, "--agents", "5"});
  CHECK_THAT(p.error, Catch::StartsWith(file + ": evolution.tournament_size: expected at most the population"));
  const Parsed q = parse("survival", {"--runs", "10000", "--generations", "1000000", "--agents", "1000"});
  CHECK(q.error ==
        "evolution.generations: expected at most 2^53 agent-steps in all (run.runs x evolution.generations x "
        "robots x evolution.agents_per_robot x the lifetime), got 4.8e+16 (set by --generations)");
  const Parsed r = parse("survival", {"--config", dir.file("bad.json", R"({"robots": 99})")});
  CHECK_THAT(r.error, Catch::EndsWith("bad.json: robots: expected an integer in [1, 16], got 99"));
}

TEST_CASE("command line: 200+ generated bad command lines over the six programs, each one line naming the flag",
          "[command_line][generated]") {
  const auto cases = embevo_test::bad_command_lines(7);
  int rejected = 0;
  std::vector<std::string> failures;
  for (const auto& c : cases) {
    const Parsed p = parse(c.program, c.args);
    std::string why;
    if (p.error.empty()) {
      why = p.help ? "printed the help" : "accepted";
    } else if (!one_line(p.error)) {
      why = "not one line";
    } else if (p.error.find(c.names) == std::string::npos) {
      why = "does not name " + c.names;
    } else if (p.error.find("expected") == std::string::npos) {
      why = "does not say what was expected";
    } else if (p.error.size() > 500) {
      why = "too long";
    } else {
      ++rejected;
    }
    if (!why.empty()) {
      std::string line = c.program;
      for (const auto& a : c.args) line += " [" + printable(a, 40) + "]";
      failures.push_back(line + ": " + why + ": " + p.error);
    }
  }
  std::printf("bad command lines: %zu generated over %zu programs, %d rejected as required, %zu failures\n",
              cases.size(), program_names().size(), rejected, failures.size());
  for (const auto& f : failures) UNSCOPED_INFO(f);
  CHECK(failures.empty());
  CHECK(cases.size() >= 200);
}
