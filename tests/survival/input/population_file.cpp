// read_population_file (examples/survival/input/population_file.hpp): a saved population read back, every value
// checked against the genotype layout before a run uses it.
#include "survival/input/population_file.hpp"

#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"

#include "support/scratch_dir.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <string>

using namespace survival;

namespace {

// A population file of two agents of the paper's layout, as population_json writes it.
std::string two_agents(const embevo::GenotypeLayout& layout) {
  RunResult r;
  r.run = 4;
  r.selection = "centralized";
  SavedPopulation p;
  p.generation = 10;
  embevo::Rng rng(3);
  for (int robot = 0; robot < 2; ++robot) {
    p.agents.push_back({robot, 0, 5 + robot, 1, 9, 1200, true, 0, 0, 0, 0});
    p.genotypes.push_back(layout.random(rng));
  }
  p.genotypes[1][0] = 4e-320;  // a subnormal gene is written (strtod) and read back
  return population_json(p, r, layout);
}

std::string error_of(const std::string& path, const embevo::GenotypeLayout& layout) {
  try {
    (void)read_population_file(path, layout);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("read_population_file: what population_json wrote comes back", "[population_file]") {
  const embevo_test::ScratchDir dir("population-file");
  const auto layout = survival::paper_genotype_layout();
  const std::string text = two_agents(layout);
  const PopulationFile p = read_population_file(dir.file("p.json", text), layout);
  CHECK(p.selection == "centralized");
  CHECK(p.run == 4);
  CHECK(p.generation == 10);
  REQUIRE(p.genotypes.size() == 2);
  CHECK(p.matings == std::vector<int>{5, 6});
  CHECK(p.genotypes[1][0] == 4e-320);
  const auto j = nlohmann::json::parse(text);
  for (std::size_t k = 0; k < 51; ++k) CHECK(p.genotypes[0][k] == j["agents"][0]["genotype"][k].get<double>());
}

TEST_CASE("read_population_file: every bad value is one line naming the file and the key", "[population_file]") {
  const embevo_test::ScratchDir dir("population-file-errors");
  const auto layout = survival::paper_genotype_layout();
  const auto base = nlohmann::json::parse(two_agents(layout));
  const auto check = [&](const std::string& name, nlohmann::json j, const std::string& expected) {
    const std::string path = dir.file(name, j.dump());
    const std::string m = error_of(path, layout);
    INFO(m);
    CHECK_THAT(m, Catch::StartsWith(path + ": ") && Catch::Contains(expected));
    CHECK(m.find('\n') == std::string::npos);
  };
  nlohmann::json j = base;
  j["agents"][1]["genotype"][50] = -0.5;  // tau below its bound 0
  check("tau.json", j, "agents[1].genotype[50]: expected a finite number in [0, inf] (segment tau), got -0.5");
  j = base;
  j["agents"][0]["genotype"][47] = 0.9;  // alpha above 1/3
  check("alpha.json", j, "agents[0].genotype[47]: expected a finite number in [0, 0.333333333333] (segment alpha)");
  j = base;
  j["agents"][0]["genotype"].erase(0);
  check("short.json", j, "agents[0].genotype: expected an array of 51 genes");
  j = base;
  j["agents"][0]["genotype"][3] = "x";
  check("string.json", j, "agents[0].genotype[3]: expected a finite number");
  j = base;
  j["agents"][1].erase("matings");
  check("matings.json", j, "agents[1].matings: missing");
  j = base;
  j["agents"][1]["matings"] = -2;
  check("negative.json", j, "agents[1].matings: expected an integer in [0, 2147483647], got -2");
  j = base;
  j["selection"] = "phase1\n";
  check("selection.json", j, "selection: expected \"embodied\" or \"centralized\", got the string \"phase1\\n\"");
  j = base;
  j["generation"] = 0;
  check("generation.json", j, "generation: expected an integer in [1, 100000000], got 0");
  j = base;
  j["agents"] = nlohmann::json::array();
  check("empty.json", j, "agents: expected a non-empty array of agents");
  check("array.json", nlohmann::json::array(), "expected a population file (a JSON object)");
  const std::string truncated = dir.file("truncated.json", base.dump().substr(0, 100));
  CHECK_THAT(error_of(truncated, layout), Catch::Contains("expected valid JSON, got a syntax error"));
  CHECK_THAT(error_of((dir.path / "missing.json").string(), layout),
             Catch::Contains("expected a population file, but there is no such file"));
}
