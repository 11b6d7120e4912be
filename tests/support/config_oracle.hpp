// What must hold whenever any input is read as a survival config file — the oracle of the malformed-config
// generator (tests/survival/config/config_file.cpp) and of the fuzzer (tests/fuzz/config_fuzzer.cpp):
//   - a rejection is exactly one line of valid UTF-8, starts with the file's name, says what was expected, names
//     the key when one is at fault, and never a C++ name (a struct field, an exception type, "stod");
//   - an accepted config passes validate(), and its config.json, read back, gives the same config.json byte for
//     byte (a written config reproduces the job); a small one also builds its world and scheduler and runs.
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/config/validation.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/input/text.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/embodied_evolution.hpp>

#include <exception>
#include <string>
#include <vector>

namespace embevo_test {

struct ConfigOutcome {
  bool accepted = false;
  std::string message;  // the rejection's message
  std::string detail;   // its part after the file and the key (the key is the input's own text)
  survival::SurvivalConfig config;
  std::string unexpected;  // an exception of a type the reader must never throw
};

// Reads `text` as the config file `label` over the paper's settings and validates it whole.
inline ConfigOutcome read_config_text(const std::string& text, const std::string& label) {
  ConfigOutcome o;
  try {
    survival::merge_config_text(o.config, text, label);
    try {
      survival::validate(o.config);
    } catch (const survival::ConfigError& e) {
      throw e.in_file(label);
    }
    o.accepted = true;
  } catch (const survival::ConfigError& e) {
    o.message = e.what();
    o.detail = e.detail();
  } catch (const survival::InputError& e) {
    o.message = e.what();
    o.detail = e.what();
  } catch (const std::exception& e) {
    o.unexpected = std::string("unexpected exception: ") + e.what();
  }
  return o;
}

// `text` without its quoted parts ("...", with \" inside): what the reader wrote itself, not what it quotes.
inline std::string unquoted(const std::string& text) {
  std::string out;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (quoted && text[i] == '\\') {
      ++i;
    } else if (text[i] == '"') {
      quoted = !quoted;
    } else if (!quoted) {
      out += text[i];
    }
  }
  return out;
}

// "" when `message` is a proper rejection of the file `label`, blaming `key` (any of `keys`, when not empty);
// otherwise what is wrong with it. `detail`: the message's own words (after the file and the key), which must
// name no C++ thing; "" to check the whole message.
inline std::string check_rejection(const std::string& message, const std::string& label,
                                   const std::vector<std::string>& keys = {}, const std::string& detail = "") {
  if (message.empty()) return "empty message";
  if (message.find('\n') != std::string::npos || message.find('\r') != std::string::npos) return "more than one line";
  if (message.size() > 1200) return "a message of " + std::to_string(message.size()) + " characters";
  if (survival::printable(message, 100000, false) != message) return "control characters or invalid UTF-8";
  const std::string head = survival::printable(label, 300) + ": ";
  if (message.rfind(head, 0) != 0) return "does not start with the file's name";
  if (message.find("expected") == std::string::npos) return "does not say what was expected";
  const std::string own = unquoted(detail.empty() ? message : detail);
  for (const char* cpp : {"Config.", "Config::", "GenotypeLayout", "stod", "basic_", "std::", "invalid_argument",
                          "json.exception", "[json", "out_of_range", "what()", "RbfPotential", "TileCoder", "embevo::",
                          "survival::", "Segment", "BatteryField", "random_free_pose"}) {
    if (own.find(cpp) != std::string::npos) return std::string("names a C++ thing: ") + cpp;
  }
  if (!keys.empty()) {
    bool named = false;
    for (const auto& k : keys) named = named || message.find(k) != std::string::npos;
    if (!named) return "does not name the key " + keys.front();
  }
  return "";
}

// "" when an accepted config is usable: it round-trips byte for byte through config.json, and (when `run` and it
// is small) builds its world and scheduler and runs a few steps.
inline std::string check_accepted(const survival::SurvivalConfig& c, bool run) {
  try {
    survival::validate(c);
    const std::string text = survival::config_json(c);
    survival::SurvivalConfig back;
    survival::merge_config_text(back, text, "config.json");
    survival::validate(back);
    if (survival::config_json(back) != text) return "config.json does not reproduce itself";
    if (!run) return "";
    const bool small = c.robots * c.evolution.num_virtual_agents <= 64 && c.learning.angle_tiles <= 40 &&
                       c.learning.distance_tiles <= 40;
    if (!small) return "";
    survival::check_runnable(c);
    const auto layout = survival::paper_genotype_layout(c.genotype);
    survival::SurvivalWorld world(c, layout, 11);
    embevo::EmbodiedEvolution<survival::SurvivalWorld> evolution(world, layout, c.evolution, 12);
    for (int t = 0; t < 25; ++t) evolution.run_step();
  } catch (const std::exception& e) {
    return std::string("accepted, then failed: ") + e.what();
  }
  return "";
}

}  // namespace embevo_test
