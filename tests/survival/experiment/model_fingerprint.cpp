// The model fingerprint (examples/survival/experiment/model_fingerprint.hpp): FNV-1a by hand, and a fingerprint
// that is stable, and changes when the model does.
#include "survival/experiment/model_fingerprint.hpp"

#include "survival/config/survival_config.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace survival;

TEST_CASE("fnv1a64: the published test values", "[model_fingerprint]") {
  CHECK(fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(fnv1a64("foobar") == 0x85944171f73967e8ULL);
}

// The probe tells the two sources of elementary functions apart: the tiny run alone did not (its outputs were
// the same in the default and the portable build).
TEST_CASE("math_probe: the same every time, another for the C library's functions than for embevo::math",
          "[model_fingerprint]") {
  CHECK(math_probe<embevo::LibmMath>() == math_probe<embevo::LibmMath>());
  CHECK(math_probe<embevo::PortableMath>() == math_probe<embevo::PortableMath>());
  CHECK(math_probe<embevo::LibmMath>() != math_probe<embevo::PortableMath>());
}

TEST_CASE("model fingerprint: 16 hex digits, the same every time, another for another model", "[model_fingerprint]") {
  const std::string a = model_fingerprint();
  REQUIRE(a.size() == 16);
  CHECK(a.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(model_fingerprint() == a);
  CHECK(fingerprint_of(fingerprint_config()) == a);
  SurvivalConfig other = fingerprint_config();
  other.task.battery_reward = 2.0;  // another reward: other learning, other genes
  CHECK(fingerprint_of(other) != a);
  SurvivalConfig seed = fingerprint_config();
  seed.run.seed += 1;
  CHECK(fingerprint_of(seed) != a);
}
