// A sweep file (examples/survival/experiment/sweep_file.hpp): its points and runs, the point configurations,
// sweep.json written and read back, and every malformed sweep refused naming the key.
#include "survival/experiment/sweep_file.hpp"

#include "survival/config/survival_config.hpp"

#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <functional>
#include <string>

using namespace survival;
using embevo_test::ScratchDir;

namespace {

std::string refused(const std::string& text) {
  try {
    (void)parse_sweep(text, "s.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("sweep file: points in order, their overrides, the runs per point", "[sweep_file]") {
  const Sweep s = parse_sweep(R"({"runs": 8, "points": [{"name": "paper", "config": {}},
      {"name": "answers", "config": {"task": {"cooldown_answers": true}}}, {"name": "slide+wheel_base_0.09"}]})",
                              "s.json");
  CHECK(s.runs == 8);
  REQUIRE(s.points.size() == 3);
  CHECK(s.points[0].name == "paper");
  CHECK(s.points[1].name == "answers");
  CHECK(s.points[2].name == "slide+wheel_base_0.09");
  CHECK(s.points[2].overrides == nlohmann::ordered_json::object());

  SurvivalConfig base;
  base.run.runs = 3;
  base.run.seed = 9;
  base.evolution.generations = 12;
  const SurvivalConfig answers = point_config(base, s, s.points[1], "s.json");
  CHECK(answers.task.cooldown_answers);
  CHECK(answers.run.runs == 8);              // the sweep's runs
  CHECK(answers.run.seed == 9);              // the base's, not overridden
  CHECK(answers.evolution.generations == 12);
  const SurvivalConfig paper = point_config(base, s, s.points[0], "s.json");
  CHECK_FALSE(paper.task.cooldown_answers);
  // Without "runs", each point keeps its own.
  const Sweep own = parse_sweep(R"({"points": [{"name": "p", "config": {"run": {"runs": 5}}}]})", "s.json");
  CHECK(own.runs == 0);
  CHECK(point_config(base, own, own.points[0], "s.json").run.runs == 5);
}

TEST_CASE("sweep file: malformed sweeps name the file and the key", "[sweep_file]") {
  CHECK_THAT(refused("["), Catch::StartsWith("s.json"));
  CHECK_THAT(refused("[]"), Catch::Contains("expected a JSON object"));
  CHECK_THAT(refused(R"({"points": [{"name": "a"}], "run": 3})"), Catch::Contains("run: unknown key"));
  CHECK_THAT(refused(R"({"runs": 0, "points": [{"name": "a"}]})"),
             Catch::Contains("runs: expected an integer in [1, 10000]"));
  CHECK_THAT(refused(R"({"runs": 2.5, "points": [{"name": "a"}]})"), Catch::Contains("runs: expected an integer"));
  CHECK_THAT(refused(R"({"points": []})"), Catch::Contains("points: expected an array of 1 to"));
  CHECK_THAT(refused(R"({"runs": 2})"), Catch::Contains("points: expected an array"));
  CHECK_THAT(refused(R"({"points": [3]})"), Catch::Contains("points[0]: expected an object"));
  CHECK_THAT(refused(R"({"points": [{"name": "a", "cfg": {}}]})"), Catch::Contains("points[0].cfg: unknown key"));
  CHECK_THAT(refused(R"({"points": [{"config": {}}]})"), Catch::Contains("points[0].name: expected a folder name"));
  for (const char* name : {"", ".hidden", "a/b", "../up", "runs", "populations", "sp ace",
                           "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"}) {  // 65 characters
    INFO(name);
    CHECK_THAT(refused(std::string(R"({"points": [{"name": ")") + name + R"("}]})"),
               Catch::Contains("points[0].name: expected a folder name"));
  }
  CHECK_THAT(refused(R"({"points": [{"name": "a"}, {"name": "a"}]})"),
             Catch::Contains("points[1].name: expected a name of its own"));
  CHECK_THAT(refused(R"({"points": [{"name": "a", "config": 3}]})"),
             Catch::Contains("points[0].config: expected an object"));
  CHECK_THAT(refused(R"({"points": [{"name": "a"}, {"name": "a", "name": "b"}]})"), Catch::Contains("name"));

  // The overrides are checked as a --config file: the error names the sweep file, the point and the key.
  const Sweep s = parse_sweep(R"({"points": [{"name": "bad", "config": {"vision": {"fov": 70}}},
      {"name": "far", "config": {"robots": 99}}, {"name": "threads", "config": {"run": {"threads": 4}}}]})",
                              "s.json");
  const auto config_error = [&](int i) {
    try {
      (void)point_config(SurvivalConfig{}, s, s.points[static_cast<std::size_t>(i)], "s.json");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(config_error(0), Catch::Contains("s.json (point bad): vision.fov: unknown key"));
  CHECK_THAT(config_error(1), Catch::Contains("s.json (point far): robots: expected an integer in [1, 16]"));
  CHECK_THAT(config_error(2), Catch::Contains("run.threads: not set by a point"));
}

TEST_CASE("sweep.json: written and read back; another program's refused", "[sweep_file]") {
  const ScratchDir dir("sweep_json");
  Sweep s;
  s.runs = 4;
  s.points = {{"p1", nlohmann::ordered_json::parse(R"({"task": {"cooldown_answers": true}, "robots": 3})")},
              {"p2", nlohmann::ordered_json::object()}};
  (void)dir.file("sweep.json", sweep_json(s));
  const Sweep back = read_sweep_folder(dir.path.string());
  CHECK(back.runs == 4);
  REQUIRE(back.points.size() == 2);
  CHECK(back.points[0].name == "p1");
  CHECK(back.points[0].overrides.dump() == R"({"task":{"cooldown_answers":true},"robots":3})");  // key order kept
  CHECK(sweep_json(back) == sweep_json(s));
  (void)dir.file("sweep.json", R"({"program": "transfer", "format": 1, "points": [{"name": "a"}]})");
  CHECK_THROWS_WITH(read_sweep_folder(dir.path.string()), Catch::Contains("expected \"program\": \"survival\""));
}
