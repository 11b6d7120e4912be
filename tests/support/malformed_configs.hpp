// A seeded generator of malformed survival config files covering every key (describe() in
// config/survival_config.hpp): wrong types, missing and unknown keys, NaN, +-Infinity, 1e400, subnormals,
// negative and zero values, values out of range, bad combinations (every rule of config/validation.hpp),
// duplicate keys, truncated and non-UTF-8 text, deep nesting, huge values, garbage. Shared by the in-process test
// (tests/survival/config/config_file.cpp, which judges every case with tests/support/config_oracle.hpp) and the
// test that feeds a sample of them to the real programs (tests/survival/programs/bad_inputs.cpp).
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/input/text.hpp"

#include <embevo/random/distributions.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace embevo_test {

// A case is a config text, what the oracle requires of it (rejected, naming one of `keys`; or accepted; or
// either), and a label for its kind.
enum class Expect { reject, accept, either };

struct Case {
  std::string kind;
  std::string text;
  Expect expect = Expect::reject;
  std::vector<std::string> keys;  // a rejection must name one of them (empty: any message naming the file)
};

// The key path "a.b" inside a json object.
inline nlohmann::json* at_path(nlohmann::json& root, const std::string& key) {
  nlohmann::json* j = &root;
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

inline std::string parent_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}
inline std::string leaf_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// The text of `base` with the value of `key` replaced by the literal `raw` (which need not be JSON).
inline std::string with_raw_value(const nlohmann::json& base, const std::string& key, const std::string& raw) {
  nlohmann::json copy = base;
  *at_path(copy, key) = "@@VALUE@@";
  std::string text = copy.dump(1);
  const std::size_t at = text.find("\"@@VALUE@@\"");
  return text.replace(at, 11, raw);
}

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {
    auto documenter = survival::ConfigBinder::documenter(entries_);
    survival::SurvivalConfig defaults;
    survival::describe(documenter, defaults);
    // The base: the paper's configuration, small enough that an accepted variant is built and run quickly.
    survival::SurvivalConfig small;
    small.evolution.num_virtual_agents = 2;
    small.evolution.time_sharing_steps = 10;
    small.evolution.generations = 2;
    base_ = nlohmann::json::parse(survival::config_json(small));
  }

  [[nodiscard]] const std::vector<survival::KeyEntry>& entries() const { return entries_; }

  // Every kind of damage to one key.
  void key_cases(const survival::KeyEntry& e, std::vector<Case>& out) {
    const std::string& key = e.key;
    const auto replace = [&](const std::string& kind, const std::string& raw, Expect expect) {
      out.push_back({kind, with_raw_value(base_, key, raw), expect, {key}});
    };
    // Wrong types.
    const bool numeric = e.kind == survival::KeyEntry::Kind::integer || e.kind == survival::KeyEntry::Kind::seed ||
                         e.kind == survival::KeyEntry::Kind::number || e.kind == survival::KeyEntry::Kind::angle;
    if (numeric) {
      for (const char* raw : {"\"12\"", "true", "null", "[1]", "{}", "\"\"", "[]"}) {
        replace("wrong type", raw, Expect::reject);
      }
    } else if (e.kind == survival::KeyEntry::Kind::boolean) {
      for (const char* raw : {"1", "0", "\"true\"", "null", "[true]", "{}"}) replace("wrong type", raw, Expect::reject);
    } else if (e.kind == survival::KeyEntry::Kind::choice) {
      for (const char* raw : {"1", "true", "null", "\"\"", "\"bogus\"", "[\"x\"]"}) {
        replace("wrong type", raw, Expect::reject);
      }
      std::string upper = e.options.front();
      std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
      replace("wrong type", "\"" + upper + "\"", Expect::reject);
      replace("wrong type", "\"" + e.options.front() + " \"", Expect::reject);
    } else if (e.kind == survival::KeyEntry::Kind::numbers) {
      for (const char* raw : {"5", "[1]", "[1, 2, 3]", "[\"a\", 1]", "[null, 1]", "[[1], 2]", "{}", "\"1,2\""}) {
        replace("wrong type", raw, Expect::reject);
      }
    }
    if (e.kind == survival::KeyEntry::Kind::integer || e.kind == survival::KeyEntry::Kind::seed) {
      for (const char* raw : {"1.5", "2.0", "1e3", "-0.5"}) replace("wrong type", raw, Expect::reject);
    }
    // Literals JSON does not have, and numbers a double cannot hold or should not.
    for (const char* raw : {"NaN", "Infinity", "-Infinity", "nan", "inf", "+1", "0x10", ".5", "1.", "01"}) {
      replace("not JSON", raw, Expect::reject);
    }
    for (const char* raw : {"1e400", "-1e400", "1e99999", "5e-324", "-5e-324", "1e-310", "2.2e-308", "1e-400"}) {
      replace("beyond a double", raw, Expect::reject);
    }
    if (e.kind == survival::KeyEntry::Kind::numbers) {
      for (const char* raw : {"[1e400, 0]", "[0, -1e400]", "[5e-324, 0]", "[0, NaN]", "[Infinity, 0]"}) {
        replace("beyond a double", raw, Expect::reject);
      }
    }
    // Values around and beyond the range; negative and zero values.
    if (numeric || e.kind == survival::KeyEntry::Kind::numbers) {
      const survival::Range r = e.range;
      const bool integral = e.kind == survival::KeyEntry::Kind::integer || e.kind == survival::KeyEntry::Kind::seed;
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
        const bool in = r.contains(v) && !(e.kind == survival::KeyEntry::Kind::seed && v < 0);
        std::string raw =
            integral ? nlohmann::json(static_cast<long long>(v)).dump() : survival::format_number_exact(v);
        if (integral && e.kind == survival::KeyEntry::Kind::seed && v >= 9.2e18) continue;
        if (e.kind == survival::KeyEntry::Kind::numbers) raw = "[" + raw + ", " + raw + "]";
        replace(in ? "in range" : "out of range", raw, in ? Expect::either : Expect::reject);
      }
    }
    if (e.kind == survival::KeyEntry::Kind::seed) {
      replace("out of range", "18446744073709551616", Expect::reject);
      replace("in range", "18446744073709551615", Expect::accept);
      replace("in range", "0", Expect::accept);
    }
    if (e.kind == survival::KeyEntry::Kind::choice) {
      for (const auto& o : e.options) replace("in range", "\"" + o + "\"", Expect::either);
    }
    if (e.kind == survival::KeyEntry::Kind::boolean) {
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
      nlohmann::json copy = base_;
      nlohmann::json& parent = parent_of(key).empty() ? copy : *at_path(copy, parent_of(key));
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
        nlohmann::json copy = base_;
        nlohmann::json& parent = parent_of(key).empty() ? copy : *at_path(copy, parent_of(key));
        if (parent.contains(w)) continue;
        parent[w] = parent[leaf];
        const std::string path = (parent_of(key).empty() ? "" : parent_of(key) + ".") + survival::printable(w, 40);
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
    const auto add = [&](const nlohmann::json& patch, const std::vector<std::string>& keys) {
      nlohmann::json copy = base_;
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
    add({{"robots", 16}, {"evolution", {{"agents_per_robot", 1000}}},
         {"learning", {{"angle_tiles", 100}, {"distance_tiles", 100}}}},
        {"evolution.agents_per_robot"});
    add({{"run", {{"save_every", 1}}}, {"robots", 16},
         {"evolution", {{"agents_per_robot", 1000}, {"generations", 1000000}}}},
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
    add({{"robot", {{"body_radius", u(0.5, 1.0)}, {"camera", {0, 0}}, {"jaw", {0, 0}}, {"ir_port", {0, 0}},
                    {"face", {0, 0}}, {"tail_led", {0, 0}}}},
         {"arena", {{"width", u(0.1, 1.0)}}}},
        {"arena.width", "arena.height", "robots", "arena.batteries"});
    add({{"arena", {{"battery_wall_margin", u(1.25, 10)}}}}, {"arena.battery_wall_margin"});
    add({{"robots", 16}, {"arena", {{"width", u(0.5, 1.2)}, {"height", u(0.5, 1.2)}}}}, {"robots", "arena.batteries"});
    add({{"arena", {{"capture_distance", u(1.0, 10.0)}}}}, {"arena.capture_distance", "arena.batteries"});
    add({{"arena", {{"relocation_clearance", u(1.2, 10.0)}}}}, {"arena.relocation_clearance", "arena.batteries"});
    add({{"arena", {{"batteries", 32}, {"battery_radius", u(0.4, 1.0)}, {"battery_wall_margin", 0}}}},
        {"arena.batteries"});
    add({{"arena", {{"step_seconds", u(1.0, 10.0)}}}}, {"arena.step_seconds"});
    add({{"task", {{"foraging_action_2", {u(1000, 2000), 0}}}}}, {"arena.step_seconds"});
    add({{"vision", {{"field_of_view_half_angle_deg", u(1, 40)}}}}, {"vision.full_range_half_angle_deg"});
    for (const char* range : {"battery_range", "tail_led_range", "face_range"}) {
      add({{"vision",
            {{"edge_range", u(1.3, 100)}, {"battery_range", 1.2}, {"tail_led_range", 1.2}, {"face_range", 1.2}}}},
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
      static const char* bad[] = {"\xff", "\xfe", "\xc0\xaf", "\xed\xa0\x80",
                                  "\x80", "\xe2\x82", "\xf8\x88\x80\x80\x80"};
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
    // Random edits of the valid text (a byte deleted, duplicated or changed to one of JSON's own).
    static constexpr char kEditBytes[] = "{}[],:\"0123456789.eE-+ntfa\\ ";  // 28 bytes and the final NUL
    for (int i = 0; i < 600; ++i) {
      std::string t = full;
      const auto at = static_cast<std::size_t>(embevo::uniform_int(rng_, 0, static_cast<int>(t.size()) - 1));
      switch (embevo::uniform_int(rng_, 0, 2)) {
        case 0: t.erase(at, 1); break;
        case 1: t.insert(at, 1, t[at]); break;
        default: t[at] = kEditBytes[embevo::uniform_int(rng_, 0, static_cast<int>(sizeof kEditBytes) - 2)]; break;
      }
      out.push_back({"edited", t, Expect::either, {}});
    }
  }

 private:
  embevo::Rng rng_;
  std::vector<survival::KeyEntry> entries_;
  nlohmann::json base_;
};

// The whole generated set for `seed`: three passes over every key's damage and the broken rules (fresh random
// magnitudes each pass), then the damage to the text as a whole.
inline std::vector<Case> malformed_configs(std::uint64_t seed) {
  Generator generator(seed);
  std::vector<Case> cases;
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto& e : generator.entries()) {
      if (!e.section()) generator.key_cases(e, cases);
    }
    generator.rule_cases(cases);
  }
  generator.text_cases(cases);
  return cases;
}

}  // namespace embevo_test
