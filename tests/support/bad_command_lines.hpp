// A seeded generator of bad command lines for the six survival programs (experiment/program_options.hpp), shared
// by the in-process test (tests/survival/experiment/command_line.cpp) and the one that runs the real programs
// (tests/survival/programs/bad_command_lines.cpp). Every option of every program gets: no value, another
// option as its value, an empty value, values that are not plain decimal numbers (a sign, spaces, hex, an
// exponent, a fraction, other digits), values out of range, and a repetition; plus unknown options, stray
// arguments and the issue's cases (--out --quiet, --runs --generations 1, --seed " -1", --config "", --out ''),
// and replays that cannot be (a --record* flag without --record or --record-generation, a run, generation,
// robot, agent, time-sharing or trial that does not exist, a folder or an impossible path as the file).
// Each case names what its one-line rejection must contain.
#pragma once

#include "survival/experiment/command_line.hpp"
#include "survival/experiment/program_options.hpp"

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace embevo_test {

struct BadCommandLine {
  std::string program;
  std::vector<std::string> args;
  std::string names;  // the rejection must contain this (the flag, or the offending argument)
};

namespace detail {

struct OptionInfo {
  std::string name;    // "--runs"
  bool takes_value;    // false: a flag
  bool numeric;        // an integer option (model flags, program integers)
  bool positional;
};

inline std::vector<OptionInfo> options_of(const std::string& program) {
  survival::ProgramOptions o;
  survival::CommandLine cli(program, survival::program_description(program));
  survival::define_program(program, cli, o);
  std::vector<OptionInfo> out;
  for (const CLI::Option* opt : cli.app().get_options()) {
    if (opt->get_name() == "--help") continue;
    const std::string name = opt->get_name();
    const bool positional = opt->nonpositional() == false;
    const bool takes_value = opt->get_expected_min() > 0;
    const std::string type = opt->get_type_name();
    const bool numeric = type == "N" || type == "T" || type == "S" || type == "K" || type == "G" || type == "R";
    out.push_back({positional ? name : name, takes_value, numeric, positional});
  }
  return out;
}

}  // namespace detail

// At least `minimum` bad command lines (the generator cycles with fresh random values until it has them).
inline std::vector<BadCommandLine> bad_command_lines(std::uint64_t seed) {
  embevo::Rng rng(seed);
  std::vector<BadCommandLine> cases;
  for (const auto& program : survival::program_names()) {
    const auto options = detail::options_of(program);
    // analyze needs its FOLDER: every other case gets a valid one so that the case's own flaw is what fails.
    const std::vector<std::string> base = program == "analyze" ? std::vector<std::string>{"some_run"}
                                          : program == "learning_curves"
                                              ? std::vector<std::string>{"--population", "p.json"}
                                              : std::vector<std::string>{};
    const auto with_base = [&](std::vector<std::string> args) {
      std::vector<std::string> all = base;
      all.insert(all.end(), args.begin(), args.end());
      return all;
    };
    for (const auto& opt : options) {
      if (opt.positional) continue;
      const std::string& f = opt.name;
      if (!opt.takes_value) {
        cases.push_back({program, with_base({f + "=maybe"}), f});
        continue;
      }
      // No value at all, or another option where the value should be.
      if (!(program == "learning_curves" && f == "--population")) cases.push_back({program, with_base({f}), f});
      cases.push_back({program, with_base({f, "--quiet"}), f});
      cases.push_back({program, with_base({f, "--help"}), f});
      cases.push_back({program, with_base({f, "-x"}), f});
      cases.push_back({program, with_base({f, ""}), f});
      cases.push_back({program, with_base({f + "="}), f});
      // Given twice.
      cases.push_back({program, with_base({f, "1", f, "2"}), f});
      if (opt.numeric) {
        for (const char* v : {"abc", "1.5", "-1", " -1", " 1", "1 ", "+1", "0x10", "1e3", "\xd9\xa3", "1,000",
                              "99999999999999999999999", "18446744073709551616", "--1", "0.0", "NaN", "inf", "\t"}) {
          cases.push_back({program, with_base({f, v}), f});
        }
        // Out of its range: 0 or huge (every numeric option is bounded above by at most 2^64 - 1).
        cases.push_back({program, with_base({f, std::to_string(embevo::uniform_int(rng, 100000000, 2000000000)) +
                                                   "000000000000"}),
                         f});
        const bool zero_allowed = f == "--seed" || f == "--steps" || f == "--save-every" || f == "--checkpoint-every";
        if (!zero_allowed) cases.push_back({program, with_base({f, "0"}), f});
      } else if (f == "--selection") {
        for (const char* v : {"random", "Embodied", "both ", "embodied,centralized"}) {
          cases.push_back({program, with_base({f, v}), f});
        }
      } else if (f == "--record-selection") {
        for (const char* v : {"both", "Embodied", "random"}) cases.push_back({program, with_base({f, v}), f});
      } else if (f == "--record-shaping") {
        for (const char* v : {"yes", "ON", "1"}) cases.push_back({program, with_base({f, v}), f});
      } else if (f == "--controllers") {
        for (const char* v : {"psychic", "oracle_forager,,random", ",", "camera, random"}) {
          cases.push_back({program, with_base({f, v}), f});
        }
      }
    }
    // Unknown options and stray arguments.
    for (const char* u : {"--frobnicate", "--Runs", "--run", "-r", "--out-dir", "--generation"}) {
      cases.push_back({program, with_base({u, "3"}), u});
    }
    cases.push_back({program, with_base({"stray"}), "stray"});
    cases.push_back({program, with_base({"--", "x"}), "x"});
    cases.push_back({program, with_base({std::string(5000, 'z')}), "zzzz"});
    cases.push_back({program, with_base({"--\xff\xfe"}), "\\xff\\xfe"});
    cases.push_back({program, with_base({"--bad\nline"}), "--bad\\nline"});
  }
  // The issue's cases, by name.
  cases.push_back({"survival", {"--out", "--quiet"}, "--out"});
  cases.push_back({"survival", {"--runs", "--generations", "1"}, "--runs"});
  cases.push_back({"survival", {"--seed", " -1"}, "--seed"});
  cases.push_back({"survival", {"--config", ""}, "--config"});
  cases.push_back({"survival", {"--out", ""}, "--out"});
  cases.push_back({"analyze", {}, "FOLDER"});
  cases.push_back({"analyze", {"a", "b"}, "b"});
  cases.push_back({"analyze", {""}, "FOLDER"});
  cases.push_back({"learning_curves", {}, "--population"});
  // Replays (--record*): flags that need another, values the configuration rules out, files that cannot be.
  cases.push_back({"survival", {"--record-agent", "1"}, "--record-agent"});
  cases.push_back({"survival", {"--record", "r.replay", "--record-run", "1"}, "--record-run"});
  cases.push_back({"survival", {"--record", "r.replay", "--record-robot", "1"}, "--record-robot"});
  cases.push_back({"survival", {"--record", "r.replay", "--record-generation", "1", "--record-last", "5"},
                   "--record-last"});
  cases.push_back({"survival", {"--generations", "3", "--record", "r.replay", "--record-generation", "4"},
                   "--record-generation"});
  cases.push_back({"survival",
                   {"--agents", "3", "--record", "r.replay", "--record-generation", "1", "--record-agent", "3"},
                   "--record-agent"});
  cases.push_back({"survival", {"--record", "r.replay", "--record-generation", "1", "--record-time-sharing", "61"},
                   "--record-time-sharing"});
  cases.push_back({"survival", {"--selection", "centralized", "--record", "r.replay", "--record-selection", "embodied"},
                   "--record-selection"});
  cases.push_back({"survival", {"--record", "."}, "--record"});
  cases.push_back({"survival", {"--record", "/dev/null/r.replay"}, "--record"});
  cases.push_back({"survival", {"--out", "o", "--record", "o"}, "--record"});
  cases.push_back({"transfer", {"--record-shaping", "off"}, "--record-shaping"});
  cases.push_back({"transfer", {"--trials", "2", "--record", "r.replay", "--record-trial", "2"}, "--record-trial"});
  cases.push_back({"transfer", {"--record", "r.replay", "--record-run", "1"}, "--record-run"});
  return cases;
}

}  // namespace embevo_test
