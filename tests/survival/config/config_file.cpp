// Config files (examples/survival/config/config_file.hpp): the file front end of SurvivalConfig, and the seeded
// generator of malformed configs (tests/support/malformed_configs.hpp) covering every key — wrong types, missing and
// unknown keys, NaN, +-Infinity, 1e400, subnormals, negative and zero values, values out of range, bad combinations,
// duplicate keys, truncated and non-UTF-8 text, deep nesting, garbage — plus files that are not files (a folder, a
// FIFO, a device, an unreadable or oversized file). Over all of them (tests/support/config_oracle.hpp): no crash, no
// hang, no invalid value accepted, every rejection one line naming the file and the key and what was expected.
#include "survival/config/config_file.hpp"

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/config/validation.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/outputs.hpp"

#include "support/config_oracle.hpp"
#include "support/malformed_configs.hpp"
#include "support/scratch_dir.hpp"

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace survival;
using nlohmann::json;

namespace {

std::string merge_error(const std::string& file) {
  SurvivalConfig c;
  try {
    merge_config_file(c, file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("merge_config_file: a good file is applied over the given config", "[config_file]") {
  const embevo_test::ScratchDir dir("config-file");
  SurvivalConfig c;
  c.arena.width = 3.0;
  merge_config_file(c, dir.file("good.json", R"({"robots": 2, "evolution": {"generations": 9}})"));
  CHECK(c.robots == 2);
  CHECK(c.evolution.generations == 9);
  CHECK(c.arena.width == 3.0);
}

TEST_CASE("merge_config_file: errors are one line starting with the file's name", "[config_file]") {
  const embevo_test::ScratchDir dir("config-file-errors");
  const auto check = [&](const std::string& name, const std::string& text, const std::string& expected) {
    const std::string f = dir.file(name, text);
    const std::string m = merge_error(f);
    INFO(m);
    CHECK(one_line(m));
    CHECK_THAT(m, Catch::StartsWith(f + ": ") && Catch::Contains(expected));
  };
  check("unknown.json", R"({"vision": {"fov": 70}})", "vision.fov: unknown key");
  check("type.json", R"({"run": {"threads": "many"}})",
        "run.threads: expected an integer in [1, 1024], got the string \"many\"");
  check("range.json", R"({"evolution": {"elite_fraction": -0.1}})",
        "evolution.elite_fraction: expected a number in [0, 1]");
  check("malformed.json", "{\n  \"robots\": 4,\n  \"vision\": {\n}\n",
        "expected valid JSON, got a syntax error at line");
  check("array.json", "[1, 2]", "expected a JSON object at the top level, got an array of 2 elements");
  check("empty.json", "", "the file is empty, expected a JSON object");
  check("duplicate.json", R"({"robots": 2, "robots": 3})", "robots: duplicate key");
  check("nan.json", R"({"arena": {"width": NaN}})", "arena.width: expected valid JSON");
  check("huge_number.json", R"({"arena": {"width": 1e400}})", "arena.width: expected a number, got 1e400");
  const std::string missing = (dir.path / "no_such_config.json").string();
  CHECK_THAT(merge_error(missing), Catch::StartsWith(missing + ": expected a config file, but there is no such file"));
  CHECK_THAT(merge_error(dir.path.string()), Catch::EndsWith("is a folder, expected a config file"));
}

TEST_CASE("load_config_file: the rules between keys name the file too", "[config_file]") {
  const embevo_test::ScratchDir dir("config-file-rules");
  const std::string f = dir.file("energy.json", R"({"evolution": {"initial_energy": 600}})");
  CHECK_THROWS_WITH(load_config_file(f),
                    f + ": evolution.initial_energy: expected at most evolution.max_energy (500), got 600");
  const std::string g = dir.file("ok.json", R"({"evolution": {"initial_energy": 300}})");
  CHECK(load_config_file(g).evolution.initial_energy == 300.0);
}

TEST_CASE("merge_config_text: the presets stay valid", "[config_file]") {
  for (const char* preset : {"first_model.json", "second_model.json", "paper.json", "tail_led_behind.json"}) {
    const std::string path = std::string(EMBEVO_TESTS_DIR) + "/../examples/survival/presets/" + preset;
    INFO(path);
    CHECK_NOTHROW(load_config_file(path));
  }
}

namespace {

using embevo_test::Case;
using embevo_test::Expect;

struct Tally {
  std::map<std::string, int> cases;
  std::map<std::string, int> rejected;
  int must_reject = 0;
  int rejected_total = 0;
  int accepted_total = 0;
  std::vector<std::string> failures;
};

void judge(const Case& c, const std::string& label, Tally& tally, bool run) {
  const embevo_test::ConfigOutcome o = embevo_test::read_config_text(c.text, label);
  ++tally.cases[c.kind];
  if (c.expect == Expect::reject) ++tally.must_reject;
  const auto fail = [&](const std::string& why) {
    if (tally.failures.size() < 30) {
      tally.failures.push_back(c.kind + ": " + why + " | input: " + printable(c.text, 160) + " | message: " +
                               o.message);
    } else {
      tally.failures.push_back("");
    }
  };
  if (!o.unexpected.empty()) return fail(o.unexpected);
  if (o.accepted) {
    ++tally.accepted_total;
    if (c.expect == Expect::reject) return fail("an invalid config was accepted");
    const std::string problem = embevo_test::check_accepted(o.config, run);
    if (!problem.empty()) fail(problem);
    return;
  }
  ++tally.rejected_total;
  ++tally.rejected[c.kind];
  if (c.expect == Expect::accept) return fail("a valid config was rejected");
  // A value in its own range may break a rule between keys: then any key may be the one named.
  const std::string problem =
      embevo_test::check_rejection(o.message, label, c.expect == Expect::reject ? c.keys : std::vector<std::string>{},
                                   o.detail);
  if (!problem.empty()) fail(problem);
}

}  // namespace

TEST_CASE("malformed configs: at least 10000, covering every key; none crashes, hangs, or is accepted, and every "
          "rejection is one line naming the file and the key",
          "[config_file][generated]") {
  const std::uint64_t seed = 20110419;
  const std::vector<Case> cases = embevo_test::malformed_configs(seed);
  // Every key is covered.
  const embevo_test::Generator keys(seed);
  for (const auto& e : keys.entries()) {
    if (e.section()) continue;
    const bool covered = std::any_of(cases.begin(), cases.end(), [&](const Case& c) {
      return c.kind == "out of range" || c.kind == "wrong type"
                 ? std::find(c.keys.begin(), c.keys.end(), e.key) != c.keys.end()
                 : false;
    });
    INFO(e.key);
    CHECK(covered);
  }
  Tally tally;
  double slowest = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    judge(cases[i], "generated-" + std::to_string(i % 7) + ".json", tally, i % 5 == 0);
    slowest = std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("malformed configs (seed %llu): %zu cases, %d must be rejected, %d rejected, %d accepted, %zu failures; "
              "%.1f s, slowest case %.3f s\n",
              static_cast<unsigned long long>(seed), cases.size(), tally.must_reject, tally.rejected_total,
              tally.accepted_total, tally.failures.size(), wall, slowest);
  for (const auto& [kind, n] : tally.cases) {
    std::printf("  %-18s %6d cases, %6d rejected\n", kind.c_str(), n, tally.rejected[kind]);
  }
  for (const auto& f : tally.failures) {
    if (!f.empty()) UNSCOPED_INFO(f);
  }
  CHECK(tally.failures.empty());
  CHECK(tally.must_reject >= 10000);
  CHECK(slowest < 2.0);  // no hang: every case is decided at once
}

TEST_CASE("malformed config files: not files, too large, unreadable", "[config_file][generated]") {
  const embevo_test::ScratchDir dir("config-file-kinds");
  const auto check = [&](const std::string& path, const std::string& expected) {
    const auto start = std::chrono::steady_clock::now();
    const std::string m = merge_error(path);
    INFO(path << " -> " << m);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
    CHECK(embevo_test::check_rejection(m, path).empty());
    CHECK_THAT(m, Catch::Contains(expected));
  };
  check(dir.path.string(), "is a folder");
  const auto fifo = dir.path / "fifo.json";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  check(fifo.string(), "not a regular file");
  check("/dev/zero", "not a regular file");
  check("/dev/null", "not a regular file");
  check("/proc/self/mem", "reading it failed");
  check((dir.path / "missing.json").string(), "no such file");
  check(dir.file("big.json", "{" + std::string(2 << 20, ' ') + "}"), "of at most 1 MiB, got a larger one");
  check(dir.file("empty.json", ""), "the file is empty");
  std::filesystem::create_directory_symlink(dir.path, dir.path / "link.json");
  check((dir.path / "link.json").string(), "is a folder");
  const std::string unreadable = dir.file("unreadable.json", "{}");
  ::chmod(unreadable.c_str(), 0);
  if (::geteuid() != 0) check(unreadable, "cannot open it");
}
