// One description of a configuration, two directions: read it from JSON (with every key checked) or write it
// to JSON. A program describes its config once, as calls on a ConfigBinder; reading rejects an unknown or
// misspelled key, a wrong type or a value out of range with the key's full path and what was expected.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace survival {

// A configuration error: its message is one line naming the key (or file) and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigBinder {
 public:
  enum class Mode { read, write };

  // Reading binds the fields to `source`; writing fills `target`.
  static ConfigBinder reader(const nlohmann::json& source) { return ConfigBinder(Mode::read, &source, nullptr, ""); }
  static ConfigBinder writer(nlohmann::json& target) { return ConfigBinder(Mode::write, nullptr, &target, ""); }

  [[nodiscard]] Mode mode() const noexcept { return mode_; }

  // A nested object `key`. Missing when reading: the fields keep their defaults.
  [[nodiscard]] ConfigBinder object(const std::string& key) {
    claim(key);
    if (mode_ == Mode::write) {
      (*target_)[key] = nlohmann::json::object();
      return ConfigBinder(mode_, nullptr, &(*target_)[key], path(key));
    }
    static const nlohmann::json empty = nlohmann::json::object();
    const nlohmann::json* child = find(key);
    if (child == nullptr) return ConfigBinder(mode_, &empty, nullptr, path(key));
    if (!child->is_object()) fail(key, "an object", *child);
    return ConfigBinder(mode_, child, nullptr, path(key));
  }

  void number(const std::string& key, double& field, double lo, double hi) {
    claim(key);
    if (mode_ == Mode::write) { (*target_)[key] = field; return; }
    const nlohmann::json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_number() || !(v->get<double>() >= lo && v->get<double>() <= hi)) {
      fail(key, "a number in [" + format(lo) + ", " + format(hi) + "]", *v);
    }
    field = v->get<double>();
  }

  void integer(const std::string& key, int& field, int lo, int hi) {
    claim(key);
    if (mode_ == Mode::write) { (*target_)[key] = field; return; }
    const nlohmann::json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_number_integer() || v->get<std::int64_t>() < lo || v->get<std::int64_t>() > hi) {
      fail(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", *v);
    }
    field = static_cast<int>(v->get<std::int64_t>());
  }

  void unsigned64(const std::string& key, std::uint64_t& field) {
    claim(key);
    if (mode_ == Mode::write) { (*target_)[key] = field; return; }
    const nlohmann::json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<std::int64_t>() >= 0)) {
      fail(key, "a non-negative integer", *v);
    }
    field = v->get<std::uint64_t>();
  }

  void boolean(const std::string& key, bool& field) {
    claim(key);
    if (mode_ == Mode::write) { (*target_)[key] = field; return; }
    const nlohmann::json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_boolean()) fail(key, "true or false", *v);
    field = v->get<bool>();
  }

  void choice(const std::string& key, std::string& field, const std::vector<std::string>& options) {
    claim(key);
    if (mode_ == Mode::write) { (*target_)[key] = field; return; }
    const nlohmann::json* v = find(key);
    if (v == nullptr) return;
    bool ok = v->is_string();
    if (ok) {
      ok = false;
      for (const auto& o : options) ok = ok || (v->get<std::string>() == o);
    }
    if (!ok) {
      std::string expected = "one of";
      for (std::size_t i = 0; i < options.size(); ++i) expected += (i ? ", \"" : " \"") + options[i] + "\"";
      fail(key, expected, *v);
    }
    field = v->get<std::string>();
  }

  // An enumeration written as one of its names: `options` pairs each name with its value.
  template <class E>
  void enumeration(const std::string& key, E& field, std::initializer_list<std::pair<const char*, E>> options) {
    std::string name;
    std::vector<std::string> names;
    for (const auto& [n, value] : options) {
      names.emplace_back(n);
      if (value == field) name = n;
    }
    choice(key, name, names);
    for (const auto& [n, value] : options) {
      if (name == n) field = value;
    }
  }

  // A fixed-length array of numbers, each in [lo, hi].
  template <std::size_t N>
  void numbers(const std::string& key, std::array<double, N>& field, double lo, double hi) {
    claim(key);
    if (mode_ == Mode::write) { (*target_)[key] = field; return; }
    const nlohmann::json* v = find(key);
    if (v == nullptr) return;
    const std::string expected =
        "an array of " + std::to_string(N) + " numbers in [" + format(lo) + ", " + format(hi) + "]";
    if (!v->is_array() || v->size() != N) fail(key, expected, *v);
    for (std::size_t i = 0; i < N; ++i) {
      const auto& e = (*v)[i];
      if (!e.is_number() || !(e.get<double>() >= lo && e.get<double>() <= hi)) fail(key, expected, *v);
    }
    for (std::size_t i = 0; i < N; ++i) field[i] = (*v)[i].get<double>();
  }

  // Reading: every key of this object must have been claimed by a field. Call after describing the object.
  void finish() const {
    if (mode_ != Mode::read) return;
    for (const auto& item : source_->items()) {
      if (claimed_.count(item.key()) == 0) {
        std::string known;
        for (const auto& k : claimed_) known += (known.empty() ? "" : ", ") + k;
        throw ConfigError("config: unknown key \"" + path(item.key()) + "\" (known keys here: " + known + ")");
      }
    }
  }

 private:
  ConfigBinder(Mode mode, const nlohmann::json* source, nlohmann::json* target, std::string prefix)
      : mode_(mode), source_(source), target_(target), prefix_(std::move(prefix)) {}

  void claim(const std::string& key) { claimed_.insert(key); }

  [[nodiscard]] const nlohmann::json* find(const std::string& key) const {
    const auto it = source_->find(key);
    return it == source_->end() ? nullptr : &*it;
  }

  [[nodiscard]] std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  static std::string format(double x) {
    std::ostringstream out;
    out << x;
    return out.str();
  }

  [[noreturn]] void fail(const std::string& key, const std::string& expected, const nlohmann::json& got) const {
    std::string shown = got.dump();
    if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
    throw ConfigError("config: " + path(key) + ": expected " + expected + ", got " + shown);
  }

  Mode mode_;
  const nlohmann::json* source_;
  nlohmann::json* target_;
  std::string prefix_;
  std::set<std::string> claimed_;
};

}  // namespace survival
