// What a program is asked to record (docs/OUTPUTS.md, "Replays"): the file and the stretch of which run.
//   survival:  --record FILE [--record-run K] [--record-selection S] and one stretch:
//              --record-last N                        the last N world steps of the run (the default, N = 1200)
//              --record-generation G [--record-robot R] [--record-time-sharing K | --record-agent N]
//                                                     robot R's generation G (1-based, as generations.csv), only
//                                                     its K-th time-sharing, or only its agent N's lifetime
//   transfer:  --record FILE [--record-run K] [--record-trial T] [--record-shaping on|off]
//                                                     one test lifetime of Section 5's phase 3
// The flags are read through parse_command_line's `extra` hook (parse_replay_flag), then checked against the
// resolved configuration (check_replay_request). Errors are ConfigError naming the flag.
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace survival {

enum class ReplayProgram { survival, transfer };

// The stretch of a run a replay holds.
struct ReplayStretch {
  enum class Kind { last_steps, generation, lifetime };
  Kind kind = Kind::last_steps;
  long long steps = 1200;  // last_steps: how many
  int generation = 0;      // generation, lifetime: 1-based
  int robot = 0;           // generation, lifetime: the robot whose generation (or agent) it is
  int time_sharing = 0;    // generation: only the robot's K-th time-sharing of it (1-based); 0: all of it
  int agent = 0;           // lifetime: the agent's index in the robot's subpopulation
};

struct ReplayRequest {
  std::string file;            // empty: no recording
  int run = 0;                 // which run (survival: of `selection`; transfer: which transfer experiment)
  std::string selection;       // survival: the scheme of the recorded run; empty: the first of --selection
  ReplayStretch stretch;       // survival
  int trial = 0;               // transfer: the test lifetime's trial, 0-based
  bool shaping = true;         // transfer: the test with (or without) the evolved shaping rewards
  std::vector<std::string> flags_given;  // every --record* flag seen, for the checks

  [[nodiscard]] bool enabled() const noexcept { return !file.empty(); }
};

namespace detail {

inline long long replay_integer(const std::string& flag, const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    throw ConfigError(flag + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got \"" + text + "\"");
  }
  return v;
}

inline bool given(const ReplayRequest& r, const std::string& flag) {
  for (const auto& f : r.flags_given) {
    if (f == flag) return true;
  }
  return false;
}

}  // namespace detail

// Consumes one --record* flag of `program` (value() reads its value); returns false for any other flag.
// Throws ConfigError for a malformed value or a flag the program does not have.
template <class Value>
bool parse_replay_flag(const std::string& flag, Value&& value, ReplayRequest& r, ReplayProgram program) {
  if (flag.rfind("--record", 0) != 0) return false;
  const bool survival = program == ReplayProgram::survival;
  constexpr long long big = 1000000000;
  if (flag == "--record") {
    r.file = value();
    if (r.file.empty()) throw ConfigError("--record: expected a file name");
  } else if (flag == "--record-run") {
    r.run = static_cast<int>(detail::replay_integer(flag, value(), 0, big));
  } else if (survival && flag == "--record-selection") {
    r.selection = value();
    if (r.selection != "embodied" && r.selection != "centralized") {
      throw ConfigError("--record-selection: expected embodied or centralized, got \"" + r.selection + "\"");
    }
  } else if (survival && flag == "--record-last") {
    r.stretch.steps = detail::replay_integer(flag, value(), 1, big);
  } else if (survival && flag == "--record-generation") {
    r.stretch.generation = static_cast<int>(detail::replay_integer(flag, value(), 1, big));
  } else if (survival && flag == "--record-robot") {
    r.stretch.robot = static_cast<int>(detail::replay_integer(flag, value(), 0, big));
  } else if (survival && flag == "--record-time-sharing") {
    r.stretch.time_sharing = static_cast<int>(detail::replay_integer(flag, value(), 1, big));
  } else if (survival && flag == "--record-agent") {
    r.stretch.agent = static_cast<int>(detail::replay_integer(flag, value(), 0, big));
  } else if (!survival && flag == "--record-trial") {
    r.trial = static_cast<int>(detail::replay_integer(flag, value(), 0, big));
  } else if (!survival && flag == "--record-shaping") {
    const std::string v = value();
    if (v != "on" && v != "off") throw ConfigError("--record-shaping: expected on or off, got \"" + v + "\"");
    r.shaping = v == "on";
  } else {
    throw ConfigError("unknown option \"" + flag + "\" (see --help)");
  }
  r.flags_given.push_back(flag);
  return true;
}

// Settles the stretch from the flags given and checks it against the resolved configuration: `runs` runs,
// `selections` the schemes the program runs (survival), `trials` the test lifetimes per condition (transfer).
// Throws ConfigError naming the flag.
inline void check_replay_request(ReplayRequest& r, const SurvivalConfig& config, ReplayProgram program,
                                 const std::vector<std::string>& selections = {}, int trials = 0) {
  using detail::given;
  if (!r.enabled()) {
    if (!r.flags_given.empty()) throw ConfigError(r.flags_given.front() + ": needs --record FILE");
    return;
  }
  const int runs = config.run.runs;
  if (r.run >= runs) {
    throw ConfigError("--record-run: run " + std::to_string(r.run) + " does not exist (" + std::to_string(runs) +
                      " run(s))");
  }
  if (program == ReplayProgram::transfer) {
    if (r.trial >= trials) {
      throw ConfigError("--record-trial: trial " + std::to_string(r.trial) + " does not exist (" +
                        std::to_string(trials) + " trial(s))");
    }
    return;
  }
  if (r.selection.empty()) {
    r.selection = selections.empty() ? std::string("embodied") : selections.front();
  } else {
    bool runs_it = false;
    for (const auto& s : selections) runs_it = runs_it || s == r.selection;
    if (!runs_it) throw ConfigError("--record-selection: " + r.selection + " is not among the --selection schemes run");
  }
  ReplayStretch& s = r.stretch;
  const bool generation = given(r, "--record-generation");
  if (generation && given(r, "--record-last")) {
    throw ConfigError("--record-last: expected either --record-last or --record-generation, not both");
  }
  for (const char* needs : {"--record-robot", "--record-time-sharing", "--record-agent"}) {
    if (given(r, needs) && !generation) throw ConfigError(std::string(needs) + ": needs --record-generation G");
  }
  if (given(r, "--record-time-sharing") && given(r, "--record-agent")) {
    throw ConfigError("--record-agent: expected either --record-time-sharing or --record-agent, not both");
  }
  if (!generation) {
    s.kind = ReplayStretch::Kind::last_steps;
    return;
  }
  s.kind = given(r, "--record-agent") ? ReplayStretch::Kind::lifetime : ReplayStretch::Kind::generation;
  const auto& e = config.evolution;
  if (s.generation > e.generations) {
    throw ConfigError("--record-generation: generation " + std::to_string(s.generation) + " is after the run's last (" +
                      std::to_string(e.generations) + ")");
  }
  if (s.robot >= config.robots) {
    throw ConfigError("--record-robot: robot " + std::to_string(s.robot) + " does not exist (" +
                      std::to_string(config.robots) + " robots, numbered from 0)");
  }
  if (s.agent >= e.num_virtual_agents) {
    throw ConfigError("--record-agent: agent " + std::to_string(s.agent) + " does not exist (" +
                      std::to_string(e.num_virtual_agents) + " agents per robot, numbered from 0)");
  }
  const long long per_generation = static_cast<long long>(e.num_virtual_agents) * e.num_time_sharings;
  if (s.time_sharing > per_generation) {
    throw ConfigError("--record-time-sharing: a generation has at most N_va x N_ts = " + std::to_string(per_generation) +
                      " time-sharings, got " + std::to_string(s.time_sharing));
  }
}

// The stretch as the replay's header describes it.
inline nlohmann::ordered_json stretch_json(const ReplayStretch& s) {
  switch (s.kind) {
    case ReplayStretch::Kind::last_steps:
      return {{"kind", "last_steps"}, {"steps", s.steps}};
    case ReplayStretch::Kind::generation:
      return {{"kind", "generation"}, {"generation", s.generation}, {"robot", s.robot}, {"time_sharing", s.time_sharing}};
    case ReplayStretch::Kind::lifetime:
      return {{"kind", "lifetime"}, {"generation", s.generation}, {"robot", s.robot}, {"agent", s.agent}};
  }
  return {};
}

}  // namespace survival
