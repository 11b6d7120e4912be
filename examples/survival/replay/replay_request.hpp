// What a program is asked to record (docs/OUTPUTS.md, "Replays"): the file and the stretch of which run.
//   survival:  --record FILE [--record-run K] [--record-selection S] and one stretch:
//              --record-last N                        the last N world steps of the run (the default, N = 1200)
//              --record-generation G [--record-robot R] [--record-time-sharing K | --record-agent N]
//                                                     robot R's generation G (1-based, as generations.csv), only
//                                                     its K-th time-sharing, or only its agent N's lifetime
//   transfer:  --record FILE [--record-run K] [--record-trial T] [--record-shaping on|off]
//                                                     one test lifetime of Section 5's phase 3
// The flags are CLI11 options (experiment/program_options.hpp, define_program: each value typed and
// range-checked as it is parsed); check_replay_request() then checks their combination against the resolved
// configuration and check_replay_file() the file, both before anything is written. Errors are ConfigError or
// InputError, one line naming the flag and what was expected.
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"
#include "survival/output/output_folder.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <string>
#include <system_error>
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
  std::vector<std::string> flags_given;  // every --record* flag given, in the command line's order, for the checks

  [[nodiscard]] bool enabled() const noexcept { return !file.empty(); }
};

namespace detail {

inline bool given(const ReplayRequest& r, const std::string& flag) {
  for (const auto& f : r.flags_given) {
    if (f == flag) return true;
  }
  return false;
}

// "FLAG: expected WHAT in [0, count - 1] (count WHATs, numbered from 0; why), got V (it does not exist)".
[[noreturn]] inline void no_such(const std::string& flag, const std::string& what, long long value, long long count,
                                 const std::string& why) {
  throw ConfigError(flag, "expected " + what + " in [0, " + std::to_string(count - 1) + "] (" + why + "), got " +
                              std::to_string(value) + ": " + what.substr(what.find(' ') + 1) + " " +
                              std::to_string(value) + " does not exist");
}

}  // namespace detail

// Settles the stretch from the flags given and checks it against the resolved configuration: `selections` the
// schemes the program runs (survival), `trials` the test lifetimes per condition (transfer). Throws ConfigError
// naming the flag and what was expected.
inline void check_replay_request(ReplayRequest& r, const SurvivalConfig& config, ReplayProgram program,
                                 const std::vector<std::string>& selections = {}, int trials = 0) {
  using detail::given;
  if (!r.enabled()) {
    if (!r.flags_given.empty()) {
      throw ConfigError(r.flags_given.front(),
                        "expected --record FILE with it (it only says what a replay records), got no --record");
    }
    return;
  }
  const int runs = config.run.runs;
  if (r.run >= runs) detail::no_such("--record-run", "a run", r.run, runs, "run.runs is " + std::to_string(runs));
  if (program == ReplayProgram::transfer) {
    if (r.trial >= trials) {
      detail::no_such("--record-trial", "a trial", r.trial, trials, "--trials is " + std::to_string(trials));
    }
    return;
  }
  if (r.selection.empty()) {
    r.selection = selections.empty() ? std::string("embodied") : selections.front();
  } else {
    bool runs_it = false;
    std::string run_schemes;
    for (const auto& s : selections) {
      runs_it = runs_it || s == r.selection;
      run_schemes += (run_schemes.empty() ? "" : " or ") + s;
    }
    if (!runs_it) {
      throw ConfigError("--record-selection",
                        "expected a scheme the program runs (" + run_schemes + "; see --selection), got " +
                            r.selection);
    }
  }
  ReplayStretch& s = r.stretch;
  const bool generation = given(r, "--record-generation");
  if (generation && given(r, "--record-last")) {
    throw ConfigError("--record-last", "expected either --record-last or --record-generation, not both");
  }
  for (const char* needs : {"--record-robot", "--record-time-sharing", "--record-agent"}) {
    if (given(r, needs) && !generation) {
      throw ConfigError(needs, "expected --record-generation G with it (it chooses within a generation), got none");
    }
  }
  if (given(r, "--record-time-sharing") && given(r, "--record-agent")) {
    throw ConfigError("--record-agent", "expected either --record-time-sharing or --record-agent, not both");
  }
  if (!generation) {
    s.kind = ReplayStretch::Kind::last_steps;
    return;
  }
  s.kind = given(r, "--record-agent") ? ReplayStretch::Kind::lifetime : ReplayStretch::Kind::generation;
  const auto& e = config.evolution;
  if (s.generation > e.generations) {
    throw ConfigError("--record-generation", "expected a generation in [1, " + std::to_string(e.generations) +
                                                 "] (evolution.generations is " + std::to_string(e.generations) +
                                                 "), got " + std::to_string(s.generation) +
                                                 ": it is after the run's last");
  }
  if (s.robot >= config.robots) {
    detail::no_such("--record-robot", "a robot", s.robot, config.robots, "robots is " + std::to_string(config.robots));
  }
  if (s.agent >= e.num_virtual_agents) {
    detail::no_such("--record-agent", "an agent", s.agent, e.num_virtual_agents,
                    "evolution.agents_per_robot is " + std::to_string(e.num_virtual_agents));
  }
  const long long per_generation = static_cast<long long>(e.num_virtual_agents) * e.num_time_sharings;
  if (s.time_sharing > per_generation) {
    throw ConfigError("--record-time-sharing", "expected at most N_va x N_ts = " + std::to_string(per_generation) +
                                                   " (the time-sharings of a generation), got " +
                                                   std::to_string(s.time_sharing));
  }
}

// Checks, creating nothing, that the replay can be written to `file` at the end of a run whose output folder is
// `out` (opened with `policy`): not a folder; new, unless --force (ExistingOutput::replace) or inside `out`,
// which is new or emptied by then; its folder either an existing, writable folder or one that can be created
// (the deepest existing one is a writable folder). Throws InputError naming --record and what was expected.
inline void check_replay_file(const std::string& file, const std::filesystem::path& out, ExistingOutput policy) {
  namespace fs = std::filesystem;
  const std::string shown = "\"" + printable(file, 300) + "\"";
  const fs::path path(file);
  std::error_code error;
  const auto status = fs::symlink_status(path, error);
  if (status.type() == fs::file_type::directory) {
    throw InputError("--record: expected a file name for the replay, got " + shown + ", which is a folder");
  }
  const fs::path parent = path.parent_path();
  const auto inside = [](const fs::path& p, const fs::path& folder) {
    const fs::path a = fs::absolute(p).lexically_normal();
    const fs::path b = fs::absolute(folder).lexically_normal();
    const auto m = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
    return m.first == b.end() || (std::next(m.first) == b.end() && m.first->empty());
  };
  if (fs::absolute(path).lexically_normal() == fs::absolute(out).lexically_normal() ||
      fs::absolute(path).lexically_normal() == (fs::absolute(out) / "").lexically_normal()) {
    throw InputError("--record: expected a file for the replay, got " + shown + ", the --out folder itself");
  }
  if (status.type() != fs::file_type::not_found && policy == ExistingOutput::refuse && !inside(path, out)) {
    throw InputError("--record: expected a new file for the replay, but " + shown +
                     " exists; choose another --record, or add --force to replace it");
  }
  if (status.type() != fs::file_type::not_found && status.type() != fs::file_type::regular) {
    throw InputError("--record: expected a regular file or a new one for the replay, got " + shown);
  }
  // The deepest folder of the path that exists must be a folder this program can write into.
  fs::path existing = parent.empty() ? fs::path(".") : parent;
  while (!existing.empty() && fs::symlink_status(existing, error).type() == fs::file_type::not_found) {
    existing = existing.parent_path();
  }
  if (existing.empty()) existing = ".";
  if (!fs::is_directory(existing, error)) {
    throw InputError("--record: expected a file in a folder, but \"" + printable(existing.string(), 300) +
                     "\" in its path is not a folder");
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw InputError("--record: expected a folder this program can write into, but \"" +
                     printable(existing.string(), 300) + "\" is not writable");
  }
}

// Creates the folder the replay will be written into (nothing when no replay is asked for). Throws OutputError
// naming the folder.
inline void create_replay_folder(const ReplayRequest& record) {
  if (!record.enabled()) return;
  const auto folder = std::filesystem::path(record.file).parent_path();
  std::error_code error;
  if (!folder.empty()) std::filesystem::create_directories(folder, error);
  if (error) {
    throw OutputError(printable(folder.string(), 300) + ": cannot create the replay's folder (" + error.message() +
                      ")");
  }
}

// The stretch as the replay's header describes it.
inline nlohmann::ordered_json stretch_json(const ReplayStretch& s) {
  switch (s.kind) {
    case ReplayStretch::Kind::last_steps:
      return {{"kind", "last_steps"}, {"steps", s.steps}};
    case ReplayStretch::Kind::generation:
      return {{"kind", "generation"}, {"generation", s.generation}, {"robot", s.robot},
              {"time_sharing", s.time_sharing}};
    case ReplayStretch::Kind::lifetime:
      return {{"kind", "lifetime"}, {"generation", s.generation}, {"robot", s.robot}, {"agent", s.agent}};
  }
  return {};
}

}  // namespace survival
