// A survival job's folder (examples/survival/experiment/job_folder.hpp): --shard's slices, job.json, which runs
// have finished, and generations.csv and summary.json assembled from the runs' own files. The programs' merge,
// resume and kill tests are in tests/survival/scale_out.sh.
#include "survival/experiment/job_folder.hpp"

#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/input/read_file.hpp"

#include "support/scratch_dir.hpp"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <vector>

using namespace survival;
using embevo_test::ScratchDir;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

RunResult run_result(const std::string& selection, int run, double matings, double batteries) {
  RunResult r;
  r.selection = selection;
  r.run = run;
  r.seed = 100 + static_cast<std::uint64_t>(run);
  r.agent_steps = 1000 * (run + 1);
  r.wall_seconds = 0.25;
  GenerationRow row;
  row.generation = 1;
  row.agents = 4;
  row.reproductive_matings.mean = matings;
  row.batteries.mean = batteries;
  r.rows = {row};
  return r;
}

}  // namespace

TEST_CASE("parse_shard: K/N with 1 <= K <= N", "[job_folder]") {
  CHECK(parse_shard("1/1") == Shard{1, 1});
  CHECK(parse_shard("2/3") == Shard{2, 3});
  CHECK(parse_shard("1000000/1000000") == Shard{1000000, 1000000});
  for (const char* bad : {"0/3", "4/3", "3", "/3", "3/", "1/0", "a/3", "1/3x", "-1/3", "1/1000001", "1//3", ""}) {
    CHECK_THAT(message_of([&] { (void)parse_shard(bad); }), Catch::StartsWith("--shard: expected K/N"));
  }
  CHECK(shard_text({2, 3}) == "2/3");
}

TEST_CASE("shard_jobs: interleaved slices that cover the list once", "[job_folder]") {
  SurvivalConfig c;
  c.run.runs = 4;
  const auto all = make_jobs(c, {"embodied", "centralized"});  // e0 e1 e2 e3 c0 c1 c2 c3
  REQUIRE(all.size() == 8);
  const auto second = shard_jobs(all, {2, 3});  // positions 1, 4, 7
  REQUIRE(second.size() == 3);
  CHECK(second[0].run == 1);
  CHECK(second[0].config.evolution.selection == embevo::SelectionScheme::embodied);
  CHECK(second[1].run == 0);
  CHECK(second[1].config.evolution.selection == embevo::SelectionScheme::centralized);
  CHECK(second[2].run == 3);
  std::size_t total = 0;
  for (int k = 1; k <= 3; ++k) total += shard_jobs(all, {k, 3}).size();
  CHECK(total == all.size());
  CHECK(shard_jobs(all, {1, 1}).size() == 8);
  CHECK(shard_jobs(all, {9, 9}).empty());  // more shards than runs: the last ones have none
}

TEST_CASE("job.json: written and read back; a damaged one is refused naming the file", "[job_folder]") {
  const ScratchDir dir("job_json");
  JobSpec spec;
  spec.selections = {"centralized", "embodied"};
  spec.threads = 3;
  spec.shard = {2, 5};
  spec.record = false;
  spec.model = "0123456789abcdef";
  const std::string text = job_json(spec);
  CHECK(nlohmann::json::parse(text) == nlohmann::json::parse(
      R"({"program": "survival", "format": 1, "selections": ["centralized", "embodied"], "threads": 3,
          "shard": {"index": 2, "count": 5}, "record": false, "model": "0123456789abcdef"})"));
  (void)dir.file("job.json", text);
  CHECK(read_job_file(dir.path) == spec);
  // --checkpoint-every: kept only when given (a job without checkpoints writes the job.json it always did).
  JobSpec checkpointed = spec;
  checkpointed.checkpoint_every = 10;
  CHECK(nlohmann::json::parse(job_json(checkpointed)).at("checkpoint_every") == 10);
  (void)dir.file("job.json", job_json(checkpointed));
  CHECK(read_job_file(dir.path) == checkpointed);
  const auto refused = [&](const std::string& content) {
    (void)dir.file("job.json", content);
    return message_of([&] { (void)read_job_file(dir.path); });
  };
  const std::string file = (dir.path / "job.json").string();
  CHECK_THAT(refused("{"), Catch::StartsWith(file + ": expected valid JSON"));
  CHECK_THAT(refused(R"({"program": "transfer"})"), Catch::Contains("\"program\": \"survival\""));
  CHECK_THAT(refused(R"({"program": "survival", "format": 2})"), Catch::Contains("\"format\": 1"));
  CHECK_THAT(refused(R"({"program": "survival", "format": 1, "selections": ["embodied"]})"),
             Catch::Contains("threads"));
  CHECK_THAT(refused(R"({"program": "survival", "format": 1, "selections": ["random"], "threads": 1,
                         "shard": {"index": 1, "count": 1}, "record": false, "model": "0123456789abcdef"})"),
             Catch::Contains("embodied or centralized"));
  CHECK_THAT(refused(R"({"program": "survival", "format": 1, "selections": ["embodied"], "threads": 1,
                         "shard": {"index": 3, "count": 2}, "record": false, "model": "0123456789abcdef"})"),
             Catch::Contains("shard.index <= shard.count"));
  CHECK_THAT(refused(R"({"program": "survival", "format": 1, "selections": ["embodied"], "threads": 1,
                         "shard": {"index": 1, "count": 1}, "record": false})"),
             Catch::Contains("record, model and an integer checkpoint_every"));
  CHECK_THAT(refused(R"({"program": "survival", "format": 1, "selections": ["embodied"], "threads": 1,
                         "shard": {"index": 1, "count": 1}, "record": false, "model": "0123456789abcdef",
                         "checkpoint_every": -2})"),
             Catch::Contains("checkpoint_every >= 0"));
  CHECK_THAT(refused(R"({"program": "survival", "format": 1, "selections": ["embodied"], "threads": 1,
                         "shard": {"index": 1, "count": 1}, "record": false, "model": "0123456789ABCDEF"})"),
             Catch::Contains("a model fingerprint of 16 hex digits"));
  std::filesystem::remove(dir.path / "job.json");
  CHECK_THAT(message_of([&] { (void)read_job_file(dir.path); }), Catch::StartsWith(file));
}

TEST_CASE("write_job_outputs: generations.csv and summary.json from the runs' files", "[job_folder]") {
  const ScratchDir dir("job_outputs");
  SurvivalConfig c;
  c.run.runs = 2;
  c.run.seed = 77;
  const auto jobs = make_jobs(c, {"embodied"});
  const RunResult r0 = run_result("embodied", 0, 1.5, 20.0);
  const RunResult r1 = run_result("embodied", 1, 2.5, 30.0);
  JobSpec spec;
  spec.selections = {"embodied"};
  spec.threads = 2;
  CHECK_FALSE(run_finished(dir.path, jobs[0]));
  write_run_files(dir.path, r1);  // finished out of order: the files keep the run list's order
  write_run_files(dir.path, r0);
  CHECK(run_finished(dir.path, jobs[0]));
  write_job_outputs(dir.path, c, spec, jobs, {4.0, 3000});

  std::string csv = generations_csv_header();
  append_generation_rows(csv, r0);
  append_generation_rows(csv, r1);
  CHECK(read_input_file(dir.path / "generations.csv") == csv);
  const auto summary = nlohmann::json::parse(read_input_file(dir.path / "summary.json"));
  CHECK(summary["master_seed"] == 77);
  CHECK(summary["threads"] == 2);
  CHECK_FALSE(summary.contains("shard"));
  CHECK(summary["agent_steps"] == 3000);  // 1000 + 2000
  CHECK(summary["wall_seconds"] == 4.0);
  CHECK(summary["agent_steps_per_second"] == 750.0);  // 3000 / 4
  REQUIRE(summary["runs"].size() == 2);
  CHECK(summary["runs"][0]["run"] == 0);
  CHECK(summary["runs"][1]["seed"] == 101);
  CHECK(summary["final"]["embodied"]["reproductive_matings_mean_over_runs"] == 2.0);  // (1.5 + 2.5) / 2
  CHECK(summary["final"]["embodied"]["batteries_mean_over_runs"] == 25.0);

  // A shard's summary says which; a resumed job's rate counts only what it computed.
  spec.shard = {2, 3};
  write_job_outputs(dir.path, c, spec, jobs, {2.0, 1000});
  const auto shard = nlohmann::json::parse(read_input_file(dir.path / "summary.json"));
  CHECK(shard["shard"] == "2/3");
  CHECK(shard["agent_steps_per_second"] == 500.0);

  // A run whose files are missing or are another run's.
  std::filesystem::remove(dir.path / "runs" / "embodied_run001.json");
  CHECK_THAT(message_of([&] { write_job_outputs(dir.path, c, spec, jobs, {}); }),
             Catch::Contains("embodied_run001.json"));
  write_run_files(dir.path, run_result("embodied", 0, 1.0, 1.0));
  std::filesystem::copy_file(dir.path / "runs" / "embodied_run000.json", dir.path / "runs" / "embodied_run001.json");
  CHECK_THAT(message_of([&] { write_job_outputs(dir.path, c, spec, jobs, {}); }),
             Catch::Contains("embodied_run001.json: expected the summary of embodied run 1"));
}
