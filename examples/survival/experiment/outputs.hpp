// The files a survival run writes (formats in docs/OUTPUTS.md): generations.csv, populations/*.json,
// summary.json, config.json. Each is built in memory and written whole (write_file_atomically). Numbers are
// printed with a fixed format so that the same run gives byte-identical files.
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
  for (const auto& s : layout.segments()) segments.push_back({{"name", s.name}, {"offset", s.offset}, {"size", s.size}});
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

inline void write_populations(const std::filesystem::path& out, const RunResult& result,
                              const embevo::GenotypeLayout& layout) {
  const auto dir = out / "populations";
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw OutputError(printable(dir.string(), 300) + ": cannot create the folder (" + error.message() + ")");
  for (const auto& p : result.populations) {
    write_file_atomically(dir / population_file_name(result, p.generation), population_json(p, result, layout));
  }
}

inline std::string config_json(SurvivalConfig config) {
  nlohmann::json j;
  auto writer = ConfigBinder::writer(j);
  describe(writer, config);
  return j.dump(2) + "\n";
}

}  // namespace survival
