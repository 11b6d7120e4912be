// Output files are written whole or not at all, and survive a crash or a power loss once written: the content
// goes to a temporary file beside the target, NAME.tmp.<pid>.<counter> (unique to the process and the call, so
// two writers never share one), which is written, flushed to the disk (fsync) and closed with every error
// checked, then renamed over the target (atomic on POSIX file systems); finally the folder itself is flushed, so
// that the rename is durable too. A temporary left behind by a killed process is recognized by its name and
// removed by remove_stale_temporaries().
#pragma once

#include "survival/input/text.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace survival {

// A failure to write an output (a full disk, a folder that cannot be created): one line naming the path.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::atomic<std::uint64_t> temporary_counter{0};

inline std::string errno_text(int error) { return std::strerror(error); }

// The pid in a temporary's name NAME.tmp.<pid>.<counter>, or -1 when `name` is not one.
inline long temporary_owner(std::string_view name) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string_view::npos || at == 0) return -1;
  const std::string_view rest = name.substr(at + 5);
  const std::size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string_view::npos || dot + 1 == rest.size() || dot > 18) return -1;
  long pid = 0;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (i == dot) continue;
    if (rest[i] < '0' || rest[i] > '9') return -1;
    if (i < dot) pid = pid * 10 + (rest[i] - '0');
  }
  return pid;
}

}  // namespace detail

// Flushes a folder's entries (a rename, a new file or folder in it) to the disk; throws OutputError. File
// systems that cannot (EINVAL, EROFS) are let be.
inline void sync_folder(const std::filesystem::path& folder) {
  const std::string name = folder.empty() ? std::string(".") : folder.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    throw OutputError(printable(name, 300) + ": cannot open the folder to flush it (" +
                      detail::errno_text(errno) + ")");
  }
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0 && error != EINVAL && error != EROFS) {
    throw OutputError(printable(name, 300) + ": cannot flush the folder (" + detail::errno_text(error) + ")");
  }
}

// Whether `name` is a temporary of write_file_atomically (NAME.tmp.<pid>.<counter>).
[[nodiscard]] inline bool is_temporary_name(std::string_view name) { return detail::temporary_owner(name) >= 0; }

// Writes `content` to `path` whole or not at all (see the header comment). Throws OutputError naming the path;
// the temporary is removed then.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::string shown = printable(path.string(), 300);
  std::filesystem::path temporary = path;
  temporary += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(detail::temporary_counter.fetch_add(1));
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(shown + ": cannot create the file (" + detail::errno_text(errno) + ")");
  const auto fail = [&](const std::string& what, int error, bool open) {
    if (open) ::close(fd);
    ::unlink(temporary.c_str());
    throw OutputError(shown + ": " + what + " (" + detail::errno_text(error) + ")");
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ::ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n >= 0) {
      written += static_cast<std::size_t>(n);
    } else if (errno != EINTR) {
      fail("write failed", errno, true);
    }
  }
  if (::fsync(fd) != 0) fail("cannot flush the file to the disk", errno, true);
  if (::close(fd) != 0) fail("cannot close the file", errno, false);
  if (::rename(temporary.c_str(), path.c_str()) != 0) fail("cannot rename the finished file into place", errno, false);
  sync_folder(path.parent_path());
}

// Removes the temporaries in `folder` (not below it) that a process left behind: those of a process that no
// longer runs, and, with `all_but_mine`, those of any other process (a caller that holds the folder's lock knows
// no one else writes there). Returns how many it removed.
inline int remove_stale_temporaries(const std::filesystem::path& folder, bool all_but_mine = false) {
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    const long pid = detail::temporary_owner(name);
    if (pid < 0 || pid == static_cast<long>(::getpid())) continue;
    const bool alive = pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
    if (alive && !all_but_mine) continue;
    std::error_code ignored;
    if (std::filesystem::remove(entry.path(), ignored)) ++removed;
  }
  return removed;
}

}  // namespace survival
