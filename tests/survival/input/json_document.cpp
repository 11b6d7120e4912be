// parse_json_document (examples/survival/input/json_document.hpp): nlohmann's parser with the checks a damaged
// or hand-written input file needs, every error one line with its key path and never the offending text.
#include "survival/input/json_document.hpp"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <string>

using survival::JsonDocumentError;
using survival::parse_json_document;

namespace {

// "KEY: DETAIL" of the error ("" when the text parses).
std::string error_of(const std::string& text, std::size_t depth = survival::kMaxJsonDepth) {
  nlohmann::json j;
  JsonDocumentError e;
  if (parse_json_document(text, j, e, depth)) return "";
  return e.key.empty() ? e.detail : e.key + ": " + e.detail;
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("parse_json_document: a valid document is the same as nlohmann's parse", "[json_document]") {
  const std::string text = R"({"a": {"b": [1, -2, 3.5, "x", true, null, {"c": []}]}, "d": 18446744073709551615})";
  nlohmann::json j;
  JsonDocumentError e;
  REQUIRE(parse_json_document(text, j, e));
  CHECK(j == nlohmann::json::parse(text));
  CHECK(j["d"].is_number_unsigned());
  CHECK(j["a"]["b"][1].is_number_integer());
  REQUIRE(parse_json_document("\xef\xbb\xbf{}", j, e));  // a UTF-8 byte order mark is allowed
  CHECK(j == nlohmann::json::object());
  REQUIRE(parse_json_document("[]", j, e));
  CHECK(j.is_array());
}

TEST_CASE("parse_json_document: syntax errors give the line and column, not the text", "[json_document]") {
  const std::string m = error_of("{\n  \"robots\": 4,\n  \"vision\": {\n}\n");
  CHECK(one_line(m));
  CHECK_THAT(m, Catch::Contains("expected valid JSON, got a syntax error at line ") &&
                    Catch::Contains("unexpected end of input"));
  // The offending token is never echoed: not a long one, not one with control bytes or invalid UTF-8.
  const std::string secret = "SECRET" + std::string(2000, 'q');
  const std::string n = error_of("{\"a\": " + secret + "}");
  CHECK(one_line(n));
  CHECK_THAT(n, !Catch::Contains("SECRET") && Catch::Contains("invalid literal"));
  CHECK(n.size() < 200);
  CHECK_THAT(error_of("{\"a\": \"\xff\"}"), Catch::Contains("ill-formed UTF-8") && !Catch::Contains("\xff"));
  // Not even an echo that imitates nlohmann's own "; expected" (the fuzzer found this one).
  const std::string sly = error_of("{\"k\": \"a'; expected std::thing\xff\"}");
  CHECK_THAT(sly, Catch::EndsWith("(syntax error while parsing value - invalid string: ill-formed UTF-8 byte)") &&
                      !Catch::Contains("std::"));
  CHECK_THAT(error_of("{\"a\": \"x\ny\"}"), Catch::Contains("control character"));
  CHECK_THAT(error_of("{\"a\": 1} trailing"), Catch::Contains("expected end of input"));
  CHECK_THAT(error_of("{\"a\": 1,}"), Catch::StartsWith("a: expected valid JSON, got a syntax error"));
  CHECK_THAT(error_of("{\"a\": \"\\ud800\"}"), Catch::Contains("surrogate"));
}

TEST_CASE("parse_json_document: empty and truncated files", "[json_document]") {
  CHECK(error_of("") == "the file is empty, expected a JSON object");
  CHECK(error_of(" \n\t ") == "the file is empty, expected a JSON object");
  const std::string full = R"({"evolution": {"generations": 12, "selection": "embodied"}})";
  for (std::size_t cut = 1; cut < full.size(); ++cut) {
    const std::string m = error_of(full.substr(0, cut));
    INFO(full.substr(0, cut));
    CHECK(one_line(m));
    CHECK_THAT(m, Catch::Contains("expected valid JSON, got a syntax error at line 1"));
  }
}

TEST_CASE("parse_json_document: numbers beyond a double, or below its smallest normal value, name their key",
          "[json_document]") {
  CHECK(error_of(R"({"arena": {"width": 1e400}})") ==
        "arena.width: expected a number, got 1e400, beyond the range of a double (1.8e308)");
  CHECK(error_of(R"({"x": [1, -1e999]})") ==
        "x[1]: expected a number, got -1e999, beyond the range of a double (1.8e308)");
  CHECK_THAT(error_of(R"({"g": {"s": 1e-320}})"), Catch::StartsWith("g.s: expected a number, got 1e-320, below the "
                                                                     "smallest normal double"));
  CHECK_THAT(error_of(R"({"g": 1e-400})"), Catch::StartsWith("g: expected a number, got 1e-400, which is too small"));
  CHECK_THAT(error_of(R"({"g": -4.9e-324})"), Catch::Contains("below the smallest normal double"));
  // A literal that long is not repeated.
  const std::string m = error_of("{\"g\": 1" + std::string(500, '0') + "}");
  CHECK_THAT(m, Catch::Contains("a number literal of 501 characters"));
  // Zeros, the smallest normal and huge integers are fine; an integer too big for 64 bits becomes a double.
  CHECK(error_of(R"({"a": 0, "b": -0.0, "c": 0e-999, "d": 2.2250738585072014e-308, "e": 1e308})") == "");
  nlohmann::json j;
  JsonDocumentError e;
  REQUIRE(parse_json_document("[18446744073709551616]", j, e));
  CHECK(j[0].is_number_float());
  // Where subnormals are data (saved genes), they are kept.
  REQUIRE(parse_json_document("[4e-320]", j, e, survival::kMaxJsonDepth, true));
  CHECK(j[0].get<double>() == 4e-320);
}

TEST_CASE("parse_json_document: duplicate keys are rejected, naming the key", "[json_document]") {
  CHECK(error_of(R"({"robots": 2, "robots": 3})") == "robots: duplicate key, expected each key once in an object");
  CHECK(error_of(R"({"a": {"b": 1, "c": 2, "b": 1}})") == "a.b: duplicate key, expected each key once in an object");
  CHECK(error_of(R"([{"k": 1}, {"k": 2}])") == "");  // the same key in different objects is fine
}

TEST_CASE("parse_json_document: nesting is bounded, however deep the file", "[json_document]") {
  CHECK(error_of("[[[1]]]", 3) == "");
  CHECK_THAT(error_of("[[[[1]]]]", 3), Catch::EndsWith("expected at most 3 levels of nesting, got more"));
  // 100000 levels (the issue's crash): rejected at the bound, no recursion anywhere.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string m = error_of(deep);
  CHECK(one_line(m));
  CHECK_THAT(m, Catch::EndsWith("expected at most 32 levels of nesting, got more"));
  const std::string objects = [] {
    std::string s;
    for (int i = 0; i < 100000; ++i) s += "{\"k\":";
    return s;
  }();
  CHECK_THAT(error_of(objects),
             Catch::StartsWith("k.k.k.") && Catch::EndsWith("expected at most 32 levels of nesting, got more"));
}

TEST_CASE("parse_json_document: a deep path of long keys keeps its innermost levels within 200 bytes",
          "[json_document]") {
  // 31 levels of 40-character keys (kkk...k00 to kkk...k30) and a syntax error inside the last (the fuzzer's
  // message of 1232 characters). Each level takes 41 bytes with its '.': the last four (164 bytes) fit in 200,
  // the fifth (205) does not, so the path is "..." and levels 27 to 30.
  const auto key = [](int i) { return std::string(38, 'k') + (i < 10 ? "0" : "") + std::to_string(i); };
  std::string text;
  for (int i = 0; i <= 30; ++i) text += "{\"" + key(i) + "\": ";
  text += "1e}";
  const std::string m = error_of(text);
  CHECK(one_line(m));
  CHECK(m.rfind("..." + key(27) + "." + key(28) + "." + key(29) + "." + key(30) + ": expected valid JSON", 0) == 0);
  CHECK(m.size() < 400);
}

TEST_CASE("parse_json_document: key paths through arrays", "[json_document]") {
  CHECK(error_of(R"({"a": [0, [1, 2, 1e400]]})") ==
        "a[1][2]: expected a number, got 1e400, beyond the range of a double (1.8e308)");
  CHECK(error_of(R"({"a": [{"b": 1}, {"c": 1e-310}]})").rfind("a[1].c: ", 0) == 0);
  // A key with control characters is shown escaped.
  CHECK(error_of("{\"a\\nb\": 1, \"a\\nb\": 2}") == "a\\nb: duplicate key, expected each key once in an object");
}
