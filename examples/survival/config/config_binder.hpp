// One description of a configuration, three directions: read it from JSON (with every key checked), write it
// to JSON, or document it (each key's path, type, range, default, meaning and paper section: docs/CONFIG.md is
// generated from it, so the documentation cannot drift from what the reader accepts). A program describes its
// config once, as calls on a ConfigBinder; reading rejects an unknown or misspelled key, a wrong type or a
// value out of range with the key's full path and what was expected. A rejected value is described, never
// dumped back (a string is cut short and escaped, an array or object is named by its size).
#pragma once

#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace survival {

// A configuration error: one line "[FILE: ][KEY: ]DETAIL", where DETAIL says what was expected and what was
// found. key() is the dotted key ("evolution.initial_energy"; empty when the error is about the whole file).
class ConfigError : public InputError {
 public:
  explicit ConfigError(const std::string& message) : InputError(message), detail_(message) {}
  ConfigError(std::string key, std::string detail, std::string file = "")
      : InputError(compose(file, key, detail)),
        key_(std::move(key)),
        detail_(std::move(detail)),
        file_(std::move(file)) {}

  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  // The same error, said of `file` (kept when the error already names one).
  [[nodiscard]] ConfigError in_file(const std::string& file) const {
    return file_.empty() ? ConfigError(key_, detail_, file) : *this;
  }

 private:
  static std::string compose(const std::string& file, const std::string& key, const std::string& detail) {
    std::string m = file.empty() ? "" : printable(file, 300) + ": ";
    if (!key.empty()) m += key + ": ";
    return m + detail;
  }

  std::string key_;
  std::string detail_;
  std::string file_;
};

// A closed or half-open interval of numbers, as the documentation and the messages print it.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;  // (lo, ...: lo itself excluded
  bool hi_open = false;

  [[nodiscard]] static constexpr Range closed(double lo, double hi) noexcept { return {lo, hi, false, false}; }
  // (lo, hi]: strictly above lo.
  [[nodiscard]] static constexpr Range above(double lo, double hi) noexcept { return {lo, hi, true, false}; }

  [[nodiscard]] bool contains(double x) const noexcept {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  [[nodiscard]] std::string text() const {
    return std::string(lo_open ? "(" : "[") + format_number_brief(lo) + ", " + format_number_brief(hi) +
           (hi_open ? ")" : "]");
  }
};

// A key's one-line meaning and the paper's section it comes from ("ours": a modelling choice, docs/MODEL.md).
struct KeyDoc {
  const char* meaning = "";
  const char* paper = "";
};

// One documented key (ConfigBinder::documenter): what docs/CONFIG.md prints, and the key's type and range for
// tools that generate values (the tests' malformed-config generator).
struct KeyEntry {
  enum class Kind { section, integer, seed, number, angle, numbers, boolean, choice };
  std::string key;           // dotted path
  std::string expected;      // "an integer in [1, 16]"
  std::string default_json;  // the default, as the JSON config writes it
  std::string meaning;
  std::string paper;
  Kind kind = Kind::section;
  Range range{};             // integer, number, angle (degrees), numbers (each element)
  std::size_t length = 0;    // numbers: the array's length
  std::vector<std::string> options;  // choice
  [[nodiscard]] bool section() const noexcept { return kind == Kind::section; }
};

// A rejected JSON value in a message: numbers, booleans and null as they are, a string escaped and cut short,
// an array or object by its size. Never recursive, never long.
inline std::string describe_json_value(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case nlohmann::json::value_t::number_integer: return std::to_string(v.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return std::to_string(v.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return format_number_exact(v.get<double>());
    case nlohmann::json::value_t::string:
      return "the string \"" + printable(v.get_ref<const std::string&>(), 40) + "\"";
    case nlohmann::json::value_t::array: {
      const std::size_t n = v.size();
      return n == 0 ? "an empty array" : "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
    }
    case nlohmann::json::value_t::object: return v.empty() ? "an empty object" : "an object";
    default: return "a value of another kind";
  }
}

// A value rejected where an integer is expected: as describe_json_value, but a float that holds an integer is
// shown as written ("4.0", not "4"), so that "expected an integer in [1, 16], got 4.0" makes sense.
inline std::string describe_json_value_as_integer(const nlohmann::json& v) {
  std::string text = describe_json_value(v);
  if (v.is_number_float() && text.find_first_not_of("-0123456789") == std::string::npos) text += ".0";
  return text;
}

class ConfigBinder {
 public:
  enum class Mode { read, write, document };

  // Reading binds the fields to `source`; writing fills `target`; documenting appends one entry per key.
  static ConfigBinder reader(const nlohmann::json& source) {
    return ConfigBinder(Mode::read, &source, nullptr, nullptr, "");
  }
  static ConfigBinder reader(const nlohmann::json&& source) = delete;  // the binder keeps a pointer to it
  static ConfigBinder writer(nlohmann::json& target) {
    return ConfigBinder(Mode::write, nullptr, &target, nullptr, "");
  }
  static ConfigBinder documenter(std::vector<KeyEntry>& entries) {
    return ConfigBinder(Mode::document, nullptr, nullptr, &entries, "");
  }

  [[nodiscard]] Mode mode() const noexcept { return mode_; }
  [[nodiscard]] bool reading() const noexcept { return mode_ == Mode::read; }

  // A nested object `key`. Missing when reading: the fields keep their values.
  [[nodiscard]] ConfigBinder object(const std::string& key, const char* title = "") {
    claim(key);
    if (mode_ == Mode::write) {
      (*target_)[key] = nlohmann::json::object();
      return ConfigBinder(mode_, nullptr, &(*target_)[key], nullptr, path(key));
    }
    if (mode_ == Mode::document) {
      KeyEntry e;
      e.key = path(key);
      e.expected = "an object";
      e.meaning = title;
      entries_->push_back(std::move(e));
      return ConfigBinder(mode_, nullptr, nullptr, entries_, path(key));
    }
    static const nlohmann::json empty = nlohmann::json::object();
    const nlohmann::json* child = find(key);
    if (child == nullptr) return ConfigBinder(mode_, &empty, nullptr, nullptr, path(key));
    if (!child->is_object()) fail(key, "an object", *child);
    return ConfigBinder(mode_, child, nullptr, nullptr, path(key));
  }

  // A number in `range`. Read values must be finite and not subnormal (below 2.2e-308 in magnitude, not 0).
  // Returns true when the key was read.
  bool number(const std::string& key, double& field, Range range, KeyDoc doc) {
    const std::string expected = "a number in " + range.text();
    if (!begin(key, expected, nlohmann::json(field), doc, shape(KeyEntry::Kind::number, range))) return false;
    const nlohmann::json& v = *find(key);
    if (!v.is_number() || !acceptable(v.get<double>(), range)) fail(key, expected, v);
    field = v.get<double>();
    return true;
  }

  bool integer(const std::string& key, int& field, int lo, int hi, KeyDoc doc) {
    const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!begin(key, expected, nlohmann::json(field), doc, shape(KeyEntry::Kind::integer, Range::closed(lo, hi)))) {
      return false;
    }
    const nlohmann::json& v = *find(key);
    bool ok = false;
    if (v.is_number_unsigned()) {  // JSON's non-negative integers
      const std::uint64_t u = v.get<std::uint64_t>();
      ok = hi >= 0 && u <= static_cast<std::uint64_t>(hi) && (lo <= 0 || u >= static_cast<std::uint64_t>(lo));
    } else if (v.is_number_integer()) {
      ok = v.get<std::int64_t>() >= lo && v.get<std::int64_t>() <= hi;
    }
    if (!ok) throw ConfigError(path(key), "expected " + expected + ", got " + describe_json_value_as_integer(v));
    field = static_cast<int>(v.get<std::int64_t>());
    return true;
  }

  bool unsigned64(const std::string& key, std::uint64_t& field, KeyDoc doc) {
    const std::string expected = "an integer in [0, 18446744073709551615]";
    if (!begin(key, expected, nlohmann::json(field), doc,
               shape(KeyEntry::Kind::seed, Range::closed(0, 1.8446744073709552e19)))) {
      return false;
    }
    const nlohmann::json& v = *find(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      throw ConfigError(path(key), "expected " + expected + ", got " + describe_json_value_as_integer(v));
    }
    field = v.get<std::uint64_t>();
    return true;
  }

  bool boolean(const std::string& key, bool& field, KeyDoc doc) {
    if (!begin(key, "true or false", nlohmann::json(field), doc, shape(KeyEntry::Kind::boolean, {}))) return false;
    const nlohmann::json& v = *find(key);
    if (!v.is_boolean()) fail(key, "true or false", v);
    field = v.get<bool>();
    return true;
  }

  bool choice(const std::string& key, std::string& field, const std::vector<std::string>& options, KeyDoc doc) {
    std::string expected = "one of";
    for (std::size_t i = 0; i < options.size(); ++i) expected += (i ? ", \"" : " \"") + options[i] + "\"";
    KeyEntry s = shape(KeyEntry::Kind::choice, {});
    s.options = options;
    if (!begin(key, expected, nlohmann::json(field), doc, std::move(s))) return false;
    const nlohmann::json& v = *find(key);
    bool ok = v.is_string();
    if (ok) {
      ok = false;
      for (const auto& o : options) ok = ok || (v.get_ref<const std::string&>() == o);
    }
    if (!ok) fail(key, expected, v);
    field = v.get<std::string>();
    return true;
  }

  // An enumeration written as one of its names: `options` pairs each name with its value.
  template <class E>
  bool enumeration(const std::string& key, E& field, std::initializer_list<std::pair<const char*, E>> options,
                   KeyDoc doc) {
    std::string name;
    std::vector<std::string> names;
    for (const auto& [n, value] : options) {
      names.emplace_back(n);
      if (value == field) name = n;
    }
    const bool read = choice(key, name, names, doc);
    for (const auto& [n, value] : options) {
      if (name == n) field = value;
    }
    return read;
  }

  // A fixed-length array of numbers, each in `range`.
  template <std::size_t N>
  bool numbers(const std::string& key, std::array<double, N>& field, Range range, KeyDoc doc) {
    const std::string expected = "an array of " + std::to_string(N) + " numbers in " + range.text();
    KeyEntry s = shape(KeyEntry::Kind::numbers, range);
    s.length = N;
    if (!begin(key, expected, nlohmann::json(field), doc, std::move(s))) return false;
    const nlohmann::json& v = *find(key);
    if (!v.is_array() || v.size() != N) fail(key, expected, v);
    for (std::size_t i = 0; i < N; ++i) {
      const auto& e = v[i];
      if (!e.is_number() || !acceptable(e.get<double>(), range)) {
        fail(key + "[" + std::to_string(i) + "]", "a number in " + range.text(), e);
      }
    }
    for (std::size_t i = 0; i < N; ++i) field[i] = v[i].get<double>();
    return true;
  }

  // An angle kept in radians in the struct and written in degrees (`range` is in degrees). Written as the
  // shortest decimal whose conversion (survival::degrees) gives back the radians exactly (12 significant digits
  // when those do: the paper's 30 degrees is written as 30), so a written config.json reproduces the run bit for
  // bit. A value read must survive the conversion to radians and back to 12 significant digits; a subnormal
  // angle (which would be written back as 0) is refused as every subnormal number is.
  bool angle_degrees(const std::string& key, double& radians, Range range, KeyDoc doc) {
    double deg = exact_degrees(radians);
    const std::size_t documented = entries_ != nullptr ? entries_->size() : 0;
    const bool read = number(key, deg, range, doc);
    if (mode_ == Mode::document && entries_->size() > documented) entries_->back().kind = KeyEntry::Kind::angle;
    if (read) {
      const double r = deg * std::numbers::pi / 180.0;
      const double back = exact_degrees(r);
      if (!(std::fabs(back - deg) <= 1e-12 * std::fabs(deg))) {
        fail(key, "an angle in degrees that survives the conversion to radians and back", nlohmann::json(deg));
      }
      radians = r;
    }
    return read;
  }

  // Reading: every key of this object must have been claimed by a field. Call after describing the object.
  void finish() const {
    if (mode_ != Mode::read) return;
    for (const auto& item : source_->items()) {
      if (claimed_.count(item.key()) != 0) continue;
      std::string known;
      for (const auto& k : claimed_) known += (known.empty() ? "" : ", ") + k;
      const std::string suggestion = closest_key(item.key());
      // An empty key is shown as "" so that the message still names it.
      throw ConfigError(path(item.key().empty() ? std::string("\"\"") : printable(item.key(), 40)),
                        "unknown key, expected one of the keys" + (prefix_.empty() ? "" : " in " + prefix_) + " (" +
                            (suggestion.empty() ? "" : "did you mean \"" + suggestion + "\"? ") + known + ")");
    }
  }

  // A rejection found after reading (an order between two values of this object, say), in the same form.
  [[noreturn]] void reject(const std::string& key, const std::string& expected, const nlohmann::json& got) const {
    fail(key, expected, got);
  }

  // The shortest decimal degrees whose conversion to radians is `radians` exactly (see angle_degrees).
  [[nodiscard]] static double exact_degrees(double radians) {
    const double raw = radians * 180.0 / std::numbers::pi;
    const auto converts = [&](double d) { return d * std::numbers::pi / 180.0 == radians; };
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.12g", raw);
    const double twelve = std::strtod(buffer, nullptr);
    if (converts(twelve) || !std::isfinite(raw)) return twelve;
    // Within a few units in the last place of the naive conversion lies a value that converts back exactly
    // (when `radians` came from degrees at all); take the shortest of them.
    double best = twelve;
    std::size_t best_length = 100;
    double d = raw;
    for (int i = 0; i < 4; ++i) d = std::nextafter(d, -HUGE_VAL);
    for (int i = 0; i < 9; ++i, d = std::nextafter(d, HUGE_VAL)) {
      if (!converts(d)) continue;
      const std::string text = format_number_exact(d);
      if (text.size() < best_length) {
        best = d;
        best_length = text.size();
      }
    }
    return best;
  }

 private:
  ConfigBinder(Mode mode, const nlohmann::json* source, nlohmann::json* target, std::vector<KeyEntry>* entries,
               std::string prefix)
      : mode_(mode), source_(source), target_(target), entries_(entries), prefix_(std::move(prefix)) {}

  static KeyEntry shape(KeyEntry::Kind kind, Range range) {
    KeyEntry e;
    e.kind = kind;
    e.range = range;
    return e;
  }

  // Writing or documenting: does it and returns false. Reading: whether the key is there to be read.
  bool begin(const std::string& key, const std::string& expected, const nlohmann::json& value, KeyDoc doc,
             KeyEntry entry) {
    claim(key);
    if (mode_ == Mode::write) {
      (*target_)[key] = value;
      return false;
    }
    if (mode_ == Mode::document) {
      entry.key = path(key);
      entry.expected = expected;
      entry.default_json = value.dump();
      entry.meaning = doc.meaning;
      entry.paper = doc.paper;
      entries_->push_back(std::move(entry));
      return false;
    }
    return find(key) != nullptr;
  }

  static bool acceptable(double x, const Range& range) noexcept {
    return std::isfinite(x) && (x == 0.0 || std::fabs(x) >= DBL_MIN) && range.contains(x);
  }

  void claim(const std::string& key) { claimed_.insert(key); }

  [[nodiscard]] const nlohmann::json* find(const std::string& key) const {
    const auto it = source_->find(key);
    return it == source_->end() ? nullptr : &*it;
  }

  [[nodiscard]] std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  // The claimed key within two edits of `key`, if one is.
  [[nodiscard]] std::string closest_key(const std::string& key) const {
    if (key.size() > 64) return "";
    std::string best;
    std::size_t best_distance = 3;
    for (const auto& k : claimed_) {
      const std::size_t d = edit_distance(key, k);
      if (d < best_distance) {
        best = k;
        best_distance = d;
      }
    }
    return best.empty() ? best : path(best);
  }

  [[noreturn]] void fail(const std::string& key, const std::string& expected, const nlohmann::json& got) const {
    throw ConfigError(path(key), "expected " + expected + ", got " + describe_json_value(got));
  }

  Mode mode_;
  const nlohmann::json* source_;
  nlohmann::json* target_;
  std::vector<KeyEntry>* entries_ = nullptr;
  std::string prefix_;
  std::set<std::string> claimed_;
};

}  // namespace survival
