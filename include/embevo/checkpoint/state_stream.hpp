// The byte streams a component's state is saved to and restored from, for checkpoints: a run stopped at any
// step and restored from its saved state continues bit for bit as if it had never stopped (the same Θ, the
// same engines, the same draws).
//
// A component saves its mutable state with `void save_state(StateWriter&) const` and restores it into an object
// built with the same configuration with `void load_state(StateReader&)`: what the configuration fixes (sizes,
// constants) is not saved, only checked where a mismatch would corrupt memory. Values are written as their bytes
// in this build's representation: a checkpoint is for the build and the configuration that wrote it (the caller
// keeps a format version and a configuration hash beside it; the survival program does, docs/checkpoints.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace embevo {

// A saved state that does not fit what restores it: too short, a size that differs from the configuration's, a
// value out of range. The message names the component and what was expected.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Values appended to a byte string.
class StateWriter {
 public:
  // One trivially copyable value, as its bytes.
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.append(p, sizeof(T));
  }

  // A count, then the values.
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put_span(std::span<const T> values) {
    put<std::uint64_t>(values.size());
    put_raw(values);
  }

  // The values alone: the reader knows how many (get_raw).
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put_raw(std::span<const T> values) {
    if (!values.empty()) bytes_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
  }

  void put_string(std::string_view text) { put_span(std::span<const char>(text.data(), text.size())); }

  [[nodiscard]] const std::string& bytes() const noexcept { return bytes_; }
  [[nodiscard]] std::string take() noexcept { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Values read back in the order they were written. Every read checks that the bytes are there; a short or
// mismatched state throws StateError, never reads past the end.
class StateReader {
 public:
  explicit StateReader(std::string_view bytes) noexcept : bytes_(bytes) {}

  template <class T>
    requires std::is_trivially_copyable_v<T>
  [[nodiscard]] T get(const char* what) {
    T value;
    std::memcpy(&value, take(sizeof(T), what), sizeof(T));
    return value;
  }

  template <class T>
    requires std::is_trivially_copyable_v<T>
  void get_into(T& value, const char* what) {
    std::memcpy(&value, take(sizeof(T), what), sizeof(T));
  }

  // A count written by put_span, checked to be at most `limit`.
  [[nodiscard]] std::size_t get_count(std::size_t limit, const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n > limit) {
      throw StateError(std::string(what) + ": the saved state holds " + std::to_string(n) + " entries, at most " +
                       std::to_string(limit) + " fit");
    }
    return static_cast<std::size_t>(n);
  }

  // Values written by put_span, into a vector resized to their count (at most `limit`).
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void get_vector(std::vector<T>& values, std::size_t limit, const char* what) {
    values.resize(get_count(limit, what));
    get_raw(std::span<T>(values), what);
  }

  // Values written by put_span into a span of exactly their count.
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void get_exact(std::span<T> values, const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n != values.size()) {
      throw StateError(std::string(what) + ": expected " + std::to_string(values.size()) +
                       " entries (the configuration's), the saved state holds " + std::to_string(n));
    }
    get_raw(values, what);
  }

  // Values written by put_raw, as many as `values` holds.
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void get_raw(std::span<T> values, const char* what) {
    if (values.empty()) return;
    std::memcpy(values.data(), take(values.size_bytes(), what), values.size_bytes());
  }

  [[nodiscard]] std::string get_string(std::size_t limit, const char* what) {
    std::string text(get_count(limit, what), '\0');
    get_raw(std::span<char>(text.data(), text.size()), what);
    return text;
  }

  // Bytes not read yet.
  [[nodiscard]] std::size_t remaining() const noexcept { return bytes_.size() - offset_; }

  // Throws unless every byte was read: a state longer than what restored it is another component's.
  void expect_end(const char* what) const {
    if (remaining() != 0) {
      throw StateError(std::string(what) + ": " + std::to_string(remaining()) +
                       " byte(s) left over after the state was restored (a state of another configuration)");
    }
  }

 private:
  const char* take(std::size_t n, const char* what) {
    if (n > remaining()) {
      throw StateError(std::string(what) + ": the saved state ends early (" + std::to_string(remaining()) +
                       " byte(s) left, " + std::to_string(n) + " needed)");
    }
    const char* p = bytes_.data() + offset_;
    offset_ += n;
    return p;
  }

  std::string_view bytes_;
  std::size_t offset_ = 0;
};

// Throws StateError naming `what` unless `saved` equals `expected` (a size or kind the configuration fixes).
template <class T>
void expect_saved(const T& saved, const T& expected, const char* what) {
  if (!(saved == expected)) throw StateError(std::string(what) + ": the saved state is of another configuration");
}

}  // namespace embevo
