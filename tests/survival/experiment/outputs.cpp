// The files a survival run writes (examples/survival/experiment/outputs.hpp; formats in docs/OUTPUTS.md):
// generations.csv, populations/*.json (and reading them back), runs/*.csv and runs/*.json, config.json. The file writer
// itself is tested in tests/survival/output/atomic_file.cpp.
#include "survival/experiment/outputs.hpp"

#include "survival/config/config_binder.hpp"
#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/input/read_file.hpp"
#include "survival/output/atomic_file.hpp"

#include <embevo/evolution/genotype.hpp>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace survival;

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result = split(text, '\n');
  if (!result.empty() && result.back().empty()) result.pop_back();
  return result;
}

struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("embevo-test-outputs-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A hand-made run: two rows with simple numbers, one saved population of two agents.
RunResult hand_made_result() {
  RunResult r;
  r.run = 2;
  r.selection = "centralized";
  GenerationRow row;
  row.generation = 5;
  row.agents = 80;
  row.reproductive_matings = {1.5, 0.5};
  row.matings = {2.0, 1.0};
  row.batteries = {10.25, 3.0};
  row.alive_fraction = 0.75;
  row.steps_lived_mean = 1100.0;
  row.alpha = {0.125, 0.0625};
  row.gamma = {0.5, 0.25};
  row.lambda = {1.0 / 3.0, 0.1};
  row.tau = {0.2, 0.05};
  row.tau_median = 0.0;
  row.agent_steps = 480000;
  r.rows.push_back(row);
  row.generation = 6;
  row.agent_steps = 576000;
  r.rows.push_back(row);
  return r;
}

}  // namespace

TEST_CASE("generations.csv: the header names the documented columns", "[outputs]") {
  const std::string header = generations_csv_header();
  REQUIRE(header.back() == '\n');
  const auto columns = split(header.substr(0, header.size() - 1), ',');
  const std::set<std::string> unique(columns.begin(), columns.end());
  CHECK(unique.size() == columns.size());  // no column twice
  for (const char* name : {"run", "selection", "generation", "agents", "reproductive_matings_mean",
                           "reproductive_matings_std", "matings_mean", "matings_std", "batteries_mean", "batteries_std",
                           "alive_fraction", "steps_lived_mean", "alpha_mean", "gamma_mean", "lambda_mean", "tau_mean",
                           "tau_median", "agent_steps"}) {
    INFO(name);
    CHECK(unique.count(name) == 1);
  }
  CHECK(columns.front() == "run");
  CHECK(columns.back() == "agent_steps");
}

TEST_CASE("generations.csv: one line per row, as many fields as the header, numbers in a fixed format",
          "[outputs]") {
  const RunResult r = hand_made_result();
  std::string csv = generations_csv_header();
  append_generation_rows(csv, r);
  const auto all = lines(csv);
  REQUIRE(all.size() == 3);
  const auto header = split(all[0], ',');
  for (std::size_t i = 1; i < all.size(); ++i) CHECK(split(all[i], ',').size() == header.size());
  // Column by column in the header's order; 1/3 printed with 10 significant digits.
  CHECK(all[1] ==
        "2,centralized,5,80,1.5,0.5,2,1,10.25,3,0.75,1100,0.125,0.0625,0.5,0.25,0.3333333333,0.1,0.2,0.05,0,480000");
  CHECK(all[2].substr(0, 18) == "2,centralized,6,80");
  CHECK(all[2].substr(all[2].size() - 7) == ",576000");
  // Each field sits under its header name.
  const auto fields = split(all[1], ',');
  const auto at = [&](const std::string& name) {
    return fields[static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin())];
  };
  CHECK(at("batteries_mean") == "10.25");
  CHECK(at("alive_fraction") == "0.75");
  CHECK(at("tau_median") == "0");
  CHECK(at("lambda_mean") == "0.3333333333");
}

TEST_CASE("generations.csv of a real run: every row complete", "[outputs]") {
  SurvivalConfig c;
  c.evolution.num_virtual_agents = 2;
  c.evolution.time_sharing_steps = 40;
  c.evolution.generations = 3;
  const RunResult r = run_evolution(c, 0);
  std::string csv = generations_csv_header();
  append_generation_rows(csv, r);
  const auto all = lines(csv);
  REQUIRE(all.size() == 1 + 3);
  const std::size_t n = split(all[0], ',').size();
  for (std::size_t i = 1; i < all.size(); ++i) {
    const auto fields = split(all[i], ',');
    REQUIRE(fields.size() == n);
    CHECK(fields[0] == "0");
    CHECK(fields[1] == "embodied");
    CHECK(fields[2] == std::to_string(i));
    CHECK(fields[3] == "8");
    for (const auto& f : fields) CHECK_FALSE(f.empty());
  }
}

TEST_CASE("format_number: 10 significant digits by default, 17 round-trip", "[outputs]") {
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(2.0) == "2");
  CHECK(format_number(1.0 / 3.0) == "0.3333333333");
  CHECK(format_number(-2.5e-7) == "-2.5e-07");
  for (const double x : {1.0 / 3.0, 0.1, 1e-300, 123456.789012345678}) CHECK(std::stod(format_number(x, 17)) == x);
}

TEST_CASE("population files: the name, and the JSON parses back with the genotypes", "[outputs]") {
  RunResult r;
  r.run = 3;
  r.selection = "embodied";
  CHECK(population_file_name(r, 1) == "embodied_run003_gen0001.json");
  r.selection = "centralized";
  r.run = 12;
  CHECK(population_file_name(r, 400) == "centralized_run012_gen0400.json");

  const auto layout = survival::paper_genotype_layout();
  r.selection = "embodied";
  r.run = 1;
  SavedPopulation p;
  p.generation = 40;
  embevo::Rng rng(5);
  for (int robot = 0; robot < 2; ++robot) {
    p.agents.push_back({robot, 0, 3 + robot, 2, 17, 1200, true, 0, 0, 0, 0});
    p.genotypes.push_back(layout.random(rng));
  }
  p.agents[1].survived = false;
  p.agents[1].steps_lived = 555;
  p.genotypes[0][0] = 0.123456789012;  // printed with 9 significant digits
  p.genotypes[0][1] = -1.5e-7;
  const std::string text = population_json(p, r, layout);
  REQUIRE(text.back() == '\n');
  const auto j = nlohmann::json::parse(text);
  CHECK(j["run"] == 1);
  CHECK(j["selection"] == "embodied");
  CHECK(j["generation"] == 40);
  REQUIRE(j["segments"].size() == layout.segments().size());
  for (std::size_t s = 0; s < layout.segments().size(); ++s) {
    CHECK(j["segments"][s]["name"] == layout.segments()[s].name);
    CHECK(j["segments"][s]["offset"] == layout.segments()[s].offset);
    CHECK(j["segments"][s]["size"] == layout.segments()[s].size);
  }
  REQUIRE(j["agents"].size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& a = j["agents"][i];
    CHECK(a["robot"] == p.agents[i].robot);
    CHECK(a["index"] == p.agents[i].index);
    CHECK(a["matings"] == p.agents[i].matings);
    CHECK(a["reproductive_matings"] == 2);
    CHECK(a["batteries"] == 17);
    CHECK(a["steps_lived"] == p.agents[i].steps_lived);
    CHECK(a["survived"] == p.agents[i].survived);
    const auto genes = a["genotype"].get<std::vector<double>>();
    REQUIRE(genes.size() == 51);
    for (std::size_t k = 0; k < genes.size(); ++k) {
      // 9 significant digits: relative error at most half a unit in the 9th digit.
      CHECK(std::abs(genes[k] - p.genotypes[i][k]) <= 5e-9 * std::abs(p.genotypes[i][k]));
    }
  }
  CHECK(j["agents"][0]["genotype"][0].get<double>() == 0.123456789);
  CHECK(j["agents"][0]["genotype"][1].get<double>() == -1.5e-7);
}

TEST_CASE("write_populations: one file per saved generation under populations/", "[outputs]") {
  const ScratchDir dir("populations");
  SurvivalConfig c;
  c.evolution.num_virtual_agents = 2;
  c.evolution.time_sharing_steps = 30;
  c.evolution.generations = 2;
  const RunResult r = run_evolution(c, 0);
  const auto layout = survival::paper_genotype_layout(c.genotype);
  write_populations(dir.path, r, layout);
  CHECK(names_in(dir.path / "populations") ==
        std::vector<std::string>{"embodied_run000_gen0001.json", "embodied_run000_gen0002.json"});
  for (const auto& p : r.populations) {
    const std::string text = read_input_file(dir.path / "populations" / population_file_name(r, p.generation));
    CHECK(text == population_json(p, r, layout));
  }
}

TEST_CASE("write_run_files: a run's rows and summary entry under runs/, the .json last", "[outputs]") {
  const ScratchDir dir("runs");
  RunResult r;
  r.run = 7;
  r.selection = "centralized";
  r.seed = 12345;
  r.agent_steps = 600;
  r.wall_seconds = 0.5;
  GenerationRow row;
  row.generation = 3;
  row.agents = 12;
  row.reproductive_matings.mean = 1.5;
  row.batteries.mean = 20.25;
  row.alive_fraction = 0.75;
  row.tau_median = 0.125;
  row.agent_steps = 600;
  r.rows = {row};
  write_run_files(dir.path, r);
  CHECK(names_in(dir.path / "runs") == std::vector<std::string>{"centralized_run007.csv", "centralized_run007.json"});
  // The .csv: generations.csv's header and this run's one row.
  const std::string csv = read_input_file(dir.path / "runs" / "centralized_run007.csv");
  std::string expected = generations_csv_header();
  append_generation_rows(expected, r);
  CHECK(csv == expected);
  CHECK_THAT(csv, Catch::Contains("\n7,centralized,3,12,1.5,0,0,0,20.25,0,0.75,"));
  // The .json: the run's entry of summary.json, by hand.
  const auto j = nlohmann::json::parse(read_input_file(dir.path / "runs" / "centralized_run007.json"));
  CHECK(j["selection"] == "centralized");
  CHECK(j["run"] == 7);
  CHECK(j["seed"] == 12345);
  CHECK(j["agent_steps"] == 600);
  CHECK(j["wall_seconds"] == 0.5);
  CHECK(j["final"]["generation"] == 3);
  CHECK(j["final"]["batteries_mean"] == 20.25);
  CHECK(j["final"]["tau_median"] == 0.125);
  // A run without rows (none finished) has a null "final".
  r.rows.clear();
  r.run = 8;
  write_run_files(dir.path, r);
  CHECK(nlohmann::json::parse(read_input_file(dir.path / "runs" / "centralized_run008.json"))["final"].is_null());
}

TEST_CASE("config.json: the resolved configuration, readable as a --config file", "[outputs]") {
  const ScratchDir dir("config");
  SurvivalConfig c;
  c.robots = 3;
  c.evolution.generations = 12;
  c.vision.angle_noise_sd = degrees(2.0);
  const std::string text = config_json(c);
  REQUIRE(text.back() == '\n');
  const auto j = nlohmann::json::parse(text);
  CHECK(j["robots"] == 3);
  CHECK(j["evolution"]["generations"] == 12);
  CHECK(j["vision"]["angle_noise_sd_deg"].get<double>() == 2.0);
  write_file_atomically(dir.path / "config.json", text);
  SurvivalConfig back;
  merge_config_file(back, (dir.path / "config.json").string());
  CHECK(config_json(back) == text);
  CHECK(back.vision.angle_noise_sd == c.vision.angle_noise_sd);
}
