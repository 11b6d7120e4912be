// survival's ways to fill a job's folder (docs/CLUSTER.md), besides starting a job: --resume DIR finishes a job
// that was killed (its finished runs kept, the others run again from their start: a run depends on its seed
// only), and --merge DIR... --out DIR joins the folders of a job's shards (--shard K/N) into the folder the
// whole job would have written. Both end as a job does, with write_job_outputs(), so that the bytes are the same
// except the wall-clock fields.
#pragma once

#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/job_folder.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"
#include "survival/task/genotype_layout.hpp"

#include <embevo/evolution/genotype.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace survival {

// Throws InputError unless every option given on `cli` is one of `allowed` (`flag` among them): --resume and
// --merge take the job from their folders, so a flag that would change it is refused, not ignored.
inline void require_only(const CommandLine& cli, const std::string& flag, const std::vector<std::string>& allowed) {
  for (const std::string& given : cli.given_in_order("--")) {
    if (std::find(allowed.begin(), allowed.end(), given) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) {
      if (a != flag) list += (list.empty() ? "" : ", ") + a;
    }
    throw InputError(given + ": cannot be given with " + flag + ", which takes the job from its folder(s); with " +
                     flag + " only " + list + " may be given");
  }
}

// The schemes' first runs checked as a job checks them before it writes anything (check_runnable).
inline void check_jobs_runnable(const std::vector<RunJob>& jobs) {
  std::vector<embevo::SelectionScheme> checked;
  for (const RunJob& job : jobs) {
    const auto scheme = job.config.evolution.selection;
    if (std::find(checked.begin(), checked.end(), scheme) != checked.end()) continue;
    check_runnable(job.config);
    checked.push_back(scheme);
  }
}

// Runs `pending` on `threads` threads, writing each run's files into `folder` as the run finishes. Returns
// the agent-steps computed. (survival_mpi spreads them over ranks instead.)
inline std::int64_t run_pending(const std::filesystem::path& folder, const std::vector<RunJob>& pending, int threads,
                                bool quiet, const embevo::GenotypeLayout& layout) {
  std::int64_t steps = 0;
  (void)run_jobs(pending, threads, quiet, [&](const RunResult& r) {
    write_output_files(folder, run_output_files(r, layout));
    steps += r.agent_steps;
  });
  return steps;
}

// The temporaries a killed job left in its folder and its runs/ and populations/.
inline void remove_job_temporaries(const std::filesystem::path& folder) {
  for (const char* sub : {"", "runs", "populations"}) {
    std::error_code error;
    const auto dir = std::string(sub).empty() ? folder : folder / sub;
    if (std::filesystem::is_directory(dir, error)) (void)remove_stale_temporaries(dir, true);
  }
}

// A job as its folder describes it: config.json (run.threads restored from job.json) and job.json.
struct RecordedJob {
  SurvivalConfig config;
  JobSpec spec;
  std::string config_text;  // config.json's bytes
};

inline RecordedJob read_recorded_job(const std::filesystem::path& folder) {
  RecordedJob job;
  job.spec = read_job_file(folder);
  job.config_text = read_input_file(folder / "config.json", "config file", kMaxConfigFileBytes);
  job.config = read_job_config(folder);
  job.config.run.threads = job.spec.threads;
  return job;
}

// A job ready to run: its folder open and locked, config.json and job.json in it, and the runs it still has to
// do. How they are run (threads, MPI ranks) is the caller's; finish_job() then writes the job's files.
struct JobRun {
  SurvivalConfig config;
  JobSpec spec;
  std::vector<RunJob> jobs;     // the job's (or shard's) runs, in make_jobs order
  std::vector<RunJob> pending;  // those not finished yet
  OutputFolder out;
  embevo::GenotypeLayout layout;
};

// The job survival's flags describe (--selection, --shard, the config and model flags), every check made before
// anything is written: each scheme's configuration, the world's and the scheduler's checks.
// `before_open(config, jobs)` may check more (survival's replay) and mark jobs before the folder is opened and
// config.json and job.json are written.
template <class BeforeOpen>
inline JobRun start_new_job(const CommandLine& cli, const ProgramOptions& o, ProgramState& state,
                            BeforeOpen&& before_open) {
  SurvivalConfig config = cli.resolve();
  JobSpec spec;
  spec.selections = survival_selections(o, config);
  spec.threads = config.run.threads;
  if (!o.shard.empty()) spec.shard = parse_shard(o.shard);
  spec.record = o.record.enabled();
  if (spec.record && spec.shard.count > 1) {
    throw InputError("--record: cannot be given with --shard (record the run from a job without --shard)");
  }
  const std::vector<RunJob> all = make_jobs(config, spec.selections);
  std::vector<RunJob> jobs = shard_jobs(all, spec.shard);
  for (const auto& job : all) {
    if (job.run != 0) continue;
    cli.check(job.config);
    check_runnable(job.config);
  }
  before_open(static_cast<const SurvivalConfig&>(config), jobs);
  OutputFolder out = OutputFolder::open(cli.out(), cli.existing_output());
  state.started = true;
  // run.threads does not change any result, so config.json records the default (job.json and summary.json
  // have the count): the same run gives the same config.json whatever --threads is.
  SurvivalConfig written = all.front().config;  // with the first scheme's selection
  written.run.threads = RunConfig{}.threads;
  write_file_atomically(out / "config.json", config_json(written));
  write_file_atomically(out / "job.json", job_json(spec));
  std::vector<RunJob> pending = jobs;
  embevo::GenotypeLayout layout = paper_genotype_layout(config.genotype);
  return {std::move(config), std::move(spec), std::move(jobs), std::move(pending), std::move(out), std::move(layout)};
}

// The job in `folder` (survival --resume DIR), to be finished: its finished runs kept, the temporaries a kill
// left removed. Throws InputError / ConfigError before anything is written (no job there, a job that recorded a
// replay, a folder another program holds).
inline JobRun resume_job(const std::filesystem::path& folder, ProgramState& state) {
  check_output_folder(folder, ExistingOutput::resume, "--resume");
  RecordedJob job = read_recorded_job(folder);
  if (job.spec.record) {
    throw InputError(printable((folder / "job.json").string(), 300) +
                     ": the job records a replay (--record), which --resume does not redo; start it again instead");
  }
  std::vector<RunJob> jobs = shard_jobs(make_jobs(job.config, job.spec.selections), job.spec.shard);
  check_jobs_runnable(jobs);
  OutputFolder out = OutputFolder::open(folder, ExistingOutput::resume, "--resume");
  state.started = true;
  remove_job_temporaries(out.path());
  std::vector<RunJob> pending;
  for (const RunJob& j : jobs) {
    if (!run_finished(out.path(), j)) pending.push_back(j);
  }
  embevo::GenotypeLayout layout = paper_genotype_layout(job.config.genotype);
  return {std::move(job.config), std::move(job.spec), std::move(jobs), std::move(pending), std::move(out),
          std::move(layout)};
}

// What finish_job() reports.
struct JobDone {
  std::size_t runs = 0;      // run now
  std::size_t finished = 0;  // finished before (a resumed job)
  std::int64_t agent_steps = 0;
  double wall_seconds = 0.0;
};

// Runs `job.pending` with `runner(job)` (which writes each run's files into the folder as the run finishes and
// returns the agent-steps it computed), then writes generations.csv and summary.json.
template <class Runner>
inline JobDone finish_job(JobRun& job, Runner&& runner) {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t steps = runner(job);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_job_outputs(job.out.path(), job.config, job.spec, job.jobs, {wall, steps});
  return {job.pending.size(), job.jobs.size() - job.pending.size(), steps, wall};
}

// The program's last line on stderr.
inline void print_job_done(const char* program, const JobRun& job, const JobDone& done) {
  std::fprintf(stderr, "%s: %zu run(s)", program, done.runs);
  if (done.finished > 0) std::fprintf(stderr, " (resumed: %zu finished before)", done.finished);
  std::fprintf(stderr, ", %lld agent-steps in %.1f s (%.2f M agent-steps/s); outputs in %s\n",
               static_cast<long long>(done.agent_steps), done.wall_seconds,
               done.wall_seconds > 0 ? static_cast<double>(done.agent_steps) / done.wall_seconds / 1e6 : 0.0,
               printable(job.out.path().string(), 300).c_str());
}

namespace detail {

inline bool same_folder(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code error;
  return std::filesystem::equivalent(a, b, error) && !error;
}

// The wall_seconds of a shard's summary.json, or 0 when it has none (a shard killed after its last run).
inline double shard_wall_seconds(const std::filesystem::path& folder) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(folder / "summary.json", error)) return 0.0;
  try {
    const auto j = nlohmann::json::parse(read_input_file(folder / "summary.json", "summary file"));
    return j.at("wall_seconds").get<double>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(printable((folder / "summary.json").string(), 300) +
                     ": expected the summary.json a survival job writes, with its wall_seconds");
  }
}

// The files of run `stem` in `folder`, in the order a job writes them: its populations, runs/STEM.csv and last
// runs/STEM.json.
inline std::vector<std::string> run_file_paths(const std::filesystem::path& folder, const std::string& stem) {
  std::vector<std::string> populations;
  std::error_code error;
  const auto dir = folder / "populations";
  if (std::filesystem::is_directory(dir, error)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(stem + "_gen", 0) == 0 && name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0) {
        populations.push_back("populations/" + name);
      }
    }
  }
  std::sort(populations.begin(), populations.end());
  populations.push_back("runs/" + stem + ".csv");
  populations.push_back("runs/" + stem + ".json");
  return populations;
}

}  // namespace detail

// survival --merge DIR... --out OUT [--force] [--quiet]: OUT gets the files the whole job would have written.
// Refuses (InputError, before anything is written) shards of different configurations or flags, a shard given
// twice, a run that no shard holds or that two hold, and an OUT that is one of the shards.
inline void merge_shards(const std::vector<std::string>& shards, const std::filesystem::path& out_path,
                         ExistingOutput policy, ProgramState& state) {
  std::vector<RecordedJob> parts;
  for (const auto& dir : shards) {
    const std::filesystem::path folder(dir);
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) {
      throw InputError("--merge: expected a shard's output folder, but \"" + printable(dir, 300) +
                       "\" is not a folder");
    }
    if (detail::same_folder(folder, out_path)) {
      throw InputError("--out: expected a folder other than the shards, but it is the shard " + printable(dir, 300));
    }
    parts.push_back(read_recorded_job(folder));
  }
  const RecordedJob& first = parts.front();
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string shown = printable(shards[i], 300);
    if (parts[i].config_text != first.config_text) {
      throw InputError(shown + "/config.json: expected the configuration of " + printable(shards[0], 300) +
                       "/config.json (the shards of one job have the same), but they differ");
    }
    JobSpec same = parts[i].spec;
    same.shard.index = first.spec.shard.index;
    if (!(same == first.spec)) {
      throw InputError(shown + "/job.json: expected the flags of " + printable(shards[0], 300) +
                       "/job.json (the same --selection, --threads and shard count N of --shard K/N), but they differ");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (parts[k].spec.shard.index == parts[i].spec.shard.index) {
        throw InputError("--merge: " + shown + " is shard " + shard_text(parts[i].spec.shard) + ", as " +
                         printable(shards[k], 300) + " is: a shard given twice");
      }
    }
  }
  if (first.spec.record) {
    throw InputError(printable(shards[0], 300) + "/job.json: the job records a replay (--record); shards do not");
  }
  const std::vector<RunJob> all = make_jobs(first.config, first.spec.selections);
  std::vector<std::size_t> owner(all.size());
  for (std::size_t j = 0; j < all.size(); ++j) {
    const std::string selection(embevo::selection_scheme_name(all[j].config.evolution.selection));
    const std::string file = "runs/" + run_file_stem(selection, all[j].run) + ".json";
    std::vector<std::size_t> holders;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (run_finished(shards[i], all[j])) holders.push_back(i);
    }
    if (holders.empty()) {
      throw InputError("--merge: " + selection + " run " + std::to_string(all[j].run) +
                       " is missing: no shard folder given holds " + file + " (" + std::to_string(parts.size()) +
                       " shard(s) given of " + std::to_string(first.spec.shard.count) +
                       "; a shard killed early can be finished with --resume)");
    }
    if (holders.size() > 1) {
      throw InputError("--merge: " + selection + " run " + std::to_string(all[j].run) + " is in two shards, " +
                       printable(shards[holders[0]], 300) + " and " + printable(shards[holders[1]], 300) +
                       ": a run duplicated");
    }
    owner[j] = holders[0];
  }
  check_jobs_runnable(all);

  const OutputFolder out = OutputFolder::open(out_path, policy);
  state.started = true;
  write_file_atomically(out / "config.json", first.config_text);
  JobSpec spec = first.spec;
  spec.shard = Shard{};
  write_file_atomically(out / "job.json", job_json(spec));
  double wall = 0.0;
  for (const auto& dir : shards) wall = std::max(wall, detail::shard_wall_seconds(dir));
  for (std::size_t j = 0; j < all.size(); ++j) {
    const std::string selection(embevo::selection_scheme_name(all[j].config.evolution.selection));
    const std::filesystem::path from(shards[owner[j]]);
    std::vector<OutputFile> files;
    for (const auto& path : detail::run_file_paths(from, run_file_stem(selection, all[j].run))) {
      files.push_back({path, read_input_file(from / path, "run file", std::size_t{1} << 30)});
    }
    write_output_files(out.path(), files);
  }
  write_job_outputs(out.path(), first.config, spec, all, {wall, -1});
  std::fprintf(stderr, "survival: merged %zu shard(s), %zu run(s), into %s\n", parts.size(), all.size(),
               printable(out.path().string(), 300).c_str());
}

}  // namespace survival
