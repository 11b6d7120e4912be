// survival: embodied evolution of the learning ability on the Cyber Rodent survival task (Sections 2-4), with
// the paper's embodied selection or the centralized baseline (Section 3.6). Writes config.json,
// generations.csv, populations/ and summary.json into --out (docs/OUTPUTS.md).
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/output/atomic_file.hpp"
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
#include <string>
#include <utility>

namespace {

constexpr const char* kUsage = R"(usage: survival [options]
  --selection S     embodied (default), centralized or both
  --config FILE     JSON merged over the paper's settings (docs/CONFIG.md)
  --generations N   generations per run (paper: 400)
  --runs N          independent runs (paper: 20), seeds derived from --seed
  --threads T       runs in parallel (outputs do not depend on T)
  --seed S          master seed (default 1)
  --agents N        virtual agents per robot (paper: 20)
  --save-every K    save populations every K generations (default 50; 0: only the figures' and the last)
  --out DIR         output folder (default out)
  --quiet           no progress line
  --record FILE     also write a replay of one stretch of one run, for the viewer (docs/OUTPUTS.md); the
                    stretch: the last 1200 steps, or
    --record-last N              the last N world steps of the run
    --record-generation G        generation G (1-based) of robot --record-robot R (default 0), or of it only
    --record-time-sharing K      ... its K-th time-sharing (1-based), or
    --record-agent N             ... the lifetime of its agent N
    --record-run K               of run K (default 0)
    --record-selection S         of scheme S (default: the first of --selection)
)";

nlohmann::ordered_json final_figures(const survival::RunResult& r) {
  nlohmann::ordered_json j;
  if (r.rows.empty()) return j;
  const auto& last = r.rows.back();
  j["generation"] = last.generation;
  j["reproductive_matings_mean"] = last.reproductive_matings.mean;
  j["matings_mean"] = last.matings.mean;
  j["batteries_mean"] = last.batteries.mean;
  j["alive_fraction"] = last.alive_fraction;
  j["alpha_mean"] = last.alpha.mean;
  j["gamma_mean"] = last.gamma.mean;
  j["lambda_mean"] = last.lambda.mean;
  j["tau_mean"] = last.tau.mean;
  j["tau_median"] = last.tau_median;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    survival::SurvivalConfig config;
    survival::ReplayRequest record;
    const auto options =
        survival::parse_command_line(argc, argv, config, kUsage, [&](const std::string& flag, auto&& value) {
          return survival::parse_replay_flag(flag, value, record, survival::ReplayProgram::survival);
        });
    survival::check_replay_request(record, config, survival::ReplayProgram::survival, options.selections);
    auto jobs = survival::make_jobs(config, options.selections);
    // Validate the whole configuration before any output is written or long work starts: a world, the
    // scheduler (its own checks, make_agent and begin_lifetime) for each selection scheme.
    for (const auto& job : jobs) {
      if (job.run != 0) continue;
      const auto layout = survival::paper_genotype_layout(job.config.genotype);
      survival::SurvivalWorld world(job.config, layout, 0);
      embevo::EmbodiedEvolution<survival::SurvivalWorld> probe(world, layout, job.config.evolution, 0);
    }
    const std::filesystem::path out(options.out);
    std::error_code error;
    std::filesystem::create_directories(out, error);
    if (error) throw survival::OutputError(out.string() + ": cannot create the output folder");
    // run.threads does not change any result, so config.json records the default (summary.json has the count):
    // the same run gives the same config.json whatever --threads is.
    survival::SurvivalConfig written = jobs.front().config;
    written.run.threads = survival::RunConfig{}.threads;
    survival::write_file_atomically(out / "config.json", survival::config_json(written));

    // The recorded run, if any: its job carries the replay.
    std::optional<survival::EvolutionReplay> replay;
    survival::RunJob* recorded = nullptr;
    if (record.enabled()) {
      for (auto& job : jobs) {
        const bool embodied = job.config.evolution.selection == embevo::SelectionScheme::embodied;
        if (job.run == record.run && (embodied ? "embodied" : "centralized") == record.selection) recorded = &job;
      }
      replay.emplace(record, recorded->config);
      recorded->replay = &*replay;
      const auto folder = std::filesystem::path(record.file).parent_path();
      if (!folder.empty()) std::filesystem::create_directories(folder, error);
      if (error) throw survival::OutputError(folder.string() + ": cannot create the replay's folder");
    }

    const embevo::GenotypeLayout layout = survival::paper_genotype_layout(config.genotype);
    const auto start = std::chrono::steady_clock::now();
    const auto results = survival::run_jobs(jobs, config.run.threads, options.quiet, [&](const survival::RunResult& r) {
      survival::write_populations(out, r, layout);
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
      runs.push_back({{"selection", r.selection}, {"run", r.run}, {"seed", r.seed}, {"agent_steps", r.agent_steps},
                      {"wall_seconds", r.wall_seconds}, {"final", final_figures(r)}});
    }
    survival::write_file_atomically(out / "generations.csv", csv);

    nlohmann::ordered_json summary;
    summary["program"] = "survival";
    summary["selections"] = options.selections;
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
        throw survival::OutputError(record.file + ": the stretch to record never ran (no replay written; the other "
                                    "outputs are in " + out.string() + ")");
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
                   static_cast<double>(bytes.size()) / 1e6, record.file.c_str());
    }
    std::fprintf(stderr, "survival: %zu run(s), %lld agent-steps in %.1f s (%.2f M agent-steps/s); outputs in %s\n",
                 results.size(), static_cast<long long>(agent_steps), wall,
                 wall > 0 ? static_cast<double>(agent_steps) / wall / 1e6 : 0.0, out.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "survival: error: %s\n", e.what());
    return 2;
  }
}
