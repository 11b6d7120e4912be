// A survival job's folder (docs/OUTPUTS.md, docs/CLUSTER.md): what the job is (job.json: its schemes, threads
// and shard; config.json holds its configuration), which of its runs have finished (a run is finished once its
// runs/SEL_runRRR.json exists, written last of its files), and the job's whole files, generations.csv and
// summary.json, assembled from the finished runs' own files. A job run at once, resumed after a kill
// (--resume), spread over MPI ranks or run as shards and merged (--shard, --merge) therefore ends with the same
// bytes, except the wall-clock fields (wall_seconds, agent_steps_per_second).
#pragma once

#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"
#include "survival/output/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace survival {

// The index-th (1-based) of `count` interleaved slices of a job's run list: the runs at positions
// index - 1, index - 1 + count, ... of the list (schemes in --selection order, runs 0..run.runs-1 in each).
struct Shard {
  int index = 1;
  int count = 1;
  friend bool operator==(const Shard&, const Shard&) = default;
};

inline constexpr int kMaxShards = 1000000;

// "K/N" with 1 <= K <= N <= kMaxShards. Throws InputError naming --shard.
inline Shard parse_shard(const std::string& text) {
  const auto fail = [&]() -> Shard {
    throw InputError("--shard: expected K/N, shard K (1-based) of N, with 1 <= K <= N <= " +
                     std::to_string(kMaxShards) + " (e.g. 2/3), got \"" + printable(text, 40) + "\"");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return fail();
  const auto number = [&](const std::string& digits) -> long long {
    if (digits.size() > 7) return -1;
    long long v = 0;
    for (const char c : digits) {
      if (c < '0' || c > '9') return -1;
      v = v * 10 + (c - '0');
    }
    return v;
  };
  const long long k = number(text.substr(0, slash));
  const long long n = number(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n || n > kMaxShards) return fail();
  return {static_cast<int>(k), static_cast<int>(n)};
}

inline std::string shard_text(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

// The runs of `all` (the whole job's list, make_jobs order) that shard `s` runs.
inline std::vector<RunJob> shard_jobs(const std::vector<RunJob>& all, const Shard& s) {
  std::vector<RunJob> mine;
  for (std::size_t i = static_cast<std::size_t>(s.index - 1); i < all.size(); i += static_cast<std::size_t>(s.count)) {
    mine.push_back(all[i]);
  }
  return mine;
}

// What a survival job is beyond its configuration: the flags that --resume takes from the folder.
struct JobSpec {
  std::vector<std::string> selections;  // in --selection order
  int threads = 1;                      // the run.threads the job was started with (summary.json reports it)
  Shard shard;                          // 1/1: the whole job
  bool record = false;                  // whether it records a replay (--record): such a job is not resumed
  std::string model;                    // the model fingerprint of the build that started it (model_fingerprint.hpp)
  int checkpoint_every = 0;             // --checkpoint-every: generations between a run's checkpoints (0: none)
  friend bool operator==(const JobSpec&, const JobSpec&) = default;
};

inline constexpr int kJobFormat = 1;

inline std::string job_json(const JobSpec& spec) {
  nlohmann::ordered_json j;
  j["program"] = "survival";
  j["format"] = kJobFormat;
  j["selections"] = spec.selections;
  j["threads"] = spec.threads;
  j["shard"] = {{"index", spec.shard.index}, {"count", spec.shard.count}};
  j["record"] = spec.record;
  j["model"] = spec.model;
  if (spec.checkpoint_every > 0) j["checkpoint_every"] = spec.checkpoint_every;  // absent: none
  return j.dump(2) + "\n";
}

// The job a job.json's `text` describes; `shown` names the file in the messages. Throws InputError naming it
// and what was expected.
inline JobSpec parse_job_json(const std::string& text, const std::string& shown) {
  const auto bad = [&](const std::string& what) -> JobSpec {
    throw InputError(shown + ": expected " + what + " (the job.json a survival job writes)");
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return bad("valid JSON");
  }
  if (!j.is_object() || j.value("program", "") != "survival") return bad("\"program\": \"survival\"");
  if (!j.contains("format") || j["format"] != kJobFormat) {
    return bad("\"format\": " + std::to_string(kJobFormat) + ", the format this program writes");
  }
  JobSpec spec;
  try {
    for (const auto& s : j.at("selections")) {
      const std::string name = s.get<std::string>();
      if (name != "embodied" && name != "centralized") return bad("selections of embodied or centralized");
      spec.selections.push_back(name);
    }
    spec.threads = j.at("threads").get<int>();
    spec.shard = {j.at("shard").at("index").get<int>(), j.at("shard").at("count").get<int>()};
    spec.record = j.at("record").get<bool>();
    spec.model = j.at("model").get<std::string>();
    spec.checkpoint_every = j.value("checkpoint_every", 0);
  } catch (const nlohmann::json::exception&) {
    return bad("selections, threads, shard.index, shard.count, record, model and an integer checkpoint_every");
  }
  if (spec.checkpoint_every < 0) return bad("checkpoint_every >= 0");
  if (spec.selections.empty() || spec.threads < 1 || spec.shard.index < 1 || spec.shard.index > spec.shard.count ||
      spec.shard.count > kMaxShards) {
    return bad("at least one selection, threads >= 1 and 1 <= shard.index <= shard.count");
  }
  if (spec.model.size() != 16 || spec.model.find_first_not_of("0123456789abcdef") != std::string::npos) {
    return bad("a model fingerprint of 16 hex digits");
  }
  return spec;
}

// Reads FOLDER/job.json. Throws InputError naming the file and what was expected.
inline JobSpec read_job_file(const std::filesystem::path& folder) {
  const auto file = folder / "job.json";
  return parse_job_json(read_input_file(file, "job file"), printable(file.string(), 300));
}

// Reads FOLDER/config.json (as the job wrote it) into the configuration it holds, validated. Throws InputError
// or ConfigError naming the file.
inline SurvivalConfig read_job_config(const std::filesystem::path& folder) {
  return load_config_file((folder / "config.json").string());
}

// Whether run `job` has finished in `folder`: its runs/SEL_runRRR.json exists.
inline bool run_finished(const std::filesystem::path& folder, const RunJob& job) {
  const std::string selection(embevo::selection_scheme_name(job.config.evolution.selection));
  std::error_code error;
  return std::filesystem::is_regular_file(folder / "runs" / (run_file_stem(selection, job.run) + ".json"), error);
}

// How the job's wall-clock fields are filled: its wall time, and the agent-steps computed in it, the rate's
// numerator (a resumed job computed only its unfinished runs; < 0: all of the job's).
struct JobClock {
  double wall_seconds = 0.0;
  std::int64_t computed_agent_steps = -1;
};

// Writes generations.csv and then summary.json of `jobs` (the job's or the shard's runs, make_jobs order) from
// their files under FOLDER/runs/, every run finished. Throws InputError naming a run's file that is missing or
// not what the job writes, OutputError when a file cannot be written.
inline void write_job_outputs(const std::filesystem::path& folder, const SurvivalConfig& config, const JobSpec& spec,
                              const std::vector<RunJob>& jobs, const JobClock& clock) {
  constexpr std::size_t kMaxRunFileBytes = std::size_t{1} << 30;
  std::string csv = generations_csv_header();
  const std::string header = csv;
  std::int64_t agent_steps = 0;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  std::map<std::string, std::vector<nlohmann::ordered_json>> by_selection;
  for (const RunJob& job : jobs) {
    const std::string selection(embevo::selection_scheme_name(job.config.evolution.selection));
    const auto stem = folder / "runs" / run_file_stem(selection, job.run);
    const std::string rows = read_input_file(stem.string() + ".csv", "run file", kMaxRunFileBytes);
    if (rows.compare(0, header.size(), header) != 0) {
      throw InputError(printable(stem.string() + ".csv", 300) + ": expected the header of generations.csv first");
    }
    csv.append(rows, header.size());
    const std::string json_file = stem.string() + ".json";
    nlohmann::ordered_json entry;
    try {
      entry = nlohmann::ordered_json::parse(read_input_file(json_file, "run file", kMaxRunFileBytes));
      if (entry.at("selection") != selection || entry.at("run") != job.run) throw std::invalid_argument("");
      agent_steps += entry.at("agent_steps").get<std::int64_t>();
    } catch (const InputError&) {
      throw;
    } catch (const std::exception&) {
      throw InputError(printable(json_file, 300) + ": expected the summary of " + selection + " run " +
                       std::to_string(job.run) + ", as a survival job writes it");
    }
    by_selection[selection].push_back(entry.at("final"));
    runs.push_back(std::move(entry));
  }
  write_file_atomically(folder / "generations.csv", csv);

  nlohmann::ordered_json summary;
  summary["program"] = "survival";
  summary["selections"] = spec.selections;
  summary["master_seed"] = config.run.seed;
  summary["threads"] = spec.threads;
  if (spec.shard.count > 1) summary["shard"] = shard_text(spec.shard);
  summary["wall_seconds"] = clock.wall_seconds;
  summary["agent_steps"] = agent_steps;
  const std::int64_t computed = clock.computed_agent_steps < 0 ? agent_steps : clock.computed_agent_steps;
  summary["agent_steps_per_second"] = clock.wall_seconds > 0 ? static_cast<double>(computed) / clock.wall_seconds : 0.0;
  summary["runs"] = runs;
  nlohmann::ordered_json finals = nlohmann::ordered_json::object();
  for (const auto& [selection, list] : by_selection) {
    double repro = 0.0, batteries = 0.0;
    for (const auto& last : list) {
      if (last.empty()) continue;
      repro += last.at("reproductive_matings_mean").get<double>();
      batteries += last.at("batteries_mean").get<double>();
    }
    const auto k = static_cast<double>(list.size());
    finals[selection] = {{"reproductive_matings_mean_over_runs", repro / k},
                         {"batteries_mean_over_runs", batteries / k}};
  }
  summary["final"] = finals;
  write_file_atomically(folder / "summary.json", summary.dump(2) + "\n");
}

}  // namespace survival
