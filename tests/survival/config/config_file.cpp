// Config files (examples/survival/config/config_file.hpp): the file front end of SurvivalConfig, and a seeded
// generator of malformed configs covering every key — wrong types, missing and unknown keys, NaN, +-Infinity,
// 1e400, subnormals, negative and zero values, values out of range, bad combinations, duplicate keys, truncated
// and non-UTF-8 text, deep nesting, garbage — plus files that are not files (a folder, a FIFO, a device, an
// unreadable or oversized file). Over all of them (tests/support/config_oracle.hpp): no crash, no hang, no
// invalid value accepted, every rejection one line naming the file and the key and what was expected.
#include "survival/config/config_file.hpp"

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/config/validation.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/outputs.hpp"

#include "support/config_oracle.hpp"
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
  check("type.json", R"({"run": {"threads": "many"}})", "run.threads: expected an integer in [1, 1024], got the string \"many\"");
  check("range.json", R"({"evolution": {"elite_fraction": -0.1}})", "evolution.elite_fraction: expected a number in [0, 1]");
  check("malformed.json", "{\n  \"robots\": 4,\n  \"vision\": {\n}\n", "expected valid JSON, got a syntax error at line");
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
  CHECK_THROWS_WITH(load_config_file(f), f + ": evolution.initial_energy: expected at most evolution.max_energy (500), got 600");
  const std::string g = dir.file("ok.json", R"({"evolution": {"initial_energy": 300}})");
  CHECK(load_config_file(g).evolution.initial_energy == 300.0);
}

TEST_CASE("merge_config_text: the presets stay valid", "[config_file]") {
  for (const char* preset : {"first_model.json", "paper.json"}) {
    const std::string path = std::string(EMBEVO_TESTS_DIR) + "/../examples/survival/presets/" + preset;
    INFO(path);
    CHECK_NOTHROW(load_config_file(path));
  }
}

namespace {

// ---------------------------------------------------------------------------------------------------------------
// The generator. A case is a config text, what the oracle requires of it (rejected, naming one of `keys`; or
// accepted; or either), and a label for its kind.
enum class Expect { reject, accept, either };

struct Case {
  std::string kind;
  std::string text;
  Expect expect = Expect::reject;
  std::vector<std::string> keys;  // a rejection must name one of them (empty: any message naming the file)
};

// The key path "a.b" inside a json object.
json* at_path(json& root, const std::string& key) {
  json* j = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!j->is_object()) return nullptr;
    j = &(*j)[part];
    if (dot == std::string::npos) return j;
    start = dot + 1;
  }
}

std::string parent_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}
std::string leaf_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// The text of `base` with the value of `key` replaced by the literal `raw` (which need not be JSON).
std::string with_raw_value(const json& base, const std::string& key, const std::string& raw) {
  json copy = base;
  *at_path(copy, key) = "@@VALUE@@";
  std::string text = copy.dump(1);
  const std::size_t at = text.find("\"@@VALUE@@\"");
  return text.replace(at, 11, raw);
}

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {
    auto documenter = ConfigBinder::documenter(entries_);
    SurvivalConfig defaults;
    describe(documenter, defaults);
    // The base: the paper's configuration, small enough that an accepted variant is built and run quickly.
    SurvivalConfig small;
    small.evolution.num_virtual_agents = 2;
    small.evolution.time_sharing_steps = 10;
    small.evolution.generations = 2;
    base_ = json::parse(config_json(small));
  }

  [[nodiscard]] const std::vector<KeyEntry>& entries() const { return entries_; }

  // Every kind of damage to one key.
  void key_cases(const KeyEntry& e, std::vector<Case>& out) {
    const std::string& key = e.key;
    const auto replace = [&](const std::string& kind, const std::string& raw, Expect expect) {
      out.push_back({kind, with_raw_value(base_, key, raw), expect, {key}});
    };
    // Wrong types.
    const bool numeric = e.kind == KeyEntry::Kind::integer || e.kind == KeyEntry::Kind::seed ||
                         e.kind == KeyEntry::Kind::number || e.kind == KeyEntry::Kind::angle;
    if (numeric) {
      for (const char* raw : {"\"12\"", "true", "null", "[1]", "{}", "\"\"", "[]"}) replace("wrong type", raw, Expect::reject);
    } else if (e.kind == KeyEntry::Kind::boolean) {
      for (const char* raw : {"1", "0", "\"true\"", "null", "[true]", "{}"}) replace("wrong type", raw, Expect::reject);
    } else if (e.kind == KeyEntry::Kind::choice) {
      for (const char* raw : {"1", "true", "null", "\"\"", "\"bogus\"", "[\"x\"]"}) replace("wrong type", raw, Expect::reject);
      std::string upper = e.options.front();
      std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
      replace("wrong type", "\"" + upper + "\"", Expect::reject);
      replace("wrong type", "\"" + e.options.front() + " \"", Expect::reject);
    } else if (e.kind == KeyEntry::Kind::numbers) {
      for (const char* raw : {"5", "[1]", "[1, 2, 3]", "[\"a\", 1]", "[null, 1]", "[[1], 2]", "{}", "\"1,2\""}) {
        replace("wrong type", raw, Expect::reject);
      }
    }
    if (e.kind == KeyEntry::Kind::integer || e.kind == KeyEntry::Kind::seed) {
      for (const char* raw : {"1.5", "2.0", "1e3", "-0.5"}) replace("wrong type", raw, Expect::reject);
    }
    // Literals JSON does not have, and numbers a double cannot hold or should not.
    for (const char* raw : {"NaN", "Infinity", "-Infinity", "nan", "inf", "+1", "0x10", ".5", "1.", "01"}) {
      replace("not JSON", raw, Expect::reject);
    }
    for (const char* raw : {"1e400", "-1e400", "1e99999", "5e-324", "-5e-324", "1e-310", "2.2e-308", "1e-400"}) {
      replace("beyond a double", raw, Expect::reject);
    }
    if (e.kind == KeyEntry::Kind::numbers) {
      for (const char* raw : {"[1e400, 0]", "[0, -1e400]", "[5e-324, 0]", "[0, NaN]", "[Infinity, 0]"}) {
        replace("beyond a double", raw, Expect::reject);
      }
    }
    // Values around and beyond the range; negative and zero values.
    if (numeric || e.kind == KeyEntry::Kind::numbers) {
      const Range r = e.range;
      const bool integral = e.kind == KeyEntry::Kind::integer || e.kind == KeyEntry::Kind::seed;
      std::vector<double> values = {0.0, -1.0, -0.0, r.lo, r.hi, 1e300, -1e300, 1e18, -1e18};
      if (integral) {
        values.push_back(r.lo - 1);
        values.push_back(r.hi + 1);
      } else {
        values.push_back(r.lo - std::max(1e-9, std::fabs(r.lo) * 1e-6));
        values.push_back(r.hi + std::max(1e-9, std::fabs(r.hi) * 1e-6));
        values.push_back(std::nextafter(r.lo, -HUGE_VAL));
        values.push_back(std::nextafter(r.hi, HUGE_VAL));
      }
      for (int i = 0; i < 3; ++i) {
        const double u = embevo::uniform_real(rng_, r.lo, r.hi);
        values.push_back(integral ? std::floor(u) : u);
      }
      for (const double v : values) {
        if (integral && (std::fabs(v) > 9.2e18 || v != std::floor(v))) continue;
        const bool in = r.contains(v) && !(e.kind == KeyEntry::Kind::seed && v < 0);
        std::string raw = integral ? json(static_cast<long long>(v)).dump() : format_number_exact(v);
        if (integral && e.kind == KeyEntry::Kind::seed && v >= 9.2e18) continue;
        if (e.kind == KeyEntry::Kind::numbers) raw = "[" + raw + ", " + raw + "]";
        replace(in ? "in range" : "out of range", raw, in ? Expect::either : Expect::reject);
      }
    }
    if (e.kind == KeyEntry::Kind::seed) {
      replace("out of range", "18446744073709551616", Expect::reject);
      replace("in range", "18446744073709551615", Expect::accept);
      replace("in range", "0", Expect::accept);
    }
    if (e.kind == KeyEntry::Kind::choice) {
      for (const auto& o : e.options) replace("in range", "\"" + o + "\"", Expect::either);
    }
    if (e.kind == KeyEntry::Kind::boolean) {
      replace("in range", "true", Expect::either);
      replace("in range", "false", Expect::either);
    }
    // Deep nesting in the key's place.
    const int depth = 33 + static_cast<int>(embevo::uniform_int(rng_, 0, 3000));
    std::string deep(static_cast<std::size_t>(depth), '[');
    deep += std::string(static_cast<std::size_t>(depth), ']');
    replace("deep nesting", deep, Expect::reject);
    std::string objects;
    for (int i = 0; i < depth; ++i) objects += "{\"k\":";
    objects += "1" + std::string(static_cast<std::size_t>(depth), '}');
    replace("deep nesting", objects, Expect::reject);
    // A huge value in its place (a long string, a long array): described, not echoed.
    replace("huge value", "\"" + std::string(100000, 'x') + "\"", Expect::reject);
    std::string many = "[1";
    for (int i = 0; i < 20000; ++i) many += ",1";
    replace("huge value", many + "]", Expect::reject);
    replace("huge value", std::string(20000, '7'), Expect::reject);
    // Missing: the key's default applies.
    {
      json copy = base_;
      json& parent = parent_of(key).empty() ? copy : *at_path(copy, parent_of(key));
      parent.erase(leaf_of(key));
      out.push_back({"missing key", copy.dump(1), Expect::accept, {}});
    }
    // Unknown keys beside it: a misspelling, another case, a suffix; and a duplicate of it.
    {
      const std::string leaf = leaf_of(key);
      std::vector<std::string> wrong = {leaf + "s", leaf.substr(0, leaf.size() - 1), leaf + " ", "_" + leaf};
      std::string upper = leaf;
      upper[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(upper[0])));
      wrong.push_back(upper);
      for (const auto& w : wrong) {
        json copy = base_;
        json& parent = parent_of(key).empty() ? copy : *at_path(copy, parent_of(key));
        if (parent.contains(w)) continue;
        parent[w] = parent[leaf];
        const std::string path = (parent_of(key).empty() ? "" : parent_of(key) + ".") + printable(w, 40);
        out.push_back({"unknown key", copy.dump(1), Expect::reject, {path}});
      }
      std::string text = base_.dump(1);
      const std::string needle = "\"" + leaf + "\":";
      const std::size_t at = text.find(needle, parent_of(key).empty() ? 0 : text.find("\"" + parent_of(key) + "\":"));
      if (at != std::string::npos) {
        text.insert(at, needle + " " + at_path(base_, key)->dump() + ", ");
        out.push_back({"duplicate key", text, Expect::reject, {key}});
      }
    }
  }

  // Bad combinations: every rule of validation.hpp broken, with random magnitudes.
  void rule_cases(std::vector<Case>& out) {
    const auto u = [&](double lo, double hi) { return embevo::uniform_real(rng_, lo, hi); };
    const auto add = [&](const json& patch, const std::vector<std::string>& keys) {
      json copy = base_;
      copy.merge_patch(patch);
      out.push_back({"bad combination", copy.dump(1), Expect::reject, keys});
    };
    add({{"evolution", {{"max_energy", u(1, 400)}, {"initial_energy", u(401, 1e6)}}}}, {"evolution.initial_energy"});
    add({{"evolution", {{"time_sharings", 1000}, {"time_sharing_steps", static_cast<int>(u(10001, 1e6))}}}},
        {"evolution.time_sharing_steps"});
    add({{"evolution", {{"generations", 1000000}, {"agents_per_robot", 1000}, {"time_sharing_steps", 100000}}},
         {"run", {{"runs", 10000}}}},
        {"evolution.generations", "evolution.agents_per_robot"});
    add({{"evolution", {{"selection", "centralized"}, {"tournament_size", static_cast<int>(u(9, 16000))}}}},
        {"evolution.tournament_size"});
    add({{"robots", 16}, {"evolution", {{"agents_per_robot", 1000}}}, {"learning", {{"angle_tiles", 100}, {"distance_tiles", 100}}}},
        {"evolution.agents_per_robot"});
    add({{"run", {{"save_every", 1}}}, {"robots", 16}, {"evolution", {{"agents_per_robot", 1000}, {"generations", 1000000}}}},
        {"run.save_every", "evolution.generations"});
    for (const char* pair : {"alpha_range", "gamma_range", "lambda_range", "tau_init_range"}) {
      const double hi = u(0, 0.5);
      add({{"genotype", {{pair, {hi + u(0.01, 0.5), hi}}}}}, {std::string("genotype.") + pair});
    }
    for (const char* point : {"camera", "jaw", "ir_port", "face", "tail_led"}) {
      const double angle = u(-3.14, 3.14);
      const double r = u(0.111, 1.0);
      add({{"robot", {{point, {r * std::cos(angle), r * std::sin(angle)}}}}}, {std::string("robot.") + point});
    }
    add({{"robot", {{"wheel_base", u(0.221, 2.0)}}}}, {"robot.wheel_base"});
    add({{"robot", {{"body_radius", u(0.5, 1.0)}, {"camera", {0, 0}}, {"jaw", {0, 0}}, {"ir_port", {0, 0}}, {"face", {0, 0}},
                    {"tail_led", {0, 0}}}},
         {"arena", {{"width", u(0.1, 1.0)}}}},
        {"arena.width", "arena.height", "robots", "arena.batteries"});
    add({{"arena", {{"battery_wall_margin", u(1.25, 10)}}}}, {"arena.battery_wall_margin"});
    add({{"robots", 16}, {"arena", {{"width", u(0.5, 1.2)}, {"height", u(0.5, 1.2)}}}}, {"robots", "arena.batteries"});
    add({{"arena", {{"capture_distance", u(1.0, 10.0)}}}}, {"arena.capture_distance", "arena.batteries"});
    add({{"arena", {{"relocation_clearance", u(1.2, 10.0)}}}}, {"arena.relocation_clearance", "arena.batteries"});
    add({{"arena", {{"batteries", 32}, {"battery_radius", u(0.4, 1.0)}, {"battery_wall_margin", 0}}}}, {"arena.batteries"});
    add({{"arena", {{"step_seconds", u(1.0, 10.0)}}}}, {"arena.step_seconds"});
    add({{"task", {{"foraging_action_2", {u(1000, 2000), 0}}}}}, {"arena.step_seconds"});
    add({{"vision", {{"field_of_view_half_angle_deg", u(1, 40)}}}}, {"vision.full_range_half_angle_deg"});
    for (const char* range : {"battery_range", "tail_led_range", "face_range"}) {
      add({{"vision", {{"edge_range", u(1.3, 100)}, {"battery_range", 1.2}, {"tail_led_range", 1.2}, {"face_range", 1.2}}}},
          {"vision.battery_range", "vision.tail_led_range", "vision.face_range"});
      add({{"vision", {{range, u(0.01, 0.19)}}}}, {std::string("vision.") + range});
    }
  }

  // Damage to the text as a whole.
  void text_cases(std::vector<Case>& out) {
    const std::string full = base_.dump(1);
    // Truncated anywhere (the whole text minus its closing brace or more).
    for (int i = 0; i < 400; ++i) {
      const auto cut = static_cast<std::size_t>(embevo::uniform_int(rng_, 0, static_cast<int>(full.size()) - 2));
      out.push_back({"truncated", full.substr(0, cut), Expect::reject, {}});
    }
    // Bytes that are not UTF-8, anywhere.
    for (int i = 0; i < 400; ++i) {
      std::string t = full;
      const auto at = static_cast<std::size_t>(embevo::uniform_int(rng_, 1, static_cast<int>(full.size()) - 2));
      static const char* bad[] = {"\xff", "\xfe", "\xc0\xaf", "\xed\xa0\x80", "\x80", "\xe2\x82", "\xf8\x88\x80\x80\x80"};
      t.insert(at, bad[embevo::uniform_int(rng_, 0, 6)]);
      out.push_back({"not UTF-8", t, Expect::reject, {}});
    }
    // A non-UTF-8 string value.
    out.push_back({"not UTF-8", R"({"learning": {"traces": ")" + std::string("\xe9") + R"("}})", Expect::reject,
                   {"learning.traces"}});
    // Control characters, comments, single quotes, trailing commas, unquoted keys.
    for (const char* t : {"{\"robots\": 4,}", "{'robots': 4}", "{robots: 4}", "// c\n{}", "{} /* c */",
                          "{\"robots\":\t4\x01}", "{\"a\": \"\x01\"}", "{\"robots\" 4}", "{\"robots\": 4 4}", "{{}}",
                          "{\"robots\": [1,]}", "{\"robots\": -}", "{\"robots\": 1e}", "{\"robots\": \"\\x\"}"}) {
      out.push_back({"not JSON", t, Expect::reject, {}});
    }
    // Not an object at the top, or nothing at all.
    for (const char* t : {"[]", "[1, 2]", "\"robots\"", "4", "null", "true", "", " ", "\n\n", "\xef\xbb\xbf"}) {
      out.push_back({"not an object", t, Expect::reject, {}});
    }
    out.push_back({"byte order mark", "\xef\xbb\xbf{}", Expect::accept, {}});
    // Nested objects where a key's section should be (every section), and deep nesting at the top.
    for (const auto& e : entries_) {
      if (!e.section()) continue;
      out.push_back({"wrong type", with_raw_value(base_, e.key, "[]"), Expect::reject, {e.key}});
      out.push_back({"wrong type", with_raw_value(base_, e.key, "7"), Expect::reject, {e.key}});
      out.push_back({"unknown key", with_raw_value(base_, e.key, "{\"nonsense\": {\"deeper\": 1}}"), Expect::reject,
                     {e.key + ".nonsense"}});
    }
    for (const int depth : {33, 100, 10000, 100000}) {
      out.push_back({"deep nesting", std::string(static_cast<std::size_t>(depth), '['), Expect::reject, {}});
      std::string objects;
      for (int i = 0; i < depth; ++i) objects += "{\"robots\":";
      out.push_back({"deep nesting", objects, Expect::reject, {}});
    }
    // Random garbage.
    for (int i = 0; i < 300; ++i) {
      std::string t;
      const int n = embevo::uniform_int(rng_, 1, 200);
      for (int k = 0; k < n; ++k) t += static_cast<char>(embevo::uniform_int(rng_, 0, 255));
      out.push_back({"garbage", t, Expect::either, {}});
    }
    // Random edits of the valid text (a byte deleted, duplicated or changed).
    for (int i = 0; i < 600; ++i) {
      std::string t = full;
      const auto at = static_cast<std::size_t>(embevo::uniform_int(rng_, 0, static_cast<int>(t.size()) - 1));
      switch (embevo::uniform_int(rng_, 0, 2)) {
        case 0: t.erase(at, 1); break;
        case 1: t.insert(at, 1, t[at]); break;
        default: t[at] = "{}[],:\"0123456789.eE-+ntfa\\ "[embevo::uniform_int(rng_, 0, 29)]; break;
      }
      out.push_back({"edited", t, Expect::either, {}});
    }
  }

 private:
  embevo::Rng rng_;
  std::vector<KeyEntry> entries_;
  json base_;
};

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
      tally.failures.push_back(c.kind + ": " + why + " | input: " + printable(c.text, 160) + " | message: " + o.message);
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
  Generator generator(seed);
  std::vector<Case> cases;
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto& e : generator.entries()) {
      if (!e.section()) generator.key_cases(e, cases);
    }
    generator.rule_cases(cases);
  }
  generator.text_cases(cases);
  // Every key is covered.
  for (const auto& e : generator.entries()) {
    if (e.section()) continue;
    const bool covered = std::any_of(cases.begin(), cases.end(), [&](const Case& c) {
      return c.kind == "out of range" || c.kind == "wrong type" ? std::find(c.keys.begin(), c.keys.end(), e.key) != c.keys.end()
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
