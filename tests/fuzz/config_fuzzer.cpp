// A libFuzzer target for the config reader and validator (examples/survival/config/config_file.hpp,
// validation.hpp): any bytes, read as a config file over the paper's settings. What must hold of every input is
// tests/support/config_oracle.hpp's: no crash (the sanitizers watch), no exception of another type, a rejection
// of exactly one line naming the file and saying what was expected, and an accepted config that round-trips
// through config.json byte for byte and builds its world and scheduler. A violation aborts, so libFuzzer
// reports and saves the input.
//
// Built with clang's -fsanitize=fuzzer by tests/fuzz/run.sh (CI runs it for a bounded time on the seed corpus
// tests/fuzz/corpus/config/); the ordinary test suite replays the corpus through replay_main.cpp.
#include "support/config_oracle.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string label = "fuzz.json";
  const embevo_test::ConfigOutcome outcome = embevo_test::read_config_text(text, label);
  std::string problem = outcome.unexpected;
  if (problem.empty()) {
    problem = outcome.accepted ? embevo_test::check_accepted(outcome.config, true)
                               : embevo_test::check_rejection(outcome.message, label, {}, outcome.detail);
  }
  if (!problem.empty()) {
    std::fprintf(stderr, "config oracle violated: %s\nmessage: %s\n", problem.c_str(), outcome.message.c_str());
    std::abort();
  }
  return 0;
}
