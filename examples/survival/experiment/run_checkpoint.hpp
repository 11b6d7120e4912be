// A run's checkpoint file (docs/checkpoints.md): CHECKPOINTS/SEL_runRRR.ckpt in the job's folder holds the
// state of an unfinished run after some generation (RunCheckpoints, evolution_run.hpp), so that --resume goes on
// from there instead of from the run's start. Layout:
//
//   embevo-checkpoint\n
//   {"format":1,"model":"<fingerprint>","config":"<hash>","selection":"embodied","run":3,"generation":20,
//    "state_bytes":N}\n
//   <N bytes: the run's state>
//   <16 hex digits: FNV-1a 64 of everything before>\n
//
// The header says what the state belongs to: another format version, another build's model fingerprint, or
// another run's configuration (its config.json with its selection, and the run index) is refused with one
// line; so is a file cut short or damaged (the checksum). Written atomically and durably (write_file_atomically),
// so a kill while one is written leaves the previous one.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/experiment/model_fingerprint.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"
#include "survival/output/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace survival {

inline constexpr int kCheckpointFormat = 1;
inline constexpr std::string_view kCheckpointMagic = "embevo-checkpoint\n";
inline constexpr std::size_t kMaxCheckpointBytes = std::size_t{1} << 31;  // 2 GiB: far above a paper run's ~2 MB

// Where a job keeps its runs' checkpoints, inside its folder (removed when the job ends).
inline constexpr const char* kCheckpointFolder = "checkpoints";

// What a checkpoint belongs to.
struct CheckpointIdentity {
  std::string model;   // model_fingerprint() of the build
  std::string config;  // checkpoint_config_hash(): the run's configuration
  std::string selection;
  int run = 0;
};

// 16 hex digits of FNV-1a 64 over the run's configuration as config.json writes it (with its own selection;
// run.threads, which changes no result, at its default) and its run index.
[[nodiscard]] inline std::string checkpoint_config_hash(const RunJob& job) {
  SurvivalConfig c = job.config;
  c.run.threads = RunConfig{}.threads;
  const std::string text = config_json(c) + "run " + std::to_string(job.run) + "\n";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return hex;
}

[[nodiscard]] inline CheckpointIdentity checkpoint_identity(const RunJob& job, const std::string& model) {
  const std::string selection(embevo::selection_scheme_name(job.config.evolution.selection));
  return {model, checkpoint_config_hash(job), selection, job.run};
}

// OUT/FOLDER/checkpoints/SEL_runRRR.ckpt of a job's run.
[[nodiscard]] inline std::filesystem::path checkpoint_file(const std::filesystem::path& job_folder, const RunJob& job) {
  const std::string selection(embevo::selection_scheme_name(job.config.evolution.selection));
  return job_folder / kCheckpointFolder / (run_file_stem(selection, job.run) + ".ckpt");
}

namespace detail {

inline std::string checksum_hex(std::string_view bytes) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
  return hex;
}

}  // namespace detail

// The file's bytes for `state`, saved after `generation`.
[[nodiscard]] inline std::string checkpoint_bytes(const CheckpointIdentity& id, int generation,
                                                 std::string_view state) {
  nlohmann::ordered_json header;
  header["format"] = kCheckpointFormat;
  header["model"] = id.model;
  header["config"] = id.config;
  header["selection"] = id.selection;
  header["run"] = id.run;
  header["generation"] = generation;
  header["state_bytes"] = state.size();
  std::string bytes(kCheckpointMagic);
  bytes += header.dump() + "\n";
  bytes.append(state);
  bytes += detail::checksum_hex(bytes) + "\n";
  return bytes;
}

// Writes the checkpoint atomically, creating the folder.
inline void write_checkpoint(const std::filesystem::path& file, const CheckpointIdentity& id, int generation,
                             std::string_view state) {
  std::error_code error;
  if (std::filesystem::create_directories(file.parent_path(), error)) sync_folder(file.parent_path().parent_path());
  if (error) {
    throw OutputError(printable(file.parent_path().string(), 300) + ": cannot create the folder (" +
                      error.message() + ")");
  }
  write_file_atomically(file, checkpoint_bytes(id, generation, state));
}

// A checkpoint read back: the generation it was saved after and the run's state.
struct Checkpoint {
  int generation = 0;
  std::string state;
};

// The checkpoint in `bytes` (read from `shown`) if it belongs to `expected`. Throws InputError naming the file and
// what was expected otherwise.
[[nodiscard]] inline Checkpoint parse_checkpoint(const std::string& bytes, const CheckpointIdentity& expected,
                                                 const std::string& shown) {
  const auto bad = [&](const std::string& what) -> Checkpoint {
    throw InputError(shown + ": expected " + what + " (delete the file to run this run again from its start)");
  };
  if (bytes.compare(0, kCheckpointMagic.size(), kCheckpointMagic) != 0) return bad("a checkpoint file of survival");
  const std::size_t line_end = bytes.find('\n', kCheckpointMagic.size());
  if (line_end == std::string::npos) return bad("a checkpoint's header line");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.substr(kCheckpointMagic.size(), line_end - kCheckpointMagic.size()));
  } catch (const nlohmann::json::exception&) {
    return bad("a checkpoint's header line in JSON");
  }
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!header.is_object() || !header.contains(key)) {
      (void)bad(std::string("the header key \"") + key + "\"");
    }
    return header.at(key);
  };
  try {
    const int format = field("format").get<int>();
    if (format != kCheckpointFormat) {
      return bad("checkpoint format " + std::to_string(kCheckpointFormat) + ", got format " + std::to_string(format));
    }
    const auto model = field("model").get<std::string>();
    if (model != expected.model) {
      return bad("a checkpoint of this build's model (fingerprint " + expected.model + "), got one of " +
                 printable(model, 40));
    }
    const auto config = field("config").get<std::string>();
    const auto selection = field("selection").get<std::string>();
    const int run = field("run").get<int>();
    if (config != expected.config || selection != expected.selection || run != expected.run) {
      return bad("a checkpoint of " + expected.selection + " run " + std::to_string(expected.run) +
                 " of this job's configuration (hash " + expected.config + "), got one of " + printable(selection, 40) +
                 " run " + std::to_string(run) + " (hash " + printable(config, 40) + ")");
    }
    const int generation = field("generation").get<int>();
    const auto size = field("state_bytes").get<std::uint64_t>();
    const std::size_t begin = line_end + 1;
    if (size > bytes.size() || bytes.size() - begin < size || bytes.size() - begin - size != 17) {
      return bad("a whole checkpoint (" + std::to_string(size) + " state bytes and the checksum line), but it is " +
                 std::to_string(bytes.size()) + " bytes long");
    }
    const std::size_t end = begin + static_cast<std::size_t>(size);
    if (bytes.compare(end, 17, detail::checksum_hex(std::string_view(bytes).substr(0, end)) + "\n") != 0) {
      return bad("a checkpoint whose checksum matches its bytes (the file is damaged)");
    }
    return {generation, bytes.substr(begin, static_cast<std::size_t>(size))};
  } catch (const nlohmann::json::exception&) {
    return bad("the header's values of a checkpoint (format, model, config, selection, run, generation, state_bytes)");
  }
}

[[nodiscard]] inline Checkpoint read_checkpoint(const std::filesystem::path& file, const CheckpointIdentity& expected) {
  const std::string shown = printable(file.string(), 300);
  return parse_checkpoint(read_input_file(file, "checkpoint file", kMaxCheckpointBytes), expected, shown);
}

}  // namespace survival
