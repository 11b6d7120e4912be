// Golden output: a short fixed-seed run of both selection schemes from random genotypes, and an evolved
// population continued for two generations, must reproduce, byte for byte, the generations.csv and last
// populations stored in tests/survival/golden/. It guards every optimization of the hot loop: the same seed must
// give the same outputs before and after. A deliberate change of the model
// regenerates the files with  EMBEVO_UPDATE_GOLDEN=1 ./build/tests/test_survival_golden_output
// (and the change is explained in the commit); a build with EMBEVO_PORTABLE_MATH has its own, in golden/portable/.
#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/input/read_file.hpp"
#include "survival/output/atomic_file.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

const std::filesystem::path evolved_dir = std::filesystem::path(EMBEVO_TESTS_DIR) / "survival" / "golden";
// A portable build (EMBEVO_PORTABLE_MATH) computes other bits than the C library's, the same on every platform.
#ifdef EMBEVO_PORTABLE_MATH
const std::filesystem::path golden_dir = evolved_dir / "portable";
#else
const std::filesystem::path golden_dir = evolved_dir;
#endif

survival::SurvivalConfig golden_config() {
  survival::SurvivalConfig c;  // the paper's settings, smaller subpopulations and lifetimes
  c.evolution.num_virtual_agents = 4;
  c.evolution.time_sharing_steps = 200;
  c.evolution.generations = 4;
  c.run.runs = 2;
  c.run.seed = 2011;
  c.run.save_every = 0;
  return c;
}

void check_or_update(const std::string& name, const std::string& produced) {
  const auto path = golden_dir / name;
  if (std::getenv("EMBEVO_UPDATE_GOLDEN") != nullptr) {
    std::filesystem::create_directories(golden_dir);
    survival::write_file_atomically(path, produced);
    WARN("updated " << path.string());
    return;
  }
  const std::string expected = survival::read_input_file(path, "golden file", std::size_t{64} << 20);
  INFO("golden file " << path.string() << " (regenerate with EMBEVO_UPDATE_GOLDEN=1 after a deliberate model change)");
  CHECK(produced == expected);
}

}  // namespace

TEST_CASE("a fixed-seed run reproduces the golden generations.csv and final population") {
  const auto config = golden_config();
  const auto jobs = survival::make_jobs(config, {"embodied", "centralized"});
  const auto results = survival::run_jobs(jobs, 1, true, nullptr);
  std::string csv = survival::generations_csv_header();
  for (const auto& r : results) survival::append_generation_rows(csv, r);
  check_or_update("generations.csv", csv);
  const auto layout = survival::paper_genotype_layout(config.genotype);
  for (const auto& r : results) {
    REQUIRE_FALSE(r.populations.empty());
    const auto& last = r.populations.back();
    check_or_update(survival::population_file_name(r, last.generation), survival::population_json(last, r, layout));
  }
}

// The same guard late in evolution, where agents live long and mate often (long trace lists, offspring lists,
// turnovers): the population that run 0 of seed 1 evolved in 400 generations of the paper's configuration
// (golden/evolved_population.json) continued for two generations of both schemes.
TEST_CASE("an evolved population continued for two generations reproduces the golden output") {
  survival::SurvivalConfig config;  // the paper's settings
  config.evolution.generations = 2;
  config.run.seed = 2011;
  config.run.save_every = 0;
  const auto layout = survival::paper_genotype_layout(config.genotype);
  const survival::PopulationFile evolved =
      survival::read_population_file(evolved_dir / "evolved_population.json", layout.size());
  REQUIRE(evolved.genotypes.size() ==
          static_cast<std::size_t>(config.robots * config.evolution.num_virtual_agents));
  std::string csv = survival::generations_csv_header();
  for (const auto selection : {embevo::SelectionScheme::embodied, embevo::SelectionScheme::centralized}) {
    config.evolution.selection = selection;
    const survival::RunResult r = survival::run_evolution(config, 0, nullptr, evolved.genotypes);
    survival::append_generation_rows(csv, r);
    REQUIRE_FALSE(r.populations.empty());
    const auto& last = r.populations.back();
    check_or_update("evolved_" + survival::population_file_name(r, last.generation),
                    survival::population_json(last, r, layout));
  }
  check_or_update("evolved_generations.csv", csv);
}
