// survival: embodied evolution of the learning ability on the Cyber Rodent survival task (Sections 2-4), with
// the paper's embodied selection or the centralized baseline (Section 3.6). Writes config.json, job.json,
// populations/ and runs/ (each run's files, as it finishes), then generations.csv and summary.json into --out
// (docs/OUTPUTS.md). --shard K/N runs one slice of the runs, --merge joins the shards' folders, and --resume
// finishes a killed job (docs/CLUSTER.md).
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/job_folder.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/experiment/survival_job.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"
#include "survival/replay/evolution_replay.hpp"
#include "survival/replay/replay_format.hpp"
#include "survival/replay/replay_request.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

int main(int argc, char** argv) {
  return survival::run_program("survival", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("survival", survival::program_description("survival"));
    survival::define_program("survival", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    if (!o.merge.empty()) {
      survival::require_only(cli, "--merge", {"--merge", "--out", "--force", "--quiet"});
      survival::merge_shards(o.merge, cli.out(), cli.existing_output(), state);
      return 0;
    }
    if (!o.resume.empty()) {
      survival::require_only(cli, "--resume", {"--resume", "--quiet"});
      survival::JobRun job = survival::resume_job(o.resume, state);
      const auto done = survival::finish_job(job, [&](const survival::JobRun& j) {
        return survival::run_pending(j.out.path(), j.pending, j.threads, cli.quiet(), j.checkpoints);
      });
      survival::print_job_done("survival", job, done);
      return 0;
    }
    // Everything that can fail is checked before any output is written or long work starts: each scheme's
    // configuration whole, then the world's and the scheduler's own checks of it; the replay asked for (its
    // flags, its file, its recorder); then the output folder.
    const survival::ReplayRequest& record = o.record;
    std::optional<survival::EvolutionReplay> replay;
    survival::SurvivalConfig recorded_config;
    survival::JobRun job = survival::start_new_job(cli, o, state, [&](const survival::SurvivalConfig& config,
                                                                      std::vector<survival::RunJob>& jobs) {
      survival::check_replay_options("survival", cli, o, config);
      if (!record.enabled()) return;
      // The recorded run's job carries the replay (built here, so that a recorder the run cannot use fails
      // before any output).
      survival::RunJob* recorded = nullptr;
      for (auto& j : jobs) {
        const std::string_view selection = embevo::selection_scheme_name(j.config.evolution.selection);
        if (j.run == record.run && selection == record.selection) recorded = &j;
      }
      if (recorded == nullptr) throw std::logic_error("survival: the recorded run is not among the jobs");
      recorded_config = recorded->config;
      replay.emplace(record, recorded_config);
      recorded->replay = &*replay;
    });
    survival::create_replay_folder(record);
    const auto done = survival::finish_job(job, [&](const survival::JobRun& j) {
      return survival::run_pending(j.out.path(), j.pending, j.threads, cli.quiet(), j.checkpoints);
    });
    const survival::SurvivalConfig& config = job.parts.front().config;
    if (replay) {
      const survival::ReplayRecorder& recorder = replay->recorder();
      if (recorder.frames() == 0) {
        throw survival::OutputError(survival::printable(record.file, 300) +
                                    ": the stretch to record never ran (no replay written; the other outputs are in " +
                                    survival::printable(job.out.path().string(), 300) + ")");
      }
      survival::SurvivalConfig replay_config = recorded_config;
      replay_config.run.threads = survival::RunConfig{}.threads;  // as config.json: the same file whatever --threads
      nlohmann::ordered_json info;
      info["program"] = "survival";
      info["source"] = {{"run", record.run}, {"selection", record.selection},
                        {"seed", survival::run_seed(config.run.seed, record.run)}, {"master_seed", config.run.seed}};
      info["stretch"] = survival::stretch_json(record.stretch);
      info["config"] = nlohmann::ordered_json::parse(survival::config_json(replay_config));
      const std::string bytes = survival::encode_replay(recorder.finish(std::move(info)));
      survival::write_file_atomically(record.file, bytes);
      std::fprintf(stderr, "survival: replay of %zu frames (%.2f MB) written to %s\n", recorder.frames(),
                   static_cast<double>(bytes.size()) / 1e6, survival::printable(record.file, 300).c_str());
    }
    survival::print_job_done("survival", job, done);
    return 0;
  });
}
