// Text for one-line messages: user input shown safely (escaped, cut short) and numbers printed briefly or
// exactly. A message built from these is one line of valid UTF-8 whatever the input held.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace survival {

// `text` as it may appear in a one-line message: control characters, invalid UTF-8 and (unless
// `escape_backslash` is false: text already made printable) backslashes and double quotes escaped (\n, \t,
// \xNN, \\, \"), cut after `max_chars` characters with "..." appended.
inline std::string printable(std::string_view text, std::size_t max_chars = 80, bool escape_backslash = true) {
  std::string out;
  std::size_t shown = 0;
  const auto hex = [&](unsigned char c) {
    static constexpr char digits[] = "0123456789abcdef";
    out += "\\x";
    out += digits[c >> 4];
    out += digits[c & 15];
  };
  for (std::size_t i = 0; i < text.size();) {
    if (shown == max_chars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    ++shown;
    if (c == '\n') {
      out += "\\n";
      ++i;
    } else if (c == '\t') {
      out += "\\t";
      ++i;
    } else if ((c == '\\' || c == '"') && escape_backslash) {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20 || c == 0x7f) {
      hex(c);
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else {
      // A well-formed UTF-8 sequence of 2-4 bytes (no overlong forms, no surrogates) is kept as it is.
      std::size_t n = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
      if (c > 0xf4) n = 0;
      bool ok = n > 0 && i + n <= text.size();
      for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
      if (ok && n >= 3) {
        const auto c1 = static_cast<unsigned char>(text[i + 1]);
        if (c == 0xe0 && c1 < 0xa0) ok = false;  // overlong
        if (c == 0xed && c1 >= 0xa0) ok = false;  // surrogate
        if (c == 0xf0 && c1 < 0x90) ok = false;  // overlong
        if (c == 0xf4 && c1 >= 0x90) ok = false;  // above U+10FFFF
      }
      if (ok) {
        out.append(text.substr(i, n));
        i += n;
      } else {
        hex(c);
        ++i;
      }
    }
  }
  return out;
}

// The shortest decimal text that reads back as exactly `x` ("0.1", "1e+300", "nan", "inf").
inline std::string format_number_exact(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (result.ec != std::errc{}) return "?";
  return std::string(buffer, result.ptr);
}

// A number for ranges and limits in messages and docs: up to 12 significant digits ("1000000", "0.001").
inline std::string format_number_brief(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.12g", x);
  return buffer;
}

// Levenshtein distance, for "did you mean" suggestions (short strings only).
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace survival
