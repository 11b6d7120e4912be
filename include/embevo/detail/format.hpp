// Text of numbers for the library's one-line error messages.
#pragma once

#include <charconv>
#include <string>
#include <system_error>

namespace embevo::detail {

// The shortest text that reads back as x ("0.1", "1e+300", "inf", "nan").
inline std::string format_double(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (result.ec != std::errc{}) return "?";
  return std::string(buffer, result.ptr);
}

}  // namespace embevo::detail
