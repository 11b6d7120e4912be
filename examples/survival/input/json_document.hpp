// Parsing a JSON input file (a config, a saved population) into nlohmann::json with the checks a hand-written
// or damaged file needs, each ending in one line "FILE: [KEY: ]what was wrong": syntax errors with their line
// and column (never the offending text: nlohmann's "last read" part is dropped), numbers beyond a double's range
// (1e400) or below its smallest normal value (1e-320, which would silently read as a subnormal or 0), duplicate
// keys (which a JSON reader would otherwise resolve silently to the last), and nesting deeper than a bound (so
// that no later step can recurse without limit). The parser is nlohmann's own, driven through its SAX
// interface, which also gives every error the dotted key path where it happened.
#pragma once

#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"

#include <nlohmann/json.hpp>

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace survival {

// Deepest nesting an input file may have (a config has 3 levels: root, object, array).
inline constexpr std::size_t kMaxJsonDepth = 32;

namespace detail {

// The reason of an nlohmann parse error without its prefix and without the echo of the input ("; last read:
// '...'"). What nlohmann expected is kept only when it is one of its token names (the echo may hold anything,
// "; expected" included).
inline std::string parse_error_reason(const std::string& what) {
  static const char* const token_names[] = {"true literal", "false literal", "null literal", "string literal",
                                            "number literal", "'['", "'{'", "']'", "'}'", "':'", "','",
                                            "end of input", "'[', '{', or a literal", "unknown token"};
  std::string reason = what;
  const std::size_t start = reason.find("syntax error");
  if (start != std::string::npos) reason = reason.substr(start);
  std::string expected;
  const std::size_t tail = reason.rfind("; expected ");
  if (tail != std::string::npos) {
    const std::string name = reason.substr(tail + 11);
    for (const char* t : token_names) {
      if (name == t) expected = "; expected " + name;
    }
  }
  const std::size_t echo = reason.find("; last read: '");
  if (echo != std::string::npos) {
    reason = reason.substr(0, echo) + expected;
  } else if (tail != std::string::npos) {
    reason = reason.substr(0, tail) + expected;
  }
  return printable(reason, 160, false);
}

// Builds the document and watches every value on the way (nlohmann's SAX interface).
class CheckedJsonBuilder {
 public:
  using json = nlohmann::json;

  CheckedJsonBuilder(const std::string& text, std::size_t max_depth, bool subnormals)
      : text_(&text), max_depth_(max_depth), subnormals_(subnormals) {}
  CheckedJsonBuilder(const CheckedJsonBuilder&) = delete;
  CheckedJsonBuilder& operator=(const CheckedJsonBuilder&) = delete;

  bool null() { return put(json(nullptr)) != nullptr; }
  bool boolean(bool v) { return put(json(v)) != nullptr; }
  bool number_integer(json::number_integer_t v) { return put(json(v)) != nullptr; }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)) != nullptr; }
  bool number_float(json::number_float_t v, const json::string_t& text) {
    if (!subnormals_ && v != 0.0 && std::fabs(v) < DBL_MIN) {
      return fail_here("expected a number, got " + number_text(text) +
                       ", below the smallest normal double (2.2e-308): write 0 or a larger magnitude");
    }
    if (!subnormals_ && v == 0.0 && has_nonzero_mantissa(text)) {
      return fail_here("expected a number, got " + number_text(text) + ", which is too small for a double: write 0");
    }
    return put(json(v)) != nullptr;
  }
  bool string(json::string_t& v) { return put(json(std::move(v))) != nullptr; }
  bool binary(json::binary_t&) { return fail_here("unexpected binary value"); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_array() { return close(); }
  bool key(json::string_t& k) {
    json& object = *stack_.back();
    if (object.contains(k)) {
      path_.back() = k;
      return fail_here("duplicate key, expected each key once in an object");
    }
    path_.back() = k;
    return true;
  }

  bool parse_error(std::size_t /*position*/, const std::string& token, const nlohmann::json::exception& e) {
    if (failed_) return false;
    if (e.id == 406) {  // out_of_range: number overflow
      return fail_here("expected a number, got " + number_text(token) + ", beyond the range of a double (1.8e308)");
    }
    failed_ = true;
    key_ = current_path();
    const std::string where = position_text(e.what());
    message_ = "expected valid JSON, got a syntax error" + (where.empty() ? "" : " at " + where) + " (" +
               parse_error_reason(e.what()) + ")";
    if (text_->empty() || text_->find_first_not_of(" \t\r\n") == std::string::npos) {
      key_.clear();
      message_ = "the file is empty, expected a JSON object";
    }
    return false;
  }

  [[nodiscard]] bool failed() const noexcept { return failed_; }
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  [[nodiscard]] json& root() noexcept { return root_; }

 private:
  // The dotted path of the value being read: keys joined by '.', array elements as [i]. A path longer than
  // kMaxPathBytes (32 levels of 40-character keys would make a message of kilobytes) keeps its innermost levels
  // that fit, after "...": cut between levels, so never inside an escape or a UTF-8 sequence.
  static constexpr std::size_t kMaxPathBytes = 200;
  [[nodiscard]] std::string current_path() const {
    std::vector<std::string> pieces;  // each level with the '.' that joins it to the one before, if any
    for (std::size_t i = 0; i < path_.size(); ++i) {
      std::string piece;
      if (is_array_[i]) {
        // An array's count includes an element that is a container being read (put() counted it).
        const bool inner = i + 1 < path_.size();
        // Appended piece by piece (GCC 12 warns falsely on chains of std::string operator+).
        piece.append("[").append(std::to_string(inner ? index_[i] - 1 : index_[i])).append("]");
      } else if (!path_[i].empty()) {
        if (!pieces.empty()) piece = ".";
        piece.append(printable(path_[i], 40));
      }
      if (!piece.empty()) pieces.push_back(std::move(piece));
    }
    std::size_t first = pieces.size();
    std::size_t bytes = 0;
    while (first > 0 && (first == pieces.size() || bytes + pieces[first - 1].size() <= kMaxPathBytes)) {
      bytes += pieces[--first].size();
    }
    std::string p = first > 0 ? "..." : "";
    if (first > 0 && first < pieces.size() && pieces[first].front() == '.') pieces[first].erase(0, 1);
    for (std::size_t i = first; i < pieces.size(); ++i) p += pieces[i];
    return p;
  }

  bool fail_here(const std::string& message) {
    failed_ = true;
    key_ = current_path();
    message_ = message;
    return false;
  }

  json* put(json value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      ++index_.back();
      return &parent.back();
    }
    json& slot = parent[path_.back()];
    slot = std::move(value);
    return &slot;
  }

  bool open(json container) {
    if (stack_.size() >= max_depth_) {
      return fail_here("expected at most " + std::to_string(max_depth_) + " levels of nesting, got more");
    }
    const bool array = container.is_array();
    json* placed = put(std::move(container));
    stack_.push_back(placed);
    path_.emplace_back();
    is_array_.push_back(array);
    index_.push_back(0);
    return true;
  }

  bool close() {
    stack_.pop_back();
    path_.pop_back();
    is_array_.pop_back();
    index_.pop_back();
    return true;
  }

  // "line L, column C" as nlohmann's message gives it.
  static std::string position_text(const std::string& what) {
    const std::size_t at = what.find("at line ");
    if (at == std::string::npos) return "";
    const std::size_t end = what.find(':', at);
    return what.substr(at + 3, end == std::string::npos ? std::string::npos : end - at - 3);
  }

  // A number literal in a message: as written when short (only digits, signs, '.', 'e' can be in it).
  static std::string number_text(const std::string& text) {
    if (text.size() <= 30) return printable(text, 30);
    return "a number literal of " + std::to_string(text.size()) + " characters";
  }

  // Whether a literal that parsed as 0 has a non-zero digit before its exponent (it underflowed).
  static bool has_nonzero_mantissa(const std::string& text) {
    for (const char c : text) {
      if (c == 'e' || c == 'E') break;
      if (c >= '1' && c <= '9') return true;
    }
    return false;
  }

  const std::string* text_;
  std::size_t max_depth_;
  bool subnormals_;
  json root_;
  std::vector<json*> stack_;
  std::vector<std::string> path_;  // per open container: the current key (objects)
  std::vector<bool> is_array_;
  std::vector<std::size_t> index_;  // per open container: elements put so far (arrays)
  bool failed_ = false;
  std::string key_;
  std::string message_;
};

}  // namespace detail

// A JSON document whose parse errors are reported against its dotted key (ConfigError-like: key + detail).
struct JsonDocumentError {
  std::string key;     // empty: the error is about the document as a whole (syntax, emptiness)
  std::string detail;  // one line
};

// Parses `text`; on failure returns false and fills `error` (no exception). `subnormals`: whether numbers below
// the smallest normal double are data (a saved gene may be one) rather than a mistake (in a config).
inline bool parse_json_document(const std::string& text, nlohmann::json& out, JsonDocumentError& error,
                                std::size_t max_depth = kMaxJsonDepth, bool subnormals = false) {
  detail::CheckedJsonBuilder builder(text, max_depth, subnormals);
  const bool ok = nlohmann::json::sax_parse(text, &builder, nlohmann::json::input_format_t::json, true, false);
  if (!ok || builder.failed()) {
    error = {builder.key(), builder.message().empty() ? std::string("expected valid JSON") : builder.message()};
    return false;
  }
  out = std::move(builder.root());
  return true;
}

}  // namespace survival
