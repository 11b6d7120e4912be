// survival: embodied evolution of the learning ability on the Cyber Rodent survival task (Sections 2-4), with
// the paper's embodied selection or the centralized baseline (Section 3.6). Writes config.json,
// generations.csv, populations/, runs/ (each run's part, as it finishes) and summary.json into --out
// (docs/OUTPUTS.md).
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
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
#include <map>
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
    survival::SurvivalConfig config = cli.resolve();
    // The schemes to run: --selection when given, else the config's own.
    const std::vector<std::string> selections = survival::survival_selections(o, config);
    auto jobs = survival::make_jobs(config, selections);
    // Everything that can fail is checked before any output is written or long work starts: each scheme's
    // configuration whole, then a world and the scheduler built from it; the replay asked for (its flags, its
    // file, its recorder); then the output folder.
    for (const auto& job : jobs) {
      if (job.run != 0) continue;
      cli.check(job.config);
      survival::check_runnable(job.config);
    }
    survival::check_replay_options("survival", cli, o, config);
    const survival::ReplayRequest& record = o.record;
    // The recorded run, if any: its job carries the replay (built here, so that a recorder the run cannot use
    // fails before any output).
    std::optional<survival::EvolutionReplay> replay;
    survival::RunJob* recorded = nullptr;
    if (record.enabled()) {
      for (auto& job : jobs) {
        const std::string_view selection = embevo::selection_scheme_name(job.config.evolution.selection);
        if (job.run == record.run && selection == record.selection) recorded = &job;
      }
      if (recorded == nullptr) throw std::logic_error("survival: the recorded run is not among the jobs");
      replay.emplace(record, recorded->config);
      recorded->replay = &*replay;
    }
    const survival::OutputFolder out = survival::OutputFolder::open(cli.out(), cli.existing_output());
    state.started = true;
    survival::create_replay_folder(record);
    // run.threads does not change any result, so config.json records the default (summary.json has the count):
    // the same run gives the same config.json whatever --threads is.
    survival::SurvivalConfig written = jobs.front().config;
    written.run.threads = survival::RunConfig{}.threads;
    survival::write_file_atomically(out / "config.json", survival::config_json(written));

    const embevo::GenotypeLayout layout = survival::paper_genotype_layout(config.genotype);
    const auto start = std::chrono::steady_clock::now();
    const auto results = survival::run_jobs(jobs, config.run.threads, cli.quiet(), [&](const survival::RunResult& r) {
      survival::write_populations(out.path(), r, layout);
      survival::write_run_files(out.path(), r);  // last: the run is whole once its runs/*.json exists
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::string csv = survival::generations_csv_header();
    std::int64_t agent_steps = 0;
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    std::map<std::string, std::vector<const survival::RunResult*>> by_selection;
    for (const auto& r : results) {
      survival::append_generation_rows(csv, r);
      agent_steps += r.agent_steps;
      by_selection[r.selection].push_back(&r);
      runs.push_back(survival::run_summary_json(r));
    }
    survival::write_file_atomically(out / "generations.csv", csv);

    nlohmann::ordered_json summary;
    summary["program"] = "survival";
    summary["selections"] = selections;
    summary["master_seed"] = config.run.seed;
    summary["threads"] = config.run.threads;
    summary["wall_seconds"] = wall;
    summary["agent_steps"] = agent_steps;
    summary["agent_steps_per_second"] = wall > 0 ? static_cast<double>(agent_steps) / wall : 0.0;
    summary["runs"] = runs;
    nlohmann::ordered_json finals;
    for (const auto& [selection, list] : by_selection) {
      double repro = 0.0, batteries = 0.0;
      for (const auto* r : list) {
        if (r->rows.empty()) continue;
        repro += r->rows.back().reproductive_matings.mean;
        batteries += r->rows.back().batteries.mean;
      }
      const auto k = static_cast<double>(list.size());
      finals[selection] = {{"reproductive_matings_mean_over_runs", repro / k}, {"batteries_mean_over_runs", batteries / k}};
    }
    summary["final"] = finals;
    survival::write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
    if (replay) {
      const survival::ReplayRecorder& recorder = replay->recorder();
      if (recorder.frames() == 0) {
        throw survival::OutputError(survival::printable(record.file, 300) +
                                    ": the stretch to record never ran (no replay written; the other outputs are in " +
                                    survival::printable(out.path().string(), 300) + ")");
      }
      survival::SurvivalConfig replay_config = recorded->config;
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
    std::fprintf(stderr, "survival: %zu run(s), %lld agent-steps in %.1f s (%.2f M agent-steps/s); outputs in %s\n",
                 results.size(), static_cast<long long>(agent_steps), wall,
                 wall > 0 ? static_cast<double>(agent_steps) / wall / 1e6 : 0.0,
                 survival::printable(out.path().string(), 300).c_str());
    return 0;
  });
}
