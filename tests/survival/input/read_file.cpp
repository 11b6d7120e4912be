// read_input_file (examples/survival/input/read_file.hpp): whole files, and one line naming the file for every
// way a file can fail to be one: missing, a folder, a FIFO, a device, too large, unreadable.
#include "survival/input/read_file.hpp"

#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

using survival::InputError;
using survival::read_input_file;

namespace {

std::string error_of(const std::filesystem::path& p, std::size_t limit = survival::kMaxInputFileBytes) {
  try {
    (void)read_input_file(p, "config file", limit);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("read_input_file: a regular file, whole, whatever its bytes", "[read_file]") {
  const embevo_test::ScratchDir dir("read-file");
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  bytes += std::string(200000, 'z');  // more than one read() buffer
  CHECK(read_input_file(dir.file("binary.bin", bytes)) == bytes);
  CHECK(read_input_file(dir.file("empty.json", "")).empty());
}

TEST_CASE("read_input_file: every failure is one line that names the file", "[read_file]") {
  const embevo_test::ScratchDir dir("read-file-errors");
  SECTION("missing") {
    const auto p = dir.path / "no_such.json";
    const std::string m = error_of(p);
    CHECK(one_line(m));
    CHECK_THAT(m, Catch::StartsWith(p.string()) &&
                      Catch::Contains("expected a config file, but there is no such file"));
  }
  SECTION("a folder") {
    const std::string m = error_of(dir.path);
    CHECK_THAT(m, Catch::StartsWith(dir.path.string()) && Catch::Contains("is a folder, expected a config file"));
  }
  SECTION("a FIFO: refused at once, never waited on") {
    const auto p = dir.path / "fifo";
    REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
    const auto start = std::chrono::steady_clock::now();
    const std::string m = error_of(p);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
    CHECK_THAT(m, Catch::StartsWith(p.string()) && Catch::Contains("not a regular file"));
  }
  SECTION("an endless device") {
    CHECK_THAT(error_of("/dev/zero"), Catch::StartsWith("/dev/zero: is not a regular file"));
    CHECK_THAT(error_of("/dev/urandom"), Catch::Contains("not a regular file"));
  }
  SECTION("larger than the limit, before reading it") {
    const std::string p = dir.file("big.json", std::string(5000, ' '));
    CHECK_THAT(error_of(p, 4096),
               Catch::StartsWith(p) &&
                   Catch::Contains("expected a config file of at most 4096 bytes, got a larger one"));
    CHECK(read_input_file(p, "file", 5000).size() == 5000);  // the limit itself is allowed
  }
  SECTION("a file whose size the system does not know (procfs) is still bounded") {
    // /proc files report size 0 but have content: the limit applies to what is read.
    CHECK_THAT(error_of("/proc/self/maps", 16), Catch::Contains("of at most 16 bytes, got a larger one"));
  }
  SECTION("a read error") {
    // /proc/self/mem is a regular file whose read at offset 0 fails (nothing is mapped there): EIO.
    const std::string m = error_of("/proc/self/mem");
    CHECK(one_line(m));
    CHECK_THAT(m, Catch::StartsWith("/proc/self/mem: expected a readable config file, reading it failed"));
  }
  SECTION("unreadable for lack of permission") {
    const std::string p = dir.file("secret.json", "{}");
    REQUIRE(::chmod(p.c_str(), 0) == 0);
    if (::geteuid() == 0) {
      SUCCEED("running as root: permissions do not apply (the read error above covers the path)");
    } else {
      CHECK_THAT(error_of(p), Catch::StartsWith(p) && Catch::Contains("cannot open it"));
    }
  }
  SECTION("an empty name, and a name with control characters shown escaped") {
    CHECK_THAT(error_of(""), Catch::Contains("expected a config file name, got an empty string"));
    const std::string m = error_of(dir.path / "bad\nname\x01.json");
    CHECK(one_line(m));
    CHECK_THAT(m, Catch::Contains("bad\\nname\\x01.json"));
  }
}
