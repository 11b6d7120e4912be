// A run's checkpoint file (examples/survival/experiment/run_checkpoint.hpp): the layout read back by hand, the
// round trip through a file, and one refusal naming the file for each way a checkpoint may not fit the run.
#include "survival/experiment/run_checkpoint.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/model_fingerprint.hpp"
#include "survival/experiment/parallel_runs.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <unistd.h>

using namespace survival;

namespace {

RunJob job_of(int run, int seed = 5) {
  SurvivalConfig c;
  c.run.seed = static_cast<std::uint64_t>(seed);
  c.evolution.generations = 10;
  return RunJob{c, run, nullptr, ""};
}

const CheckpointIdentity& identity() {
  static const CheckpointIdentity id = checkpoint_identity(job_of(2), "0123456789abcdef");
  return id;
}

}  // namespace

TEST_CASE("checkpoint_bytes: the magic line, a JSON header, the state, and FNV-1a 64 of what precedes") {
  const std::string state("\x00\x01state\n", 8);
  const std::string bytes = checkpoint_bytes(identity(), 7, state);
  REQUIRE(bytes.rfind("embevo-checkpoint\n", 0) == 0);
  const std::size_t header_end = bytes.find('\n', 18);
  const auto header = nlohmann::json::parse(bytes.substr(18, header_end - 18));
  CHECK(header.at("format") == 1);
  CHECK(header.at("model") == "0123456789abcdef");
  CHECK(header.at("config") == identity().config);
  CHECK(header.at("selection") == "embodied");
  CHECK(header.at("run") == 2);
  CHECK(header.at("generation") == 7);
  CHECK(header.at("state_bytes") == 8);
  CHECK(bytes.substr(header_end + 1, 8) == state);
  const std::string tail = bytes.substr(header_end + 9);
  REQUIRE(tail.size() == 17);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a64(std::string_view(bytes).substr(0, header_end + 9))));
  CHECK(tail == std::string(hex) + "\n");
  const Checkpoint back = parse_checkpoint(bytes, identity(), "c.ckpt");
  CHECK(back.generation == 7);
  CHECK(back.state == state);
}

TEST_CASE("checkpoint_config_hash: the run's configuration and index, not its thread count") {
  CHECK(checkpoint_config_hash(job_of(2)) == identity().config);
  CHECK(checkpoint_config_hash(job_of(3)) != identity().config);
  CHECK(checkpoint_config_hash(job_of(2, 6)) != identity().config);
  RunJob threads = job_of(2);
  threads.config.run.threads = 7;
  CHECK(checkpoint_config_hash(threads) == identity().config);
  RunJob centralized = job_of(2);
  centralized.config.evolution.selection = embevo::SelectionScheme::centralized;
  CHECK(checkpoint_config_hash(centralized) != identity().config);
}

TEST_CASE("parse_checkpoint: another format, build, configuration or run, a cut or damaged file, no checkpoint") {
  const std::string good = checkpoint_bytes(identity(), 4, "abc");
  const auto refused = [](const std::string& bytes, const CheckpointIdentity& expected) {
    try {
      (void)parse_checkpoint(bytes, expected, "D/checkpoints/embodied_run002.ckpt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CheckpointIdentity other_build = identity();
  other_build.model = "fedcba9876543210";
  CHECK_THAT(refused(good, other_build),
             Catch::StartsWith("D/checkpoints/embodied_run002.ckpt: expected a checkpoint of this build's model "
                               "(fingerprint fedcba9876543210), got one of 0123456789abcdef"));
  CheckpointIdentity other_config = identity();
  other_config.config = checkpoint_config_hash(job_of(2, 6));
  CHECK_THAT(refused(good, other_config), Catch::Contains("expected a checkpoint of embodied run 2 of this job's "
                                                          "configuration (hash " + other_config.config + ")"));
  CheckpointIdentity other_run = identity();
  other_run.run = 3;
  CHECK_THAT(refused(good, other_run), Catch::Contains("got one of embodied run 2"));
  std::string format2 = good;
  format2.replace(format2.find("\"format\":1"), 10, "\"format\":2");
  CHECK_THAT(refused(format2, identity()), Catch::Contains("expected checkpoint format 1, got format 2"));
  CHECK_THAT(refused(good.substr(0, good.size() - 3), identity()), Catch::Contains("expected a whole checkpoint"));
  std::string damaged = good;
  damaged[damaged.size() - 19] ^= 1;  // a byte of the state
  CHECK_THAT(refused(damaged, identity()), Catch::Contains("checksum matches its bytes (the file is damaged)"));
  CHECK_THAT(refused("{}", identity()), Catch::Contains("expected a checkpoint file of survival"));
  CHECK_THAT(refused("embevo-checkpoint\n{\"format\":1}\n", identity()), Catch::Contains("the header key \"model\""));
  CHECK_THAT(refused(good, identity()), Catch::Equals("accepted"));
  // Every refusal is one line, and says how to go on.
  CHECK(refused(damaged, identity()).find('\n') == std::string::npos);
  CHECK_THAT(refused(damaged, identity()), Catch::EndsWith("(delete the file to run this run again from its start)"));
}

TEST_CASE("write_checkpoint / read_checkpoint: through a file in a new checkpoints folder") {
  const auto dir = std::filesystem::temp_directory_path() / ("embevo_ckpt_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const RunJob job = job_of(2);
  const auto file = checkpoint_file(dir, job);
  CHECK(file == dir / "checkpoints" / "embodied_run002.ckpt");
  write_checkpoint(file, identity(), 9, "state bytes");
  const Checkpoint back = read_checkpoint(file, identity());
  CHECK(back.generation == 9);
  CHECK(back.state == "state bytes");
  write_checkpoint(file, identity(), 10, "newer");  // replaced whole
  CHECK(read_checkpoint(file, identity()).state == "newer");
  std::filesystem::remove_all(dir);
}
