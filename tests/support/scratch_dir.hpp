// A scratch folder of a test's own under the system's temporary folder (tests run in parallel), removed at the
// end, with helpers to put files in it.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace embevo_test {

struct ScratchDir {
  std::filesystem::path path;

  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("embevo-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::permissions(path, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ignored);
    std::filesystem::remove_all(path, ignored);
  }

  // Writes `content` to `name` inside the folder (plainly: tests of the atomic writer use it as a reference).
  [[nodiscard]] std::string file(const std::string& name, const std::string& content) const {
    const auto p = path / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    return p.string();
  }
};

}  // namespace embevo_test
