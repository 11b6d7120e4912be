// Reading the files a program is given (config files, saved populations), whole, with one clear line for every
// way it can fail: a missing or unreadable file, a folder, something that is not a regular file (a FIFO, a
// device such as /dev/zero, a socket: reading those could block or never end), a file larger than the caller's
// limit, and read errors. Opening never blocks (O_NONBLOCK, dropped only for a regular file) and at most
// limit + 1 bytes are ever read, so a file that grows while it is read cannot exhaust memory either.
#pragma once

#include "survival/input/text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace survival {

// A bad input file or value: its message is one line naming the file (or key, or flag) and what was expected.
// The programs end with exit code 2 on it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The largest file read_input_file() reads by default (a configuration is a few kilobytes).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 20;

namespace detail {

inline std::string byte_count(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

// Closes a descriptor when it goes out of scope.
struct FileDescriptor {
  int fd = -1;
  explicit FileDescriptor(int f) noexcept : fd(f) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace detail

// The whole content of `path`. `what` names the file's role in the messages ("config file", "population
// file"). Throws InputError, its message starting with the path, when the file cannot be read whole.
inline std::string read_input_file(const std::filesystem::path& path, const std::string& what = "file",
                                   std::size_t max_bytes = kMaxInputFileBytes) {
  if (path.empty()) throw InputError("expected a " + what + " name, got an empty string");
  const std::string name = printable(path.string(), 300);  // for the messages
  const detail::FileDescriptor file(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (file.fd < 0) {
    const int error = errno;
    if (error == ENOENT) throw InputError(name + ": expected a " + what + ", but there is no such file");
    if (error == EISDIR) throw InputError(name + ": is a folder, expected a " + what);
    throw InputError(name + ": expected a readable " + what + ", cannot open it (" + std::strerror(error) + ")");
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) {
    throw InputError(name + ": expected a readable " + what + ", cannot inspect it (" + std::strerror(errno) + ")");
  }
  if (S_ISDIR(info.st_mode)) throw InputError(name + ": is a folder, expected a " + what);
  if (!S_ISREG(info.st_mode)) {
    throw InputError(name + ": is not a regular file (a FIFO, device or socket), expected a " + what);
  }
  if (info.st_size > 0 && static_cast<std::size_t>(info.st_size) > max_bytes) {
    throw InputError(name + ": expected a " + what + " of at most " + detail::byte_count(max_bytes) +
                     ", got a larger one");
  }
  // A regular file: reads block as usual from here on.
  const int flags = ::fcntl(file.fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(file.fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string content;
  content.reserve(static_cast<std::size_t>(info.st_size > 0 ? info.st_size : 0));
  char buffer[65536];
  for (;;) {
    const ::ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(name + ": expected a readable " + what + ", reading it failed (" + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    if (content.size() + static_cast<std::size_t>(n) > max_bytes) {
      throw InputError(name + ": expected a " + what + " of at most " + detail::byte_count(max_bytes) +
                       ", got a larger one");
    }
    content.append(buffer, static_cast<std::size_t>(n));
  }
  return content;
}

}  // namespace survival
