// A program's output folder (--out), so that no two jobs' results are ever mixed: a folder that already holds
// files is refused, unless the user asks for it to be emptied first (--force), or resumes the job it holds
// (survival --resume). While a program writes, it holds an exclusive lock on the
// folder (flock on the folder itself, released when the program ends, even by kill -9), so a second job started
// on the same folder is refused instead of interleaving its files; readers such as analyze take a shared lock.
// --force empties only a folder whose every entry is one an embevo program or script writes, so a mistyped
// --out (a home folder, a source tree) is never wiped. Nothing is created until open() is called, after all
// input has been checked.
#pragma once

#include "survival/input/read_file.hpp"
#include "survival/input/text.hpp"
#include "survival/output/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace survival {

// What to do with an output folder that already holds files.
enum class ExistingOutput {
  refuse,   // the default: one line naming the folder and what it holds
  replace,  // --force: empty it first (only when it holds nothing but embevo outputs)
  resume,   // --resume: an existing job's folder, kept as it is (the job adds what it lacks)
};

namespace detail {

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Whether `entry` (inside an output folder, `depth` 0 at its top) is a file an embevo program or script writes.
inline bool is_known_output(const std::filesystem::directory_entry& entry, int depth, const std::string& parent) {
  static const std::vector<std::string> files = {
      "config.json", "job.json", "sweep.json", "generations.csv", "summary.json", "transfer.csv",
      "transfer_summary.json", "bounds.csv", "bounds_summary.json", "learning_curve.csv", "scene.json"};
  const std::string name = entry.path().filename().string();
  std::error_code error;
  const bool folder = entry.is_directory(error) && !entry.is_symlink(error);
  if (is_temporary_name(name) && !folder) return true;
  if (depth == 0) {
    if (folder) {
      std::error_code e;
      const bool sweep_point = std::filesystem::is_regular_file(entry.path() / "job.json", e);  // a sweep's point
      return name == "populations" || name == "runs" || name == "analysis" || name == "figures" ||
             name == "checkpoints" || sweep_point;
    }
    return std::find(files.begin(), files.end(), name) != files.end() || ends_with(name, ".replay") ||
           ends_with(name, ".replay.gz");  // a --record file written into the folder
  }
  if (folder) return false;
  if (parent == "populations") return ends_with(name, ".json");
  if (parent == "runs") return ends_with(name, ".json") || ends_with(name, ".csv");
  if (parent == "checkpoints") return ends_with(name, ".ckpt");  // a killed job's (--checkpoint-every)
  if (parent == "analysis") return ends_with(name, ".csv");
  return ends_with(name, ".png") || ends_with(name, ".pdf") || ends_with(name, ".svg");  // figures
}

// The first entry of `folder` (recursively, one level) that no embevo program writes; "" when all are known.
inline std::string first_foreign_entry(const std::filesystem::path& folder) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (!is_known_output(entry, 0, "")) return entry.path().filename().string();
    std::error_code e;
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(e) && std::filesystem::is_regular_file(entry.path() / "job.json", e) &&
        name != "runs" && name != "populations" && name != "analysis" && name != "figures" && name != "checkpoints") {
      const std::string inner = first_foreign_entry(entry.path());  // a sweep's point: a job's folder itself
      if (!inner.empty()) return name + "/" + inner;
      continue;
    }
    if (entry.is_directory(e)) {
      const std::string sub = entry.path().filename().string();
      for (const auto& inner : std::filesystem::directory_iterator(entry.path(), e)) {
        if (!is_known_output(inner, 1, sub)) return sub + "/" + inner.path().filename().string();
      }
    }
  }
  return error ? std::string("(unreadable)") : std::string();
}

// A few of the entries of a non-empty folder, for the message.
inline std::string some_entries(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  std::string shown;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) shown += (i ? ", " : "") + printable(names[i], 40);
  if (names.size() > 3) shown += ", ... (" + std::to_string(names.size()) + " entries)";
  return shown;
}

inline bool folder_is_empty(const std::filesystem::path& folder) {
  std::error_code error;
  return std::filesystem::directory_iterator(folder, error) == std::filesystem::directory_iterator();
}

}  // namespace detail

// Checks, creating nothing, that `path` can be the output folder under `policy`. Throws InputError naming the
// folder (and `flag`, the option that gave it) when it cannot.
inline void check_output_folder(const std::filesystem::path& path, ExistingOutput policy,
                                const std::string& flag = "--out") {
  const std::string shown = printable(path.string(), 300);
  if (path.empty()) throw InputError(flag + ": expected a folder name, got an empty string");
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) {
    if (policy != ExistingOutput::resume) return;
    throw InputError(shown + ": expected the folder of a survival job to resume (" + flag + "), but it does not exist");
  }
  if (error) throw InputError(shown + ": cannot inspect the output folder (" + error.message() + ")");
  if (status.type() != std::filesystem::file_type::directory) {
    throw InputError(shown + ": exists and is not a folder, expected a folder for " + flag);
  }
  if (policy == ExistingOutput::resume || detail::folder_is_empty(path)) return;
  if (policy == ExistingOutput::refuse) {
    throw InputError(shown + ": expected a new or empty output folder, but it holds " + detail::some_entries(path) +
                     "; choose another " + flag + ", or add --force to empty it first");
  }
  const std::string foreign = detail::first_foreign_entry(path);
  if (!foreign.empty()) {
    throw InputError(shown + ": expected a folder of embevo outputs for --force to empty, but it holds \"" +
                     printable(foreign, 60) + "\"; remove it or choose another " + flag);
  }
}

// The output folder of one job, created (or emptied) and locked for it.
class OutputFolder {
 public:
  // Creates `path` (with its parents), or with ExistingOutput::replace empties it, and locks it. Throws InputError
  // when the folder cannot be used as asked (check_output_folder's reasons, or another program holds it) and
  // OutputError when it cannot be created.
  static OutputFolder open(const std::filesystem::path& path, ExistingOutput policy,
                           const std::string& flag = "--out") {
    check_output_folder(path, policy, flag);
    const std::string shown = printable(path.string(), 300);
    std::error_code error;
    const bool created = std::filesystem::create_directories(path, error);
    if (error) throw OutputError(shown + ": cannot create the output folder (" + error.message() + ")");
    if (created) sync_folder(path.parent_path());
    OutputFolder folder(path, ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (folder.fd_ < 0) {
      throw OutputError(shown + ": cannot open the output folder (" + detail::errno_text(errno) + ")");
    }
    if (::flock(folder.fd_, LOCK_EX | LOCK_NB) != 0) {
      throw InputError(shown + ": expected an output folder no other job is writing, but another program holds it");
    }
    // Under the lock: the folder may have changed since the check.
    check_output_folder(path, policy, flag);
    if (policy == ExistingOutput::replace && !detail::folder_is_empty(path)) {
      for (const auto& entry : std::filesystem::directory_iterator(path)) {
        std::filesystem::remove_all(entry.path(), error);
        if (error) {
          throw OutputError(printable(entry.path().string(), 300) + ": cannot remove it to empty the output folder (" +
                            error.message() + ")");
        }
      }
      sync_folder(path);
    }
    return folder;
  }

  OutputFolder(OutputFolder&& other) noexcept : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}
  OutputFolder& operator=(OutputFolder&& other) noexcept {
    if (this != &other) {
      release();
      path_ = std::move(other.path_);
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder() { release(); }

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  // The subfolder `name`, created if needed (its creation flushed to the disk).
  [[nodiscard]] std::filesystem::path subfolder(const std::string& name) const {
    const auto sub = path_ / name;
    std::error_code error;
    if (std::filesystem::create_directory(sub, error)) sync_folder(path_);
    if (error) throw OutputError(printable(sub.string(), 300) + ": cannot create the folder (" + error.message() + ")");
    return sub;
  }

 private:
  OutputFolder(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  void release() noexcept {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
    fd_ = -1;
  }

  std::filesystem::path path_;
  int fd_ = -1;
};

// A shared lock on a folder a program reads (analyze on a run's folder): refused while a job writes into it.
class FolderReadLock {
 public:
  // Throws InputError naming the folder when it is missing, not a folder, or locked by a writer.
  explicit FolderReadLock(const std::filesystem::path& path) {
    const std::string shown = printable(path.string(), 300);
    if (path.empty()) throw InputError("expected a folder name, got an empty string");
    std::error_code error;
    if (!std::filesystem::is_directory(path, error)) {
      throw InputError(shown + (std::filesystem::exists(path, error)
                                    ? ": is not a folder, expected a folder"
                                    : ": expected a folder, but there is no such folder"));
    }
    fd_ = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) {
      throw InputError(shown + ": expected a readable folder, cannot open it (" + detail::errno_text(errno) + ")");
    }
    if (::flock(fd_, LOCK_SH | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(shown + ": expected a finished run, but a program is still writing into this folder");
    }
  }
  FolderReadLock(const FolderReadLock&) = delete;
  FolderReadLock& operator=(const FolderReadLock&) = delete;
  ~FolderReadLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
};

}  // namespace survival
