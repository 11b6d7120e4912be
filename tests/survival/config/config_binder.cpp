// ConfigBinder (examples/survival/config/config_binder.hpp): one description read, written and documented; a
// rejected value described, never dumped; subnormal numbers refused; angles kept exactly.
#include "survival/config/config_binder.hpp"

#include "survival/config/survival_config.hpp"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using namespace survival;
using nlohmann::json;

namespace {

// A small description with one key of each kind.
struct Small {
  int n = 3;
  double x = 0.5;
  bool b = false;
  std::string c = "one";
  std::array<double, 2> pair{1.0, 2.0};
  double angle = degrees(30.0);
};

void describe_small(ConfigBinder& root, Small& s) {
  auto b = root.object("s", "a section");
  b.integer("n", s.n, 1, 9, {"an integer", "1.1"});
  b.number("x", s.x, Range::above(0.0, 1.0), {"a number", "2.2"});
  b.boolean("b", s.b, {"a flag", "3.3"});
  b.choice("c", s.c, {"one", "two"}, {"a choice", "ours"});
  b.numbers("pair", s.pair, Range::closed(-5.0, 5.0), {"a pair", "4"});
  b.angle_degrees("angle_deg", s.angle, Range::closed(0.0, 180.0), {"an angle", "5"});
  b.finish();
  root.finish();
}

std::string read_error(const json& j) {
  Small s;
  try {
    auto reader = ConfigBinder::reader(j);
    describe_small(reader, s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("ConfigBinder: read, write and document the same keys", "[config_binder]") {
  Small s;
  json j;
  auto writer = ConfigBinder::writer(j);
  describe_small(writer, s);
  CHECK(j ==
        json::parse(R"({"s": {"n": 3, "x": 0.5, "b": false, "c": "one", "pair": [1.0, 2.0], "angle_deg": 30.0}})"));

  Small t;
  t.n = 1;
  const json given = json::parse(R"({"s": {"n": 9, "c": "two", "angle_deg": 45}})");
  auto reader = ConfigBinder::reader(given);
  describe_small(reader, t);
  CHECK(t.n == 9);
  CHECK(t.c == "two");
  CHECK(t.x == 0.5);  // not given: kept
  CHECK(t.angle == degrees(45.0));

  std::vector<KeyEntry> entries;
  Small d;
  auto documenter = ConfigBinder::documenter(entries);
  describe_small(documenter, d);
  REQUIRE(entries.size() == 7);
  CHECK(entries[0].section());
  CHECK(entries[0].key == "s");
  CHECK(entries[0].meaning == "a section");
  CHECK(entries[1].key == "s.n");
  CHECK(entries[1].expected == "an integer in [1, 9]");
  CHECK(entries[1].default_json == "3");
  CHECK(entries[1].paper == "1.1");
  CHECK(entries[1].kind == KeyEntry::Kind::integer);
  CHECK(entries[2].expected == "a number in (0, 1]");
  CHECK(entries[2].range.lo_open);
  CHECK(entries[3].expected == "true or false");
  CHECK(entries[4].expected == "one of \"one\", \"two\"");
  CHECK(entries[4].options == std::vector<std::string>{"one", "two"});
  CHECK(entries[5].expected == "an array of 2 numbers in [-5, 5]");
  CHECK(entries[5].length == 2);
  CHECK(entries[6].kind == KeyEntry::Kind::angle);
  CHECK(entries[6].default_json == "30.0");
}

TEST_CASE("ConfigBinder: rejections say what was expected and describe what was found", "[config_binder]") {
  CHECK(read_error(json::parse(R"({"s": {"n": 10}})")) == "s.n: expected an integer in [1, 9], got 10");
  CHECK(read_error(json::parse(R"({"s": {"n": 18446744073709551615}})")) ==
        "s.n: expected an integer in [1, 9], got 18446744073709551615");
  CHECK(read_error(json::parse(R"({"s": {"n": -9223372036854775808}})")) ==
        "s.n: expected an integer in [1, 9], got -9223372036854775808");
  CHECK(read_error(json::parse(R"({"s": {"x": 0}})")) == "s.x: expected a number in (0, 1], got 0");
  CHECK(read_error(json::parse(R"({"s": {"x": [1, [2]]}})")) ==
        "s.x: expected a number in (0, 1], got an array of 2 elements");
  CHECK(read_error(json::parse(R"({"s": {"x": {"deep": {"er": 1}}}})")) ==
        "s.x: expected a number in (0, 1], got an object");
  CHECK(read_error(json::parse(R"({"s": {"b": null}})")) == "s.b: expected true or false, got null");
  CHECK(read_error(json::parse(R"({"s": {"c": "three"}})")) ==
        "s.c: expected one of \"one\", \"two\", got the string \"three\"");
  CHECK(read_error(json::parse(R"({"s": {"pair": [1, 7]}})")) == "s.pair[1]: expected a number in [-5, 5], got 7");
  CHECK(read_error(json::parse(R"({"s": []})")) == "s: expected an object, got an empty array");
  CHECK(read_error(json::parse(R"({"s": {"nn": 1}})")) ==
        "s.nn: unknown key, expected one of the keys in s (did you mean \"s.n\"? angle_deg, b, c, n, pair, x)");
  CHECK(read_error(json::parse(R"({"t": 1})")) == "t: unknown key, expected one of the keys (did you mean \"s\"? s)");
  // An integer written as a float is shown as written, so the message does not read "got 4" for an integer key.
  CHECK(read_error(json::parse(R"({"s": {"n": 4.0}})")) == "s.n: expected an integer in [1, 9], got 4.0");
  CHECK(read_error(json::parse(R"({"s": {"n": 1e3}})")) == "s.n: expected an integer in [1, 9], got 1000.0");
  CHECK(read_error(json::parse(R"({"s": {"n": -0.0}})")) == "s.n: expected an integer in [1, 9], got -0.0");
  CHECK(read_error(json::parse(R"({"s": {"n": 2.5}})")) == "s.n: expected an integer in [1, 9], got 2.5");
  // An empty key is named as "".
  CHECK_THAT(read_error(json::parse(R"({"s": {"": 1}})")), Catch::StartsWith("s.\"\": unknown key"));
  CHECK_THAT(read_error(json::parse(R"({"": 1})")), Catch::StartsWith("\"\": unknown key"));
  // A value built in code can hold what JSON text cannot: NaN, infinities, subnormals.
  CHECK(read_error(json{{"s", {{"x", std::numeric_limits<double>::quiet_NaN()}}}}) ==
        "s.x: expected a number in (0, 1], got nan");
  CHECK(read_error(json{{"s", {{"x", 4e-320}}}}) == "s.x: expected a number in (0, 1], got 4e-320");
  CHECK(read_error(json{{"s", {{"pair", {-std::numeric_limits<double>::infinity(), 0.0}}}}}) ==
        "s.pair[0]: expected a number in [-5, 5], got -inf");
  // An unknown key with control characters or a kilobyte of text is shown escaped and cut short.
  const std::string m = read_error(json{{"s", {{"bad\nkey" + std::string(1000, 'k'), 1}}}});
  CHECK(m.find('\n') == std::string::npos);
  CHECK_THAT(m, Catch::StartsWith("s.bad\\nkeykkk") && Catch::Contains("...: unknown key"));
  CHECK(m.size() < 200);
}

TEST_CASE("ConfigBinder: angles are written as the shortest degrees that give back the radians", "[config_binder]") {
  // 12 significant digits when they suffice (the paper's round degrees), else the shortest exact decimal.
  CHECK(ConfigBinder::exact_degrees(degrees(30.0)) == 30.0);
  CHECK(ConfigBinder::exact_degrees(degrees(75.0)) == 75.0);
  CHECK(ConfigBinder::exact_degrees(degrees(33.3)) == 33.3);
  for (const double d : {1e-6, 0.1, 12.345678901234567, 45.000000000000014, 179.99999999999997, 1e-300}) {
    const double r = degrees(d);
    INFO(d);
    CHECK(degrees(ConfigBinder::exact_degrees(r)) == r);
  }
  // A subnormal angle would be written back as 0: it is refused instead, naming the key.
  const std::string m = read_error(json{{"s", {{"angle_deg", 5e-324}}}});
  CHECK_THAT(m, Catch::StartsWith("s.angle_deg: expected a number in [0, 180], got 5e-324"));
  // The smallest normal number of degrees has subnormal radians, which still give back the same radians.
  Small tiny;
  const json tiny_json{{"s", {{"angle_deg", 2.2250738585072014e-308}}}};
  auto tiny_reader = ConfigBinder::reader(tiny_json);
  describe_small(tiny_reader, tiny);
  CHECK(tiny.angle > 0.0);
  CHECK(degrees(ConfigBinder::exact_degrees(tiny.angle)) == tiny.angle);
  Small s;
  const json small_angle{{"s", {{"angle_deg", 1e-300}}}};
  auto reader = ConfigBinder::reader(small_angle);
  describe_small(reader, s);
  CHECK(s.angle == degrees(1e-300));
}
