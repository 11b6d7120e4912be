// The command line of each survival program, declared in one place so that the programs, their tests (which
// parse bad command lines in-process) and docs/CONFIG.md (generated from these definitions) agree.
#pragma once

#include "survival/bounds/controllers.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/input/text.hpp"
#include "survival/replay/replay_request.hpp"

#include <embevo/evolution/config.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace survival {

// Every program's own options, with their defaults (a program uses its own part).
struct ProgramOptions {
  // survival
  std::string selection;  // empty: the config's evolution.selection
  std::string shard;      // --shard K/N; empty: the whole job
  std::string resume;     // --resume DIR
  std::string sweep;      // --sweep FILE
  std::vector<std::string> merge;  // --merge DIR...
  int checkpoint_every = 0;        // --checkpoint-every N; 0: no checkpoints
  // survival, transfer: the replay to record (--record*; settled by check_replay_options)
  ReplayRequest record;
  std::string record_shaping = "on";  // transfer's --record-shaping
  // transfer
  int phase1 = 100;
  int phase2 = 100;
  int trials = 100;  // also learning_curves (default 100)
  // analyze
  std::string folder;
  // scene
  int steps = 20000;
  std::string file = "scene.json";
  bool replace_file = false;  // --force
  // bounds
  int lifetimes = 400;
  std::string controllers;  // empty: all
  // learning_curves
  std::string population;
  int bin = 100;
};

// The six programs, in the order docs/CONFIG.md lists them.
inline const std::vector<std::string>& program_names() {
  static const std::vector<std::string> names = {"survival", "transfer", "analyze",
                                                 "scene", "bounds", "learning_curves"};
  return names;
}

inline std::string program_description(const std::string& program) {
  if (program == "survival") {
    return "survival: embodied evolution of the learning ability on the Cyber Rodent survival task (Sections 2-4), "
           "with the paper's embodied selection or the centralized baseline (Section 3.6). Writes config.json, "
           "job.json, populations/, runs/, generations.csv and summary.json into --out; --resume, --shard, --merge "
           "and --sweep: docs/CLUSTER.md.";
  }
  if (program == "transfer") {
    return "transfer: Section 5 in simulation: evolves 4 robots (--phase1 generations), moves two subpopulations "
           "into the small arena (--phase2 generations), then tests the best individuals with and without their "
           "shaping rewards. Writes config.json, transfer.csv and transfer_summary.json into --out.";
  }
  if (program == "analyze") {
    return "analyze: the data behind Figures 5-7 from a survival run's folder (its config.json and populations/), "
           "written to FOLDER/analysis/.";
  }
  if (program == "scene") {
    return "scene: runs the survival world for --steps steps under evolving agents and writes one snapshot of the "
           "arena as JSON (--file) for scripts/plot_scene.py.";
  }
  if (program == "bounds") {
    return "bounds: captures and matings per lifetime under hand-written controllers, for the --config reading. "
           "Writes bounds.csv and bounds_summary.json into --out.";
  }
  if (program == "learning_curves") {
    return "learning_curves: the within-lifetime learning of a saved population's genotypes (captures and matings "
           "per bin of steps). Writes learning_curve.csv into --out.";
  }
  throw std::logic_error("no program " + program);
}

// The largest --checkpoint-every.
inline constexpr int kMaxCheckpointEvery = 1000000;

// The most shard folders --merge takes.
inline constexpr int kMaxMergedShards = 100000;

namespace detail {

// The largest value of a --record* number (the checks against the configuration bound it further).
constexpr long long kReplayLimit = 1000000000;

// survival's and transfer's --record FILE and the flags choosing the stretch (docs/OUTPUTS.md, "Replays").
inline void define_replay_options(const std::string& program, CommandLine& cli, ProgramOptions& o) {
  ReplayRequest& r = o.record;
  const bool survival = program == "survival";
  cli.add_text("--record", r.file, "FILE",
               survival ? "also write a replay of one stretch of one run, for the viewer (docs/OUTPUTS.md); the "
                          "stretch: the last 1200 steps, or the --record-* flags' (new file, unless --force)"
                        : "also write a replay of one test lifetime of phase 3, for the viewer (docs/OUTPUTS.md) "
                          "(new file, unless --force)",
               "a file name");
  cli.app().get_option("--force")->description(
      "empty the output folder first (only a folder of embevo outputs), and replace an existing --record file");
  cli.add_integer("--record-run", r.run, 0, kReplayLimit, "K", "record run K (0-based, below run.runs)");
  if (survival) {
    cli.add_choice("--record-selection", r.selection, {"embodied", "centralized"}, "S",
                   "record the run of scheme S (default: the first of --selection)");
    cli.add_integer("--record-last", r.stretch.steps, 1, kReplayLimit, "N", "record the last N world steps of the run");
    cli.add_integer("--record-generation", r.stretch.generation, 1, kReplayLimit, "G",
                    "record generation G (1-based, as generations.csv) of robot --record-robot", "none");
    cli.add_integer("--record-robot", r.stretch.robot, 0, kReplayLimit, "R",
                    "with --record-generation: the robot (0-based, below robots)");
    cli.add_integer("--record-time-sharing", r.stretch.time_sharing, 1, kReplayLimit, "K",
                    "with --record-generation: only the robot's K-th time-sharing of it (1-based)", "all of them");
    cli.add_integer("--record-agent", r.stretch.agent, 0, kReplayLimit, "N",
                    "with --record-generation: only the lifetime of the robot's agent N (0-based)", "all agents");
  } else {
    cli.add_integer("--record-trial", r.trial, 0, kReplayLimit, "T", "record trial T (0-based, below --trials)");
    cli.add_choice("--record-shaping", o.record_shaping, {"on", "off"}, "S",
                   "record the test with (on, the default) or without (off) the evolved shaping rewards");
  }
}

}  // namespace detail

// survival's schemes to run: --selection when given, else the config's own evolution.selection.
inline std::vector<std::string> survival_selections(const ProgramOptions& o, const SurvivalConfig& config) {
  if (o.selection == "both") return {"embodied", "centralized"};
  if (!o.selection.empty()) return {o.selection};
  return {std::string(embevo::selection_scheme_name(config.evolution.selection))};
}

// survival's and transfer's replay (--record*), settled and checked against the resolved `config` and the
// --out folder, creating nothing: the flags' combination (check_replay_request), then the file
// (check_replay_file). Throws ConfigError or InputError naming the flag and what was expected. Other programs:
// nothing to check.
inline void check_replay_options(const std::string& program, const CommandLine& cli, ProgramOptions& o,
                                 const SurvivalConfig& config) {
  if (program != "survival" && program != "transfer") return;
  ReplayRequest& r = o.record;
  r.flags_given = cli.given_in_order("--record");
  if (program == "survival") {
    check_replay_request(r, config, ReplayProgram::survival, survival_selections(o, config));
  } else {
    r.shaping = o.record_shaping == "on";
    check_replay_request(r, config, ReplayProgram::transfer, {}, o.trials);
  }
  if (r.enabled()) check_replay_file(r.file, cli.out(), cli.existing_output());
}

// Declares `program`'s options on `cli`, bound to `o`.
inline void define_program(const std::string& program, CommandLine& cli, ProgramOptions& o) {
  if (program == "survival") {
    cli.add_choice("--selection", o.selection, {"embodied", "centralized", "both"}, "S",
                   "selection scheme(s) to run (default: the config's evolution.selection, embodied)");
    cli.add_config();
    cli.add_model_flags({"--generations", "--runs", "--threads", "--seed", "--agents", "--save-every"});
    cli.add_out();
    cli.add_quiet("no progress line");
    detail::define_replay_options(program, cli, o);
    cli.add_text("--shard", o.shard, "K/N",
                 "run only shard K (1-based) of N: the runs at positions K, K+N, ... of the run list (schemes in "
                 "--selection order, then runs), for a job array; join the shards with --merge (docs/CLUSTER.md)",
                 "K/N");
    cli.add_text("--sweep", o.sweep, "FILE",
                 "run a sweep: a job per named point of FILE (config overrides over the resolved config, times the "
                 "runs per point), each in a sub-folder of --out named after it (docs/CLUSTER.md)",
                 "a file name");
    cli.add_integer("--checkpoint-every", o.checkpoint_every, 0, kMaxCheckpointEvery, "N",
                    "save each unfinished run's whole state every N generations (in --out/checkpoints/), so that "
                    "--resume goes on from there; 0: none (docs/checkpoints.md)");
    cli.add_text("--resume", o.resume, "DIR",
                 "finish the job in DIR (killed or preempted): its config and flags from DIR, its finished runs "
                 "kept, the others from their last checkpoint or their start; only --quiet may be given with it",
                 "a folder name");
    cli.add_texts("--merge", o.merge, "DIR...",
                  "join the folders of a job's shards (--shard K/N) into --out, the files the whole job would have "
                  "written; only --out, --force and --quiet may be given with it",
                  "a folder name", kMaxMergedShards);
  } else if (program == "transfer") {
    cli.add_config();
    cli.add_integer("--phase1", o.phase1, 1, 1000000, "N", "generations with 4 robots in the large arena");
    cli.add_integer("--phase2", o.phase2, 1, 1000000, "N",
                    "further generations of 2 subpopulations in the small arena");
    cli.add_integer("--trials", o.trials, 1, 1000000, "N", "test lifetimes per condition");
    cli.add_model_flags({"--runs", "--threads", "--seed", "--agents"});
    cli.add_out();
    cli.add_quiet();
    detail::define_replay_options(program, cli, o);
  } else if (program == "analyze") {
    cli.add_positional("FOLDER", o.folder, "the --out folder of a survival run", "a folder name");
  } else if (program == "scene") {
    cli.add_config();
    cli.add_integer("--steps", o.steps, 0, 100000000, "N", "world steps before the snapshot");
    cli.add_model_flags({"--seed", "--agents"});
    cli.add_text("--file", o.file, "FILE", "the snapshot's file (default scene.json; refused if it exists)",
                 "a file name");
    cli.app().add_flag("--force", o.replace_file, "replace the --file if it exists");
  } else if (program == "bounds") {
    cli.add_config("JSON config applied over the paper's settings: the model reading to bound (docs/CONFIG.md)");
    cli.add_integer("--lifetimes", o.lifetimes, 1, 10000000, "N", "lifetimes per controller, each from a fresh arena");
    std::string known;
    for (const auto& c : bounds::kControllers) known += (known.empty() ? "" : ", ") + std::string(c.name);
    cli.add_text("--controllers", o.controllers, "LIST", "comma-separated controllers (default: all): " + known,
                 "a comma-separated list of controllers");
    cli.app().get_option("--controllers")->check(CLI::Validator(
        [known](std::string& value) -> std::string {
          std::size_t start = 0;
          while (start <= value.size()) {
            const std::size_t end = std::min(value.find(',', start), value.size());
            const std::string name = value.substr(start, end - start);
            bool found = false;
            for (const auto& c : bounds::kControllers) found = found || name == c.name;
            if (!found) {
              return "expected a comma-separated list of " + known + ", got \"" + printable(name, 40) + "\" in it";
            }
            start = end + 1;
          }
          return "";
        },
        "", ""));
    cli.add_model_flags({"--threads", "--seed"});
    cli.add_out();
    cli.add_quiet("do not print the table");
  } else if (program == "learning_curves") {
    cli.add_text("--population", o.population, "FILE", "a saved population (a survival run's populations/*.json)",
                 "a file name");
    cli.app().get_option("--population")->required();
    cli.add_config("JSON config applied over the paper's settings: the reading to test under (docs/CONFIG.md)");
    cli.add_integer("--trials", o.trials, 1, 1000000, "N",
                    "test lifetimes; trial k uses agent k mod N_va of every robot");
    cli.add_integer("--bin", o.bin, 1, 10000000, "N", "steps per bin of the curve");
    cli.add_model_flags({"--threads", "--seed", "--agents"});
    cli.add_out();
    cli.add_quiet("do not print the curve");
  } else {
    throw std::logic_error("no program " + program);
  }
}

}  // namespace survival
