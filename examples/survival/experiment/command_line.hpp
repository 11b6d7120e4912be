// The survival programs' command line, on CLI11 (Debian's libcli11-dev): typed, range-checked options and a
// generated --help. What every program shares:
//   --config FILE   a JSON config applied over the paper's settings (docs/CONFIG.md);
//   model flags     --generations, --runs, --threads, --seed, --agents, --save-every: each sets one config key,
//                   with that key's range, and overrides the file only when it is given;
//   --out DIR       the output folder, which must be empty or new; --force empties it first (the scale-out work
//                   will add --resume and --merge as alternatives to --force: ExistingOutput);
//   --quiet         no progress output.
// Values are parsed strictly (decimal digits only: no sign, no spaces, no hex), a value that looks like an option
// ("--out --quiet") is refused rather than taken as a name, and every error is one line naming the flag.
// run_program() turns any failure into "PROGRAM: error: MESSAGE" and exit code 2 (nothing written) or 1 (the
// outputs had been begun).
#pragma once

#include "survival/config/config_binder.hpp"
#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/config/validation.hpp"
#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace survival {

// A flag that sets one config key, with the key's range (docs/CONFIG.md).
struct ModelFlag {
  const char* flag;
  const char* key;
  const char* value_name;
  const char* help;
};

inline const std::vector<ModelFlag>& model_flags() {
  static const std::vector<ModelFlag> flags = {
      {"--generations", "evolution.generations", "N", "generations per run"},
      {"--runs", "run.runs", "N", "independent runs, seeds derived from --seed"},
      {"--threads", "run.threads", "T", "runs in parallel (no output depends on it)"},
      {"--seed", "run.seed", "S", "master seed"},
      {"--agents", "evolution.agents_per_robot", "N", "virtual agents per robot"},
      {"--save-every", "run.save_every", "K",
       "save the populations every K generations (0: only the figures' and the last)"},
  };
  return flags;
}

namespace detail {

// Every key's documented entry (range text, default), from the one description.
inline const std::vector<KeyEntry>& key_entries() {
  static const std::vector<KeyEntry> entries = [] {
    std::vector<KeyEntry> e;
    SurvivalConfig c;
    auto documenter = ConfigBinder::documenter(e);
    describe(documenter, c);
    return e;
  }();
  return entries;
}

inline const KeyEntry& key_entry(const std::string& key) {
  for (const auto& e : key_entries()) {
    if (e.key == key) return e;
  }
  throw std::logic_error("no config key " + key);
}

// A decimal number written with digits only (no sign, space, '+', hex or exponent) that fits 64 bits.
inline std::optional<std::uint64_t> parse_decimal(const std::string& text) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - digit) / 10) return std::nullopt;
    v = v * 10 + digit;
  }
  return v;
}

// Whether a value looks like an option: "--name" or "-x" (a value was probably forgotten before it).
inline bool looks_like_option(const std::string& text) {
  return text.size() >= 2 && text[0] == '-' && !(text[1] >= '0' && text[1] <= '9') && text[1] != '.';
}

// A flag's value as a message shows it.
inline std::string shown_value(const std::string& text) {
  if (looks_like_option(text)) return "the option \"" + printable(text, 40) + "\" (its value is missing)";
  return "\"" + printable(text, 40) + "\"";
}

// {"a": {"b": value}} for the key "a.b".
inline nlohmann::json key_patch(const std::string& key, nlohmann::json value) {
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) return nlohmann::json{{key, std::move(value)}};
  return nlohmann::json{{key.substr(0, dot), key_patch(key.substr(dot + 1), std::move(value))}};
}

// Applies a model flag's (valid) number to `config` through the key's description; throws ConfigError.
inline void apply_key(SurvivalConfig& config, const std::string& key, std::uint64_t value) {
  const nlohmann::json patch = key_patch(key, value);
  auto reader = ConfigBinder::reader(patch);
  describe(reader, config);
}

}  // namespace detail

class CommandLine {
 public:
  CommandLine(std::string program, const std::string& description)
      : app_(description, program), program_(std::move(program)) {
    app_.footer("Configuration keys, their ranges and these flags: docs/CONFIG.md. Outputs: docs/OUTPUTS.md.");
    app_.get_formatter()->column_width(30);
  }
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  [[nodiscard]] CLI::App& app() noexcept { return app_; }
  [[nodiscard]] const std::string& program() const noexcept { return program_; }

  // --config FILE.
  void add_config(const std::string& help = "JSON config applied over the paper's settings (docs/CONFIG.md)") {
    add_text("--config", config_file_, "FILE", help, "a file name");
  }
  // --out DIR (default `default_out`) and --force.
  void add_out(const std::string& default_out = "out") {
    out_ = default_out;
    add_text("--out", out_, "DIR", "output folder, new or empty (default " + default_out + ")", "a folder name");
    app_.add_flag("--force", force_, "empty the output folder first (only a folder of embevo outputs)");
  }
  void add_quiet(const std::string& help = "no progress output") { app_.add_flag("--quiet", quiet_, help); }

  // One of model_flags(), by name.
  void add_model_flag(const std::string& flag) {
    for (const auto& f : model_flags()) {
      if (flag != f.flag) continue;
      const std::string key = f.key;
      const KeyEntry& entry = detail::key_entry(key);
      std::string& text = model_text_[flag];
      app_.add_option(flag, text, std::string(f.help) + " (sets " + key + ", " + entry.expected + "; default " +
                                      entry.default_json + ")")
          ->type_name(f.value_name)
          ->check(CLI::Validator(
              [key, &entry](std::string& value) -> std::string {
                const auto v = detail::parse_decimal(value);
                if (!v) return "expected " + entry.expected + ", got " + detail::shown_value(value);
                SurvivalConfig probe;
                try {
                  detail::apply_key(probe, key, *v);
                } catch (const ConfigError& e) {
                  return e.detail();
                }
                return "";
              },
              "", ""));
      return;
    }
    throw std::logic_error("no model flag " + flag);
  }
  void add_model_flags(const std::vector<std::string>& flags) {
    for (const auto& f : flags) add_model_flag(f);
  }

  // A program's own integer flag in [lo, hi] (0 <= lo <= hi, both representable in Int). The help shows
  // `default_text`, or the target's value when it is empty.
  template <class Int>
  void add_integer(const std::string& flag, Int& target, long long lo, long long hi, const std::string& value_name,
                   const std::string& help, const std::string& default_text = "") {
    std::string& text = own_text_[flag];
    const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const std::string shown_default = default_text.empty() ? std::to_string(target) : default_text;
    app_.add_option(flag, text, help + " (" + expected + "; default " + shown_default + ")")
        ->type_name(value_name)
        ->check(CLI::Validator(
            [expected, lo, hi, &target](std::string& value) -> std::string {
              const auto v = detail::parse_decimal(value);
              if (!v || *v < static_cast<std::uint64_t>(lo) || *v > static_cast<std::uint64_t>(hi)) {
                return "expected " + expected + ", got " + detail::shown_value(value);
              }
              target = static_cast<Int>(*v);
              return "";
            },
            "", ""));
  }

  // A program's own non-empty text value (`kind`: "a file name", for the message).
  void add_text(const std::string& flag, std::string& target, const std::string& value_name, const std::string& help,
                const std::string& kind) {
    app_.add_option(flag, target, help)->type_name(value_name)->check(text_check(kind));
  }

  // A program's own list of 1 to `most` non-empty text values (--merge A B C).
  void add_texts(const std::string& flag, std::vector<std::string>& target, const std::string& value_name,
                 const std::string& help, const std::string& kind, int most) {
    app_.add_option(flag, target, help)->type_name(value_name)->expected(1, most)->check(text_check(kind));
    lists_.push_back(flag);
  }

  // A choice among `options`.
  void add_choice(const std::string& flag, std::string& target, const std::vector<std::string>& options,
                  const std::string& value_name, const std::string& help) {
    std::string expected = "one of";
    for (std::size_t i = 0; i < options.size(); ++i) expected += (i ? ", " : " ") + options[i];
    app_.add_option(flag, target, help + " (" + expected + ")")
        ->type_name(value_name)
        ->check(CLI::Validator(
            [expected, options](std::string& value) -> std::string {
              for (const auto& o : options) {
                if (value == o) return "";
              }
              return "expected " + expected + ", got " + detail::shown_value(value);
            },
            "", ""));
  }

  // A required positional argument.
  void add_positional(const std::string& name, std::string& target, const std::string& help, const std::string& kind) {
    app_.add_option(name, target, help)->required()->check(text_check(kind));
  }

  // Parses argv. Returns false when --help was asked for (printed on stdout). Throws InputError, one line naming
  // the flag, for anything malformed.
  bool parse(int argc, const char* const* argv) {
    try {
      app_.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::fputs(app_.help().c_str(), stdout);
      return false;
    } catch (const CLI::CallForAllHelp&) {
      std::fputs(app_.help().c_str(), stdout);
      return false;
    } catch (const CLI::ParseError& e) {
      throw InputError(printable(reworded(e), 400, false));
    }
    // A list option takes its values at once ("--merge A B"): given again, it would silently add to them.
    for (const auto& flag : lists_) {
      int times = 0;
      for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--") break;
        times += arg == flag || arg.rfind(flag + "=", 0) == 0 ? 1 : 0;
      }
      if (times > 1) {
        throw InputError(flag + ": expected once (with all its values), given " + std::to_string(times) + " times");
      }
    }
    return true;
  }

  // Whether `flag` was on the command line; false for a flag this program does not have (CLI11's count() would
  // throw OptionNotFound: bounds has no --generations, yet check() asks about every model flag).
  [[nodiscard]] bool given(const std::string& flag) const {
    const CLI::Option* option = app_.get_option_no_throw(flag);
    return option != nullptr && option->count() > 0;
  }

  // The options given whose names start with `prefix`, each once, in the order of the command line.
  [[nodiscard]] std::vector<std::string> given_in_order(const std::string& prefix) const {
    std::vector<std::string> names;
    for (const CLI::Option* opt : app_.parse_order()) {
      const std::string& name = opt->get_name();
      if (name.rfind(prefix, 0) != 0) continue;
      bool seen = false;
      for (const auto& n : names) seen = seen || n == name;
      if (!seen) names.push_back(name);
    }
    return names;
  }

  // The configuration: `base`, then --config, then the model flags that were given; validated whole. Throws
  // ConfigError naming the file and the key (and the flag when one set that key).
  [[nodiscard]] SurvivalConfig resolve(SurvivalConfig base = {}) const {
    if (!config_file_.empty()) merge_config_file(base, config_file_);
    apply_model_flags(base);
    check(base);
    return base;
  }

  // validate() with the messages of resolve().
  void check(const SurvivalConfig& config) const {
    try {
      validate(config);
    } catch (const ConfigError& e) {
      for (const auto& f : model_flags()) {
        if (e.key() == f.key && given(f.flag)) throw ConfigError(e.key(), e.detail() + " (set by " + f.flag + ")");
      }
      throw e.in_file(config_file_);
    }
  }

  // The model flags given, applied over `config`.
  void apply_model_flags(SurvivalConfig& config) const {
    for (const auto& f : model_flags()) {
      const auto it = model_text_.find(f.flag);
      if (it == model_text_.end() || !given(f.flag)) continue;
      const auto v = detail::parse_decimal(it->second);
      if (!v) throw ConfigError(f.flag, "expected " + detail::key_entry(f.key).expected);
      try {
        detail::apply_key(config, f.key, *v);
      } catch (const ConfigError& e) {
        throw ConfigError(f.flag, e.detail());
      }
    }
  }

  [[nodiscard]] const std::string& config_file() const noexcept { return config_file_; }
  [[nodiscard]] std::filesystem::path out() const { return out_; }
  [[nodiscard]] ExistingOutput existing_output() const noexcept {
    return force_ ? ExistingOutput::replace : ExistingOutput::refuse;
  }
  [[nodiscard]] bool quiet() const noexcept { return quiet_; }
  [[nodiscard]] std::string help() const { return app_.help(); }

 private:
  // CLI11's structural errors in the form of the others: "FLAG: expected ..., got ...".
  static std::string reworded(const CLI::ParseError& e) {
    const std::string m = e.what();
    const auto starts = [&](const std::string& prefix) { return m.rfind(prefix, 0) == 0; };
    const auto ends = [&](const std::string& suffix) {
      return m.size() >= suffix.size() && m.compare(m.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (dynamic_cast<const CLI::ConversionError*>(&e) != nullptr && starts("Could not convert: ")) {
      const std::string rest = m.substr(19);
      const std::size_t eq = rest.find(" = ");
      if (eq != std::string::npos) {
        return rest.substr(0, eq) + ": expected no value (it is a flag), got \"" + rest.substr(eq + 3) + "\"";
      }
    }
    if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && ends(" is required")) {
      return m.substr(0, m.size() - 12) + ": expected a value, got none (it is required)";
    }
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
      const std::size_t colon = m.find(": ");
      if (colon != std::string::npos) {
        const std::string flag = m.substr(0, colon);
        const std::string rest = m.substr(colon + 2);
        if (rest.rfind("1 required ", 0) == 0 && rest.size() > 19 &&
            rest.compare(rest.size() - 8, 8, " missing") == 0) {
          return flag + ": expected a value (" + rest.substr(11, rest.size() - 19) + "), got none";
        }
        if (rest.rfind("At Most 1 required but received ", 0) == 0) {
          return flag + ": expected once, given " + rest.substr(32) + " times";
        }
      }
    }
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      const std::size_t colon = m.find(": ");
      if (colon != std::string::npos) {
        return "unexpected argument " + m.substr(colon + 2) + ": expected only the options of --help";
      }
    }
    return m;
  }

  static CLI::Validator text_check(const std::string& kind) {
    return CLI::Validator(
        [kind](std::string& value) -> std::string {
          if (value.empty()) return "expected " + kind + ", got an empty string";
          if (detail::looks_like_option(value)) {
            return "expected " + kind + ", got " + detail::shown_value(value) + "; write ./" + printable(value, 40) +
                   " for a name that starts with '-'";
          }
          return "";
        },
        "", "");
  }

  CLI::App app_;
  std::string program_;
  std::string config_file_;
  std::string out_;
  bool force_ = false;
  bool quiet_ = false;
  std::map<std::string, std::string> model_text_;  // node-based: CLI11 keeps references to the values
  std::map<std::string, std::string> own_text_;
  std::vector<std::string> lists_;  // the add_texts options
};

// What run_program() tells its body: set `started` once the outputs are begun (exit code 1 instead of 2).
struct ProgramState {
  bool started = false;
};

// The programs' main: runs body(state) and returns its exit code; any exception ends the program with one line
// on stderr, "PROGRAM: error: MESSAGE", and exit code 2 when nothing had been written (bad input: a flag, a
// file, a key, the output folder), 1 when the outputs had been begun.
template <class Body>
int run_program(const char* program, Body&& body) noexcept {
  ProgramState state;
  try {
    return body(state);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", program);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, printable(e.what(), 2000, false).c_str());
  } catch (...) {
    std::fprintf(stderr, "%s: error: unknown failure\n", program);
  }
  return state.started ? 1 : 2;
}

}  // namespace survival
