// OutputFolder and check_output_folder (examples/survival/output/output_folder.hpp): a job's --out is new or
// empty, or emptied on request when it holds only embevo outputs; a second job on the same folder is refused.
#include "survival/output/output_folder.hpp"

#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

using namespace survival;

namespace {

std::string error_of(const std::filesystem::path& p, ExistingOutput policy) {
  try {
    (void)OutputFolder::open(p, policy);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("OutputFolder: a new folder is created with its parents; an empty one is used", "[output_folder]") {
  const embevo_test::ScratchDir dir("out-new");
  const auto p = dir.path / "a" / "b";
  {
    const OutputFolder out = OutputFolder::open(p, ExistingOutput::refuse);
    CHECK(std::filesystem::is_directory(p));
    CHECK(out.path() == p);
    CHECK(std::filesystem::is_directory(out.subfolder("populations")));
  }
  std::filesystem::remove(p / "populations");
  CHECK_NOTHROW(OutputFolder::open(p, ExistingOutput::refuse));
}

TEST_CASE("OutputFolder: a folder that holds files is refused, naming what it holds", "[output_folder]") {
  const embevo_test::ScratchDir dir("out-refuse");
  (void)dir.file("config.json", "{}");
  (void)dir.file("generations.csv", "run\n");
  const std::string m = error_of(dir.path, ExistingOutput::refuse);
  CHECK_THAT(m, Catch::StartsWith(dir.path.string() + ": expected a new or empty output folder, but it holds "
                                                       "config.json, generations.csv;") &&
                    Catch::Contains("--force"));
  CHECK(std::filesystem::exists(dir.path / "config.json"));  // untouched
  SECTION("--force empties a folder of embevo outputs") {
    std::filesystem::create_directory(dir.path / "populations");
    (void)dir.file("populations/embodied_run000_gen0001.json", "{}");
    std::filesystem::create_directory(dir.path / "runs");
    (void)dir.file("runs/embodied_run000.csv", "run\n");
    (void)dir.file("runs/embodied_run000.json", "{}");
    std::filesystem::create_directory(dir.path / "checkpoints");  // a job killed with --checkpoint-every
    (void)dir.file("checkpoints/embodied_run001.ckpt", "embevo-checkpoint\n");
    (void)dir.file("summary.json.tmp.99999999.0", "");
    {
      const OutputFolder out = OutputFolder::open(dir.path, ExistingOutput::replace);
      CHECK(std::filesystem::is_empty(dir.path));
    }
  }
  SECTION("--force refuses a folder with anything else in it, and leaves it alone") {
    (void)dir.file("notes.txt", "mine");
    CHECK_THAT(error_of(dir.path, ExistingOutput::replace),
               Catch::Contains("expected a folder of embevo outputs for --force to empty, but it holds \"notes.txt\""));
    std::filesystem::create_directory(dir.path / "populations");
    std::filesystem::remove(dir.path / "notes.txt");
    (void)dir.file("populations/keep.txt", "mine");
    CHECK_THAT(error_of(dir.path, ExistingOutput::replace), Catch::Contains("\"populations/keep.txt\""));
    std::filesystem::remove(dir.path / "populations/keep.txt");
    std::filesystem::create_directory(dir.path / "runs");
    (void)dir.file("runs/notes.md", "mine");
    CHECK_THAT(error_of(dir.path, ExistingOutput::replace), Catch::Contains("\"runs/notes.md\""));
    std::filesystem::remove(dir.path / "runs/notes.md");
    std::filesystem::create_directory(dir.path / "checkpoints");
    (void)dir.file("checkpoints/state.bin", "mine");
    CHECK_THAT(error_of(dir.path, ExistingOutput::replace), Catch::Contains("\"checkpoints/state.bin\""));
    CHECK(std::filesystem::exists(dir.path / "config.json"));
  }
}

TEST_CASE("OutputFolder: not a folder, an empty name", "[output_folder]") {
  const embevo_test::ScratchDir dir("out-file");
  const std::string file = dir.file("plain", "x");
  CHECK_THAT(error_of(file, ExistingOutput::replace),
             Catch::EndsWith("exists and is not a folder, expected a folder for --out"));
  CHECK_THAT(error_of("", ExistingOutput::refuse), Catch::Contains("--out: expected a folder name"));
  CHECK_THROWS_AS(OutputFolder::open(std::filesystem::path(file) / "below", ExistingOutput::refuse), OutputError);
}

TEST_CASE("OutputFolder: one job at a time per folder; readers wait for the writer", "[output_folder]") {
  const embevo_test::ScratchDir dir("out-lock");
  const auto p = dir.path / "job";
  const OutputFolder first = OutputFolder::open(p, ExistingOutput::refuse);
  // Another process (the lock is per open folder, so a child process sees it as another job).
  const pid_t child = ::fork();
  if (child == 0) {
    int code = 3;
    try {
      (void)OutputFolder::open(p, ExistingOutput::replace);
      code = 0;
    } catch (const InputError& e) {
      code = std::string(e.what()).find("another program holds it") != std::string::npos ? 1 : 2;
    } catch (...) {
    }
    try {
      const FolderReadLock reading(p);
      code += 10;
    } catch (const InputError& e) {
      if (std::string(e.what()).find("still writing") == std::string::npos) code = 4;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
}

TEST_CASE("FolderReadLock: a missing folder or a file is refused", "[output_folder]") {
  const embevo_test::ScratchDir dir("read-lock");
  CHECK_THROWS_WITH(FolderReadLock(dir.path / "missing"),
                    Catch::EndsWith("expected a folder, but there is no such folder"));
  CHECK_THROWS_WITH(FolderReadLock(dir.file("f", "")), Catch::EndsWith("is not a folder, expected a folder"));
  CHECK_NOTHROW(FolderReadLock(dir.path));
}
