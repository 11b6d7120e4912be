// survival's ways to fill a job's folder (docs/CLUSTER.md): a new job (the whole run list, or one --shard of it;
// or a --sweep, a job per point in sub-folders), --resume DIR, which finishes a job that was killed (its finished
// runs kept, the others run again from their start: a run depends on its seed only), and --merge DIR... --out
// DIR, which joins the folders of a job's shards into the folder the whole job would have written. All end with
// write_job_outputs(), so that the bytes are the same except the wall-clock fields. How the runs are run
// (threads: run_pending; MPI ranks: survival_mpi) is the caller's.
#pragma once

#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/job_folder.hpp"
#include "survival/experiment/model_fingerprint.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/experiment/run_checkpoint.hpp"
#include "survival/experiment/sweep_file.hpp"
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
#include <optional>
#include <string>
#include <system_error>
#include <utility>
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

// A job's runs' checkpoints (run_checkpoint.hpp) in OUT/FOLDER/checkpoints/: every `every` generations (0: none),
// and a run whose checkpoint is there goes on from it.
struct JobCheckpoints {
  int every = 0;
  std::string model;  // model_fingerprint(), computed once
};

// Writes the state of a run of the job in `out`, saved after `generation`, as its checkpoint.
inline void save_run_checkpoint(const std::filesystem::path& out, const RunJob& job, const JobCheckpoints& c,
                                int generation, const std::string& state) {
  write_checkpoint(checkpoint_file(out / job.folder, job), checkpoint_identity(job, c.model), generation, state);
}

// What a run of the job in `out` checkpoints and resumes from.
inline RunCheckpoints run_checkpoints(const std::filesystem::path& out, const RunJob& job, const JobCheckpoints& c) {
  RunCheckpoints run;
  const auto file = checkpoint_file(out / job.folder, job);
  std::error_code error;
  if (std::filesystem::exists(file, error)) run.resume = read_checkpoint(file, checkpoint_identity(job, c.model)).state;
  run.every = c.every;
  run.save = [out, job, c](int generation, const std::string& state) {
    save_run_checkpoint(out, job, c, generation, state);
  };
  return run;
}

// A finished run's checkpoint is no longer needed (its files are written).
inline void remove_checkpoint(const std::filesystem::path& out, const RunJob& job) {
  std::error_code error;
  (void)std::filesystem::remove(checkpoint_file(out / job.folder, job), error);
}

// Runs `pending` on `threads` threads, writing each run's files into OUT/job.folder as the run finishes (then
// removing its checkpoint). Returns the agent-steps computed.
inline std::int64_t run_pending(const std::filesystem::path& out, const std::vector<RunJob>& pending, int threads,
                                bool quiet, const JobCheckpoints& checkpoints = {}) {
  std::int64_t steps = 0;
  CheckpointsFor checkpoints_for;
  if (!checkpoints.model.empty()) {
    checkpoints_for = [&](const RunJob& job) { return run_checkpoints(out, job, checkpoints); };
  }
  (void)run_jobs(
      pending, threads, quiet,
      [&](const RunJob& job, const RunResult& r) {
        write_output_files(out / job.folder, run_output_files(r, paper_genotype_layout(job.config.genotype)));
        if (checkpoints_for) remove_checkpoint(out, job);
        steps += r.computed_agent_steps();
      },
      /*keep_results=*/false, checkpoints_for);
  return steps;
}

// The temporaries a killed job left in its folder and its runs/ and populations/.
inline void remove_job_temporaries(const std::filesystem::path& folder) {
  for (const char* sub : {"", "runs", "populations", kCheckpointFolder}) {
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

// Whether `folder` holds a sweep (its sweep.json).
inline bool is_sweep_folder(const std::filesystem::path& folder) {
  std::error_code error;
  return std::filesystem::exists(folder / "sweep.json", error);
}

// One job of a JobRun: the output folder itself (folder "") or a sweep point's sub-folder.
struct JobPart {
  std::string folder;
  SurvivalConfig config;  // run.threads as the job runs
  JobSpec spec;
  std::vector<RunJob> jobs;  // its (or its shard's) runs, in make_jobs order, each with `folder` set
};

inline JobPart make_part(const std::string& folder, const SurvivalConfig& config, const JobSpec& spec) {
  JobPart part{folder, config, spec, shard_jobs(make_jobs(config, spec.selections), spec.shard)};
  for (auto& j : part.jobs) j.folder = folder;
  return part;
}

// A job (or a sweep's jobs) ready to run: the output folder open and locked, each part's config.json and
// job.json written, and the runs still to do. finish_job() runs them and writes the jobs' files.
struct JobRun {
  std::vector<JobPart> parts;
  std::vector<RunJob> pending;  // the parts' unfinished runs, in part order
  OutputFolder out;
  int threads = 1;
  JobCheckpoints checkpoints;  // the job's --checkpoint-every, and the model fingerprint its checkpoints carry
};

namespace detail {

// A part's config.json and job.json, in its folder (created).
inline void write_part_start(const OutputFolder& out, const JobPart& part) {
  const auto dir = out.path() / part.folder;
  std::error_code error;
  if (std::filesystem::create_directories(dir, error)) sync_folder(dir.parent_path());
  if (error) throw OutputError(printable(dir.string(), 300) + ": cannot create the folder (" + error.message() + ")");
  // run.threads does not change any result, so config.json records the default (job.json and summary.json
  // have the count): the same run gives the same config.json whatever --threads is. With two schemes it holds
  // the first's selection.
  SurvivalConfig written = part.config;
  written.evolution.selection = embevo::selection_scheme_from_name(part.spec.selections.front());
  written.run.threads = RunConfig{}.threads;
  write_file_atomically(dir / "config.json", config_json(written));
  write_file_atomically(dir / "job.json", job_json(part.spec));
}

inline std::vector<RunJob> all_pending(const std::vector<JobPart>& parts, const std::filesystem::path& out) {
  std::vector<RunJob> pending;
  for (const auto& part : parts) {
    for (const RunJob& j : part.jobs) {
      if (!run_finished(out / part.folder, j)) pending.push_back(j);
    }
  }
  return pending;
}

}  // namespace detail

// The job survival's flags describe (--selection, --shard, --sweep, the config and model flags), every check
// made before anything is written: each scheme's configuration (and each point's), the world's and the
// scheduler's checks. `before_open(config, jobs)` may check more (survival's replay) and mark the jobs of a job
// without --sweep before the folder is opened.
template <class BeforeOpen>
inline JobRun start_new_job(const CommandLine& cli, const ProgramOptions& o, ProgramState& state,
                            BeforeOpen&& before_open) {
  const SurvivalConfig base = cli.resolve();
  Shard shard;
  if (!o.shard.empty()) shard = parse_shard(o.shard);
  if (o.record.enabled() && shard.count > 1) {
    throw InputError("--record: cannot be given with --shard (record the run from a job without --shard)");
  }
  if (o.record.enabled() && !o.sweep.empty()) {
    throw InputError("--record: cannot be given with --sweep (record the run from a job of the point's config)");
  }
  if (o.record.enabled() && o.checkpoint_every > 0) {
    throw InputError("--checkpoint-every: cannot be given with --record (a job that records a replay is not "
                     "resumed, so its checkpoints would serve nothing)");
  }
  const std::string model = model_fingerprint();
  const auto spec_of = [&](const SurvivalConfig& config) {
    JobSpec spec;
    spec.model = model;
    spec.selections = survival_selections(o, config);
    spec.threads = base.run.threads;
    spec.shard = shard;
    spec.record = o.record.enabled();
    spec.checkpoint_every = o.checkpoint_every;
    return spec;
  };
  std::vector<JobPart> parts;
  std::optional<Sweep> sweep;
  if (o.sweep.empty()) {
    parts.push_back(make_part("", base, spec_of(base)));
  } else {
    sweep = read_sweep_file(o.sweep);
    for (const auto& point : sweep->points) {
      const SurvivalConfig config = point_config(base, *sweep, point, o.sweep);
      parts.push_back(make_part(point.name, config, spec_of(config)));
    }
  }
  for (const auto& part : parts) {
    for (const auto& job : make_jobs(part.config, part.spec.selections)) {
      if (job.run != 0) continue;
      cli.check(job.config);
      check_runnable(job.config);
    }
  }
  if (!sweep) before_open(base, parts.front().jobs);
  JobRun run{std::move(parts), {}, OutputFolder::open(cli.out(), cli.existing_output()), base.run.threads,
             {o.checkpoint_every, o.checkpoint_every > 0 ? model : std::string()}};
  state.started = true;
  if (sweep) write_file_atomically(run.out / "sweep.json", sweep_json(*sweep));
  for (const auto& part : run.parts) detail::write_part_start(run.out, part);
  for (const auto& part : run.parts) run.pending.insert(run.pending.end(), part.jobs.begin(), part.jobs.end());
  return run;
}

// The job (or sweep) in `folder` (survival --resume DIR), to be finished: its finished runs kept, the
// temporaries a kill left removed. Throws InputError / ConfigError before anything is written (no job there, a
// job that recorded a replay, a folder another program holds).
inline JobRun resume_job(const std::filesystem::path& folder, ProgramState& state) {
  check_output_folder(folder, ExistingOutput::resume, "--resume");
  std::vector<JobPart> parts;
  const std::string model = model_fingerprint();
  const auto add = [&](const std::string& sub) {
    const RecordedJob job = read_recorded_job(folder / sub);
    if (job.spec.model != model) {
      throw InputError(printable((folder / sub / "job.json").string(), 300) +
                       ": expected a job of this build's model (fingerprint " + model + "), but a build that computes "
                       "another (" + job.spec.model + ") started it: finish it with that build, or start it again");
    }
    if (job.spec.record) {
      throw InputError(printable((folder / sub / "job.json").string(), 300) +
                       ": the job records a replay (--record), which --resume does not redo; start it again instead");
    }
    parts.push_back(make_part(sub, job.config, job.spec));
  };
  if (is_sweep_folder(folder)) {
    for (const auto& point : read_sweep_folder(folder.string()).points) add(point.name);
  } else {
    add("");
  }
  for (const auto& part : parts) check_jobs_runnable(part.jobs);
  // Every checkpoint of an unfinished run is read once here, so that one of another configuration, format or
  // build, or a damaged one, stops the job before anything is written or run.
  for (const auto& part : parts) {
    for (const RunJob& j : part.jobs) {
      const auto file = checkpoint_file(folder / part.folder, j);
      std::error_code error;
      if (std::filesystem::exists(file, error) && !run_finished(folder / part.folder, j)) {
        (void)read_checkpoint(file, checkpoint_identity(j, model));
      }
    }
  }
  JobRun run{std::move(parts), {}, OutputFolder::open(folder, ExistingOutput::resume, "--resume"), 1,
             {0, model}};
  state.started = true;
  run.threads = run.parts.front().config.run.threads;
  run.checkpoints.every = run.parts.front().spec.checkpoint_every;
  for (const auto& part : run.parts) {
    remove_job_temporaries(run.out.path() / part.folder);
    for (const RunJob& j : part.jobs) {  // a kill between a run's last file and its checkpoint's removal
      if (run_finished(run.out.path() / part.folder, j)) remove_checkpoint(run.out.path(), j);
    }
  }
  run.pending = detail::all_pending(run.parts, run.out.path());
  return run;
}

// What finish_job() reports.
struct JobDone {
  std::size_t runs = 0;      // run now
  std::size_t finished = 0;  // finished before (a resumed job)
  std::int64_t agent_steps = 0;
  double wall_seconds = 0.0;
};

// Runs `job.pending` with `runner(job)` (which writes each run's files into its folder as the run finishes and
// returns the agent-steps it computed), then writes every part's generations.csv and summary.json.
template <class Runner>
inline JobDone finish_job(JobRun& job, Runner&& runner) {
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t steps = runner(static_cast<const JobRun&>(job));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t total = 0;
  for (const auto& part : job.parts) {
    write_job_outputs(job.out.path() / part.folder, part.config, part.spec, part.jobs, {wall, steps});
    std::error_code error;  // every run is finished: the checkpoints' folder is empty
    (void)std::filesystem::remove_all(job.out.path() / part.folder / kCheckpointFolder, error);
    total += part.jobs.size();
  }
  return {job.pending.size(), total - job.pending.size(), steps, wall};
}

// The program's last line on stderr.
inline void print_job_done(const char* program, const JobRun& job, const JobDone& done) {
  std::fprintf(stderr, "%s: %zu run(s)", program, done.runs);
  if (job.parts.size() > 1 || !job.parts.front().folder.empty()) {
    std::fprintf(stderr, " of %zu point(s)", job.parts.size());
  }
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

// One job's merge, checked: the shards' folders of that job (`shards`, shown as given), which shard holds each
// run, and the merged job.json.
struct MergePlan {
  std::vector<std::filesystem::path> shards;
  RecordedJob first;
  JobSpec spec;                    // shard 1/1
  std::vector<RunJob> all;         // the whole job's runs
  std::vector<std::size_t> owner;  // the shard holding each
};

inline MergePlan plan_merge(const std::vector<std::filesystem::path>& shards) {
  std::vector<RecordedJob> parts;
  for (const auto& folder : shards) {
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) {
      throw InputError("--merge: expected a shard's output folder, but \"" + printable(folder.string(), 300) +
                       "\" is not a folder");
    }
    parts.push_back(read_recorded_job(folder));
  }
  const std::string name0 = printable(shards[0].string(), 300);
  const RecordedJob& first = parts.front();
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string shown = printable(shards[i].string(), 300);
    if (parts[i].config_text != first.config_text) {
      throw InputError(shown + "/config.json: expected the configuration of " + name0 +
                       "/config.json (the shards of one job have the same), but they differ");
    }
    if (parts[i].spec.model != first.spec.model) {
      throw InputError(shown + "/job.json: expected a shard of the build that ran " + name0 + " (model fingerprint " +
                       first.spec.model + "), but another build (" + parts[i].spec.model +
                       ") ran it: its runs are of another model or arithmetic");
    }
    JobSpec same = parts[i].spec;
    same.shard.index = first.spec.shard.index;
    same.checkpoint_every = first.spec.checkpoint_every;  // checkpoints change no result
    if (!(same == first.spec)) {
      throw InputError(shown + "/job.json: expected the flags of " + name0 +
                       "/job.json (the same --selection, --threads and shard count N of --shard K/N), but they differ");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (parts[k].spec.shard.index == parts[i].spec.shard.index) {
        throw InputError("--merge: " + shown + " is shard " + shard_text(parts[i].spec.shard) + ", as " +
                         printable(shards[k].string(), 300) + " is: a shard given twice");
      }
    }
  }
  if (first.spec.record) throw InputError(name0 + "/job.json: the job records a replay (--record); shards do not");
  MergePlan plan{shards, first, first.spec, make_jobs(first.config, first.spec.selections), {}};
  plan.spec.shard = Shard{};
  plan.owner.resize(plan.all.size());
  for (std::size_t j = 0; j < plan.all.size(); ++j) {
    const std::string selection(embevo::selection_scheme_name(plan.all[j].config.evolution.selection));
    const std::string file = "runs/" + run_file_stem(selection, plan.all[j].run) + ".json";
    std::vector<std::size_t> holders;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (run_finished(shards[i], plan.all[j])) holders.push_back(i);
    }
    if (holders.empty()) {
      throw InputError("--merge: " + selection + " run " + std::to_string(plan.all[j].run) +
                       " is missing: no shard folder given holds " + file + " (" + std::to_string(parts.size()) +
                       " shard(s) given of " + std::to_string(first.spec.shard.count) +
                       "; a shard killed early can be finished with --resume)");
    }
    if (holders.size() > 1) {
      throw InputError("--merge: " + selection + " run " + std::to_string(plan.all[j].run) + " is in two shards, " +
                       printable(shards[holders[0]].string(), 300) + " and " +
                       printable(shards[holders[1]].string(), 300) + ": a run duplicated");
    }
    plan.owner[j] = holders[0];
  }
  check_jobs_runnable(plan.all);
  return plan;
}

// Writes the merged job of `plan` into `dir`: config.json, job.json, every run's files, then generations.csv
// and summary.json.
inline void write_merge(const std::filesystem::path& dir, const MergePlan& plan) {
  std::error_code error;
  if (std::filesystem::create_directories(dir, error)) sync_folder(dir.parent_path());
  if (error) throw OutputError(printable(dir.string(), 300) + ": cannot create the folder (" + error.message() + ")");
  write_file_atomically(dir / "config.json", plan.first.config_text);
  write_file_atomically(dir / "job.json", job_json(plan.spec));
  double wall = 0.0;
  for (const auto& shard : plan.shards) wall = std::max(wall, shard_wall_seconds(shard));
  for (std::size_t j = 0; j < plan.all.size(); ++j) {
    const std::string selection(embevo::selection_scheme_name(plan.all[j].config.evolution.selection));
    const std::filesystem::path& from = plan.shards[plan.owner[j]];
    std::vector<OutputFile> files;
    for (const auto& path : run_file_paths(from, run_file_stem(selection, plan.all[j].run))) {
      files.push_back({path, read_input_file(from / path, "run file", std::size_t{1} << 30)});
    }
    write_output_files(dir, files);
  }
  write_job_outputs(dir, plan.first.config, plan.spec, plan.all, {wall, -1});
}

}  // namespace detail

// survival --merge DIR... --out OUT [--force] [--quiet]: OUT gets the files the whole job (or sweep) would have
// written. Refuses (InputError, before anything is written) shards of different configurations, flags or
// sweeps, a shard given twice, a run that no shard holds or that two hold, and an OUT that is one of the shards.
inline void merge_shards(const std::vector<std::string>& shards, const std::filesystem::path& out_path,
                         ExistingOutput policy, ProgramState& state) {
  std::vector<std::filesystem::path> folders;
  for (const auto& dir : shards) {
    if (detail::same_folder(dir, out_path)) {
      throw InputError("--out: expected a folder other than the shards, but it is the shard " + printable(dir, 300));
    }
    folders.emplace_back(dir);
  }
  std::vector<std::pair<std::string, detail::MergePlan>> plans;  // (sub-folder, plan)
  std::string sweep_text;
  if (is_sweep_folder(folders.front())) {
    sweep_text = read_input_file(folders.front() / "sweep.json", "sweep file", kMaxSweepFileBytes);
    for (std::size_t i = 1; i < folders.size(); ++i) {
      const bool same = is_sweep_folder(folders[i]) &&
                        read_input_file(folders[i] / "sweep.json", "sweep file", kMaxSweepFileBytes) == sweep_text;
      if (!same) {
        throw InputError(printable(shards[i], 300) + "/sweep.json: expected the sweep of " + printable(shards[0], 300) +
                         "/sweep.json (the shards of one sweep have the same)");
      }
    }
    for (const auto& point : read_sweep_folder(shards.front()).points) {
      std::vector<std::filesystem::path> sub;
      for (const auto& f : folders) sub.push_back(f / point.name);
      plans.emplace_back(point.name, detail::plan_merge(sub));
    }
  } else {
    plans.emplace_back("", detail::plan_merge(folders));
  }
  const OutputFolder out = OutputFolder::open(out_path, policy);
  state.started = true;
  if (!sweep_text.empty()) write_file_atomically(out / "sweep.json", sweep_text);
  std::size_t runs = 0;
  for (const auto& [sub, plan] : plans) {
    detail::write_merge(out.path() / sub, plan);
    runs += plan.all.size();
  }
  std::fprintf(stderr, "survival: merged %zu shard(s), %zu run(s), into %s\n", shards.size(), runs,
               printable(out.path().string(), 300).c_str());
}

}  // namespace survival
