// The programs' shared command line: --config FILE merged over the paper preset, then the common knobs.
// Every error is one line naming the flag, key or file, and what was expected (ConfigError).
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/output/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace survival {

struct CommonOptions {
  std::string config_file;
  std::string out = "out";
  bool quiet = false;
  std::vector<std::string> selections{"embodied"};
};

// Reads a JSON config file and applies it over `config` (keys not given keep their values).
inline void merge_config_file(SurvivalConfig& config, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(file + ": malformed JSON (" + std::string(e.what()) + ")");
  } catch (const OutputError& e) {
    throw ConfigError(e.what());
  }
  if (!j.is_object()) throw ConfigError(file + ": expected a JSON object at the top level");
  try {
    auto reader = ConfigBinder::reader(j);
    describe(reader, config);
  } catch (const ConfigError& e) {
    throw ConfigError(file + ": " + e.what());
  }
}

// The integer value `text` of command-line flag `flag`, for the programs' own flags too. Throws ConfigError
// (one line naming the flag and the range) unless it is a whole decimal integer in [lo, hi].
inline long long parse_integer(std::string_view flag, const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    throw ConfigError(std::string(flag) + ": expected an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got \"" + text + "\"");
  }
  return v;
}

namespace detail {

inline std::uint64_t parse_seed(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0) {
    throw ConfigError("--seed: expected a non-negative integer, got \"" + text + "\"");
  }
  return v;
}

}  // namespace detail

// Parses argv. Flags that change the model go into `config` after the config file; `extra` handles a
// program's own flags (returns true when it consumed the flag and its value).
template <class Extra>
CommonOptions parse_command_line(int argc, char** argv, SurvivalConfig& config, const std::string& usage,
                                 Extra&& extra) {
  CommonOptions options;
  std::vector<std::pair<std::string, std::string>> knobs;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw ConfigError(flag + ": expected a value");
      return argv[++i];
    };
    if (flag == "--help" || flag == "-h") {
      std::fputs(usage.c_str(), stdout);
      std::exit(0);
    } else if (flag == "--config") {
      options.config_file = value();
    } else if (flag == "--out") {
      options.out = value();
    } else if (flag == "--quiet") {
      options.quiet = true;
    } else if (flag == "--generations" || flag == "--runs" || flag == "--threads" || flag == "--seed" ||
               flag == "--save-every" || flag == "--agents") {
      knobs.emplace_back(flag, value());
    } else if (flag == "--selection") {
      const std::string s = value();
      if (s == "embodied" || s == "centralized") {
        options.selections = {s};
      } else if (s == "both") {
        options.selections = {"embodied", "centralized"};
      } else {
        throw ConfigError("--selection: expected embodied, centralized or both, got \"" + s + "\"");
      }
    } else if (!extra(flag, value)) {
      throw ConfigError("unknown option \"" + flag + "\" (see --help)");
    }
  }
  if (!options.config_file.empty()) merge_config_file(config, options.config_file);
  for (const auto& [flag, text] : knobs) {
    if (flag == "--generations") config.evolution.generations = static_cast<int>(parse_integer(flag, text, 1, 100000000));
    if (flag == "--runs") config.run.runs = static_cast<int>(parse_integer(flag, text, 1, 1000000));
    if (flag == "--threads") config.run.threads = static_cast<int>(parse_integer(flag, text, 1, 1024));
    if (flag == "--save-every") config.run.save_every = static_cast<int>(parse_integer(flag, text, 0, 100000000));
    if (flag == "--agents") config.evolution.num_virtual_agents = static_cast<int>(parse_integer(flag, text, 1, 100000));
    if (flag == "--seed") config.run.seed = detail::parse_seed(text);
  }
  return options;
}

}  // namespace survival
