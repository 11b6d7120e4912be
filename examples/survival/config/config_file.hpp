// A configuration file (--config FILE, a run's config.json): read whole (input/read_file.hpp), parsed with the
// checks of input/json_document.hpp, and applied over a SurvivalConfig through its one description, every
// error one line "FILE: KEY: expected ..., got ...".
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/config/validation.hpp"
#include "survival/input/json_document.hpp"
#include "survival/input/read_file.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace survival {

// The largest config file read (a config.json is about 3 KB).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;

// Applies the JSON config `text` over `config` (keys not given keep their values); `label` names it in the
// messages (the file's name). The key ranges are checked here, the rules between keys by validate(). Throws
// ConfigError. This is also the fuzzer's entry point (tests/fuzz).
inline void merge_config_text(SurvivalConfig& config, const std::string& text, const std::string& label) {
  nlohmann::json j;
  JsonDocumentError error;
  if (!parse_json_document(text, j, error)) throw ConfigError(error.key, error.detail, label);
  if (!j.is_object()) {
    throw ConfigError("", "expected a JSON object at the top level, got " + describe_json_value(j), label);
  }
  try {
    auto reader = ConfigBinder::reader(j);
    describe(reader, config);
  } catch (const ConfigError& e) {
    throw e.in_file(label);
  }
}

// Reads the config file `file` and applies it over `config`. Throws InputError (ConfigError for the content)
// whose message starts with the file's name.
inline void merge_config_file(SurvivalConfig& config, const std::string& file) {
  merge_config_text(config, read_input_file(file, "config file", kMaxConfigFileBytes), file);
}

// The paper's configuration with `file` applied, validated whole (the rules name the file too).
inline SurvivalConfig load_config_file(const std::string& file) {
  SurvivalConfig config;
  merge_config_file(config, file);
  try {
    validate(config);
  } catch (const ConfigError& e) {
    throw e.in_file(file);
  }
  return config;
}

}  // namespace survival
