// The files a survival run writes (formats in docs/OUTPUTS.md): generations.csv, populations/*.json,
// runs/*.csv and runs/*.json (each run's part, written as the run finishes), summary.json, config.json. Each is built
// in memory and written whole (write_file_atomically). Numbers are printed with a fixed format so that the same run
// gives byte-identical files.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/input/population_file.hpp"
#include "survival/output/atomic_file.hpp"

#include <embevo/evolution/genotype.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace survival {

// %.*g with enough digits to round-trip a double when `digits` is 17.
inline std::string format_number(double x, int digits = 10) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

inline const char* generations_csv_header() {
  return "run,selection,generation,agents,reproductive_matings_mean,reproductive_matings_std,matings_mean,"
         "matings_std,batteries_mean,batteries_std,alive_fraction,steps_lived_mean,alpha_mean,alpha_std,gamma_mean,"
         "gamma_std,lambda_mean,lambda_std,tau_mean,tau_std,tau_median,agent_steps\n";
}

inline void append_generation_rows(std::string& csv, const RunResult& result) {
  for (const GenerationRow& r : result.rows) {
    const double values[] = {r.reproductive_matings.mean, r.reproductive_matings.std, r.matings.mean, r.matings.std,
                             r.batteries.mean, r.batteries.std, r.alive_fraction, r.steps_lived_mean,
                             r.alpha.mean, r.alpha.std, r.gamma.mean, r.gamma.std, r.lambda.mean, r.lambda.std,
                             r.tau.mean, r.tau.std, r.tau_median};
    // Appended piece by piece (GCC 12 warns falsely on chains of std::string operator+).
    csv.append(std::to_string(result.run)).append(",").append(result.selection).append(",");
    csv.append(std::to_string(r.generation)).append(",").append(std::to_string(r.agents));
    for (const double v : values) csv.append(",").append(format_number(v));
    csv.append(",").append(std::to_string(r.agent_steps)).append("\n");
  }
}

// A population file: the layout's segments, then every agent with its figures and genotype.
inline std::string population_json(const SavedPopulation& p, const RunResult& result,
                                   const embevo::GenotypeLayout& layout) {
  nlohmann::ordered_json j;
  j["run"] = result.run;
  j["selection"] = result.selection;
  j["generation"] = p.generation;
  auto& segments = j["segments"] = nlohmann::ordered_json::array();
  for (const auto& s : layout.segments()) {
    segments.push_back({{"name", s.name}, {"offset", s.offset}, {"size", s.size}});
  }
  auto& agents = j["agents"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < p.agents.size(); ++i) {
    const AgentSummary& a = p.agents[i];
    nlohmann::ordered_json genes = nlohmann::ordered_json::array();
    // The gene as its 9 significant digits read back (strtod, which, unlike std::stod, takes a subnormal).
    for (const double g : p.genotypes[i]) genes.push_back(std::strtod(format_number(g, 9).c_str(), nullptr));
    agents.push_back({{"robot", a.robot}, {"index", a.index}, {"matings", a.matings},
                      {"reproductive_matings", a.reproductive_matings}, {"batteries", a.batteries},
                      {"steps_lived", a.steps_lived}, {"survived", a.survived}, {"genotype", std::move(genes)}});
  }
  return j.dump(1) + "\n";
}

inline std::string population_file_name(const RunResult& result, int generation) {
  char name[96];
  std::snprintf(name, sizeof name, "%s_run%03d_gen%04d.json", result.selection.c_str(), result.run, generation);
  return name;
}

// A file of an output folder: its path inside the folder ("runs/embodied_run000.json") and its bytes. A run's
// files travel in this form from where the run ran (a thread, an MPI rank) to where they are written.
struct OutputFile {
  std::string path;
  std::string content;
};

// Writes `files` in their order under `out`, each whole and durable (write_file_atomically), creating the
// folders populations/ and runs/ as needed. Throws OutputError naming the path.
inline void write_output_files(const std::filesystem::path& out, const std::vector<OutputFile>& files) {
  for (const OutputFile& f : files) {
    const auto target = out / f.path;
    const auto dir = target.parent_path();
    std::error_code error;
    if (std::filesystem::create_directories(dir, error)) sync_folder(dir.parent_path());
    if (error) throw OutputError(printable(dir.string(), 300) + ": cannot create the folder (" + error.message() + ")");
    write_file_atomically(target, f.content);
  }
}

// A run's saved populations (populations/SEL_runRRR_genGGGG.json), in generation order.
inline std::vector<OutputFile> population_files(const RunResult& result, const embevo::GenotypeLayout& layout) {
  std::vector<OutputFile> files;
  for (const auto& p : result.populations) {
    files.push_back({"populations/" + population_file_name(result, p.generation), population_json(p, result, layout)});
  }
  return files;
}

inline void write_populations(const std::filesystem::path& out, const RunResult& result,
                              const embevo::GenotypeLayout& layout) {
  write_output_files(out, population_files(result, layout));
}

// A run's entry of summary.json: its scheme, index, seed, agent-steps, wall time and the last generation's
// figures.
inline nlohmann::ordered_json run_summary_json(const RunResult& r) {
  nlohmann::ordered_json last;
  if (!r.rows.empty()) {
    const GenerationRow& row = r.rows.back();
    last["generation"] = row.generation;
    last["reproductive_matings_mean"] = row.reproductive_matings.mean;
    last["matings_mean"] = row.matings.mean;
    last["batteries_mean"] = row.batteries.mean;
    last["alive_fraction"] = row.alive_fraction;
    last["alpha_mean"] = row.alpha.mean;
    last["gamma_mean"] = row.gamma.mean;
    last["lambda_mean"] = row.lambda.mean;
    last["tau_mean"] = row.tau.mean;
    last["tau_median"] = row.tau_median;
  }
  return {{"selection", r.selection}, {"run", r.run},         {"seed", r.seed},
          {"agent_steps", r.agent_steps}, {"wall_seconds", r.wall_seconds}, {"final", last}};
}

// "SEL_runRRR", the name of a run's files under runs/.
inline std::string run_file_stem(const std::string& selection, int run) {
  char name[80];
  std::snprintf(name, sizeof name, "%s_run%03d", selection.c_str(), run);
  return name;
}
inline std::string run_file_stem(const RunResult& result) { return run_file_stem(result.selection, result.run); }

// A finished run's own part of the job: runs/SEL_runRRR.csv (its rows of generations.csv, with the header) and
// then runs/SEL_runRRR.json (its entry of summary.json).
inline std::vector<OutputFile> run_part_files(const RunResult& result) {
  std::string csv = generations_csv_header();
  append_generation_rows(csv, result);
  const std::string stem = run_file_stem(result);
  return {{"runs/" + stem + ".csv", std::move(csv)},
          {"runs/" + stem + ".json", run_summary_json(result).dump(2) + "\n"}};
}

inline void write_run_files(const std::filesystem::path& out, const RunResult& result) {
  write_output_files(out, run_part_files(result));
}

// Every file of a finished run, in the order they are written as soon as the run ends, so that a job killed
// later keeps it: its populations, then runs/SEL_runRRR.csv, and last runs/SEL_runRRR.json, so that a run whose
// .json exists has all its files.
inline std::vector<OutputFile> run_output_files(const RunResult& result, const embevo::GenotypeLayout& layout) {
  std::vector<OutputFile> files = population_files(result, layout);
  for (auto& f : run_part_files(result)) files.push_back(std::move(f));
  return files;
}

inline std::string config_json(SurvivalConfig config) {
  nlohmann::json j;
  auto writer = ConfigBinder::writer(j);
  describe(writer, config);
  return j.dump(2) + "\n";
}

}  // namespace survival
