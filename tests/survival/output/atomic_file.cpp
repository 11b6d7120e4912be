// write_file_atomically and remove_stale_temporaries (examples/survival/output/atomic_file.hpp): whole files,
// unique temporaries, no leftovers, clear errors.
#include "survival/output/atomic_file.hpp"

#include "survival/input/read_file.hpp"

#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

using namespace survival;

namespace {

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A pid that surely runs no process: a child that has exited and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

}  // namespace

TEST_CASE("write_file_atomically: whole files, replaced whole, no temporary left", "[atomic_file]") {
  const embevo_test::ScratchDir dir("atomic");
  const auto file = dir.path / "out.txt";
  write_file_atomically(file, std::string(100000, 'x'));
  CHECK(read_input_file(file).size() == 100000);
  write_file_atomically(file, "short\n");
  CHECK(read_input_file(file) == "short\n");  // replaced whole, no tail of the longer content
  write_file_atomically(file, "");
  CHECK(read_input_file(file).empty());
  CHECK(names_in(dir.path) == std::vector<std::string>{"out.txt"});
  CHECK(std::filesystem::status(file).permissions() ==
        (std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
         std::filesystem::perms::group_read | std::filesystem::perms::others_read) );
}

TEST_CASE("write_file_atomically: writers in parallel never share a temporary", "[atomic_file]") {
  // Eight threads write the same file 50 times each with their own content: every write lands whole, and the
  // final file is one writer's content exactly.
  const embevo_test::ScratchDir dir("atomic-parallel");
  const auto file = dir.path / "shared.txt";
  std::vector<std::thread> writers;
  for (int t = 0; t < 8; ++t) {
    writers.emplace_back([&file, t] {
      const std::string content(10000 + static_cast<std::size_t>(t), static_cast<char>('a' + t));
      for (int i = 0; i < 50; ++i) write_file_atomically(file, content);
    });
  }
  for (auto& w : writers) w.join();
  const std::string final = read_input_file(file);
  REQUIRE(final.size() >= 10000);
  const std::size_t t = final.size() - 10000;
  REQUIRE(t < 8);
  CHECK(final == std::string(10000 + t, static_cast<char>('a' + t)));
  CHECK(names_in(dir.path) == std::vector<std::string>{"shared.txt"});
}

TEST_CASE("write_file_atomically: failures name the path and leave nothing", "[atomic_file]") {
  const embevo_test::ScratchDir dir("atomic-errors");
  const auto file = dir.path / "out.txt";
  write_file_atomically(file, "kept");
  SECTION("below a regular file (cannot be created, not even by root)") {
    const auto blocked = file / "sub.txt";
    try {
      write_file_atomically(blocked, "content");
      FAIL("no exception");
    } catch (const OutputError& e) {
      CHECK_THAT(std::string(e.what()), Catch::StartsWith(blocked.string() + ": cannot create the file"));
    }
    CHECK(read_input_file(file) == "kept");
    CHECK(names_in(dir.path) == std::vector<std::string>{"out.txt"});
  }
  SECTION("a missing folder") {
    CHECK_THROWS_AS(write_file_atomically(dir.path / "no_such_folder" / "f.txt", "x"), OutputError);
  }
  SECTION("a target that is a folder: the rename fails and the temporary goes") {
    // Writing over a target that is a folder: the rename fails, the temporary is removed.
    std::filesystem::create_directory(dir.path / "folder");
    CHECK_THROWS_WITH(write_file_atomically(dir.path / "folder", "x"), Catch::Contains("cannot rename"));
    CHECK(names_in(dir.path) == std::vector<std::string>{"folder", "out.txt"});
  }
}

TEST_CASE("remove_stale_temporaries: a killed writer's temporaries go, live ones stay", "[atomic_file]") {
  const embevo_test::ScratchDir dir("atomic-stale");
  CHECK(is_temporary_name("config.json.tmp.123.0"));
  CHECK(is_temporary_name("a.tmp.1.22"));
  CHECK_FALSE(is_temporary_name("config.json"));
  CHECK_FALSE(is_temporary_name("x.tmp.12"));
  CHECK_FALSE(is_temporary_name("x.tmp..1"));
  CHECK_FALSE(is_temporary_name("x.tmp.1a.2"));
  CHECK_FALSE(is_temporary_name(".tmp.1.2"));
  const std::string dead = "generations.csv.tmp." + std::to_string(dead_pid()) + ".3";
  const std::string mine = "summary.json.tmp." + std::to_string(::getpid()) + ".0";
  const std::string parent = "config.json.tmp." + std::to_string(::getppid()) + ".1";  // alive
  (void)dir.file(dead, "half");
  (void)dir.file(mine, "mine");
  (void)dir.file(parent, "alive");
  (void)dir.file("notes.tmp.txt", "not ours");
  CHECK(remove_stale_temporaries(dir.path) == 1);
  CHECK(names_in(dir.path) == std::vector<std::string>{parent, "notes.tmp.txt", mine});
  CHECK(remove_stale_temporaries(dir.path, true) == 1);  // under the folder's lock: every other process's
  CHECK(names_in(dir.path) == std::vector<std::string>{"notes.tmp.txt", mine});
}
