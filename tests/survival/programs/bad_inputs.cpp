// The six survival programs, run for real on bad input (tests/survival/programs.cmake adds this test with
// EMBEVO_PROGRAM_DIR, the programs' folder): a quarter of the generated bad command lines
// (tests/support/bad_command_lines.hpp; the in-process test runs them all), a sample of the generated malformed
// configs (tests/support/malformed_configs.hpp; tests/survival/config/config_file.cpp judges them all in process),
// and bad config files and folders.
// Each must end with exit code 2 and exactly one line on stderr, "PROGRAM: error: ...", naming the flag, file or
// key, and must leave nothing behind: the program runs in an empty folder, which must still be empty after.
#include "support/bad_command_lines.hpp"
#include "support/malformed_configs.hpp"
#include "support/scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Outcome {
  int exit_code = -1;  // -1: killed (a hang) or did not start
  std::string stderr_text;
};

std::string program_path(const std::string& program) {
  const char* dir = std::getenv("EMBEVO_PROGRAM_DIR");
  return std::string(dir != nullptr ? dir : ".") + "/" + program;
}

// Runs `program args` in `cwd` with stdout discarded; kills it after `timeout_s` seconds.
Outcome run(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& cwd,
            double timeout_s = 30.0) {
  Outcome o;
  int err[2];
  if (::pipe(err) != 0) return o;
  const std::string path = program_path(program);
  std::vector<std::string> all = {path};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(err[0]);
    ::dup2(err[1], 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(err[1]);
  const auto start = std::chrono::steady_clock::now();
  char buffer[4096];
  bool killed = false;
  for (;;) {
    pollfd p{err[0], POLLIN, 0};
    const double left = timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0) {
      ::kill(child, SIGKILL);
      killed = true;
      break;
    }
    if (::poll(&p, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
    const ::ssize_t n = ::read(err[0], buffer, sizeof buffer);
    if (n <= 0) break;
    o.stderr_text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(err[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  o.exit_code = !killed && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

// "" when the outcome is a proper rejection by `program` naming `names`, with nothing left in `cwd` but `keep`.
std::string judge(const std::string& program, const Outcome& o, const std::string& names,
                  const std::filesystem::path& cwd, std::size_t keep) {
  if (o.exit_code != 2) return "exit code " + std::to_string(o.exit_code) + " (expected 2): " + o.stderr_text;
  std::string line = o.stderr_text;
  if (line.empty() || line.back() != '\n') return "stderr does not end with a newline: " + line;
  line.pop_back();
  if (line.find('\n') != std::string::npos) return "more than one line on stderr: " + o.stderr_text;
  if (line.rfind(program + ": error: ", 0) != 0) return "not \"" + program + ": error: ...\": " + line;
  if (line.find(names) == std::string::npos) return "does not name " + names + ": " + line;
  if (line.find("expected") == std::string::npos) return "does not say what was expected: " + line;
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(cwd)) {
    (void)e;
    ++entries;
  }
  if (entries != keep) return "left " + std::to_string(entries - keep) + " entries behind: " + line;
  return "";
}

}  // namespace

TEST_CASE("programs: generated bad command lines exit 2 with one line and leave nothing", "[programs]") {
  const auto cases = embevo_test::bad_command_lines(7);
  const embevo_test::ScratchDir dir("programs-bad-cli");
  std::vector<std::string> failures;
  int ran = 0;
  for (std::size_t i = 0; i < cases.size(); i += 4) {
    const auto& c = cases[i];
    const Outcome o = run(c.program, c.args, dir.path);
    ++ran;
    const std::string problem = judge(c.program, o, c.names, dir.path, 0);
    if (!problem.empty()) {
      std::string line = c.program;
      for (const auto& a : c.args) line += " [" + survival::printable(a, 40) + "]";
      failures.push_back(line + ": " + problem);
    }
    std::filesystem::remove_all(dir.path);
    std::filesystem::create_directories(dir.path);
  }
  std::printf("programs: %d bad command lines run, %zu failures\n", ran, failures.size());
  for (const auto& f : failures) UNSCOPED_INFO(f);
  CHECK(failures.empty());
  CHECK(ran >= 200);
}

// A combination rule broken on a key that a model flag sets (evolution.generations, --generations) must be
// reported as the file's, also by the programs that have no such flag: the check for "was it set by a flag?" once
// asked CLI11 about --generations there, and the programs reported "--generations not found" instead.
TEST_CASE("programs: a bad combination on a key of a flag the program lacks names the file and the key",
          "[programs]") {
  const embevo_test::ScratchDir dir("programs-flagless-key");
  const std::string text =
      R"({"evolution": {"generations": 1000000, "agents_per_robot": 1000, "time_sharing_steps": 100000},)"
      R"( "run": {"runs": 10000}})";
  const std::vector<std::pair<std::string, std::vector<std::string>>> programs = {
      {"transfer",
       {"--config", "c.json", "--phase1", "1", "--phase2", "1", "--trials", "1", "--out", "out", "--quiet"}},
      {"bounds", {"--config", "c.json", "--lifetimes", "1", "--out", "out", "--quiet"}},
      {"scene", {"--config", "c.json", "--steps", "1", "--file", "scene.json"}},
  };
  for (const auto& [program, args] : programs) {
    (void)dir.file("c.json", text);
    const Outcome o = run(program, args, dir.path);
    INFO(program << ": " << o.stderr_text);
    CHECK(judge(program, o, "error: c.json: evolution.generations: ", dir.path, 1).empty());
    std::filesystem::remove_all(dir.path);
    std::filesystem::create_directories(dir.path);
  }
}

TEST_CASE("programs: a sample of the generated malformed configs exit 2 with one line naming the file and the key, "
          "and leave nothing", "[programs]") {
  const auto all = embevo_test::malformed_configs(20110419);
  std::vector<const embevo_test::Case*> must_reject;
  for (const auto& c : all) {
    if (c.expect == embevo_test::Expect::reject) must_reject.push_back(&c);
  }
  const embevo_test::ScratchDir dir("programs-malformed-configs");
  // The four programs that read a config, in turn; each case's own flaw must be what stops them.
  const std::vector<std::pair<std::string, std::vector<std::string>>> programs = {
      {"survival", {"--config", "c.json", "--generations", "1", "--out", "out", "--quiet"}},
      {"transfer",
       {"--config", "c.json", "--phase1", "1", "--phase2", "1", "--trials", "1", "--out", "out", "--quiet"}},
      {"bounds", {"--config", "c.json", "--lifetimes", "1", "--out", "out", "--quiet"}},
      {"scene", {"--config", "c.json", "--steps", "1", "--file", "scene.json"}},
  };
  std::vector<std::string> failures;
  int ran = 0;
  const std::size_t stride = 37;  // about 370 of the must-reject cases, spread over every kind
  for (std::size_t i = 0; i < must_reject.size(); i += stride) {
    const embevo_test::Case& c = *must_reject[i];
    (void)dir.file("c.json", c.text);
    const auto& [program, args] = programs[static_cast<std::size_t>(ran) % programs.size()];
    const Outcome o = run(program, args, dir.path);
    ++ran;
    std::string problem = judge(program, o, "error: c.json: ", dir.path, 1);
    if (problem.empty() && !c.keys.empty()) {
      bool named = false;
      for (const auto& k : c.keys) named = named || o.stderr_text.find(k) != std::string::npos;
      if (!named) problem = "does not name " + c.keys.front() + ": " + o.stderr_text;
    }
    if (!problem.empty()) {
      failures.push_back(program + " on " + c.kind + " " + survival::printable(c.text, 120) + ": " + problem);
    }
    std::filesystem::remove_all(dir.path);
    std::filesystem::create_directories(dir.path);
  }
  std::printf("programs: %d generated malformed configs run, %zu failures\n", ran, failures.size());
  for (std::size_t i = 0; i < failures.size() && i < 30; ++i) UNSCOPED_INFO(failures[i]);
  CHECK(failures.empty());
  CHECK(ran >= 300);
}

TEST_CASE("programs: bad config files, folders and outputs exit 2 with one line and leave nothing", "[programs]") {
  const embevo_test::ScratchDir dir("programs-bad-files");
  struct FileCase {
    std::string text;
    std::string names;
  };
  const std::vector<FileCase> configs = {
      {R"({"arena": {"capture_distance": 1}})", "arena.capture_distance"},
      {R"({"genotype": {"weight_init_stddev": 1e-320}})", "genotype.weight_init_stddev"},
      {R"({"evolution": {"initial_energy": 600}})",
       "evolution.initial_energy: expected at most evolution.max_energy (500)"},
      {R"({"learning": {"greedy_threshold": 0}})", "learning.greedy_threshold"},
      {R"({"robot": {"camera": [5, 0]}})", "robot.camera"},
      {R"({"robot": {"wheel_base": 10}})", "robot.wheel_base"},
      {R"({"arena": {"step_seconds": 1000}})", "arena.step_seconds"},
      {R"({"task": {"battery_reward": 1e300}})", "task.battery_reward"},
      {R"({"evolution": {"mutation_stddev": 1e300}})", "evolution.mutation_stddev"},
      {R"({"vision": {"angle_noise_sd_deg": 5e-324}})", "vision.angle_noise_sd_deg"},
      {R"({"vision": {"edge_range": 2}})", "vision.battery_range"},
      {R"({"robots": 1e400})", "robots"},
      {R"({"learning": {"angle_centres": 33}})", "learning.angle_centres"},
      {R"({"robots": 2, "robots": 3})", "robots: duplicate key"},
      {"{\"learning\": {\"traces\": \"\xff\"}}", "learning.traces"},
      {std::string(100000, '[') + std::string(100000, ']'), "levels of nesting"},
      {"{\"evolution\": {\"generations\": 12", "expected valid JSON"},
      {"", "the file is empty"},
  };
  std::vector<std::string> failures;
  const auto check = [&](const std::string& program, std::vector<std::string> args, const std::string& names,
                         std::size_t keep) {
    const Outcome o = run(program, args, dir.path);
    const std::string problem = judge(program, o, names, dir.path, keep);
    if (!problem.empty()) {
      std::string line = program;
      for (const auto& a : args) line += " " + survival::printable(a, 40);
      failures.push_back(line + ": " + problem);
    }
  };
  for (std::size_t i = 0; i < configs.size(); ++i) {
    (void)dir.file("c.json", configs[i].text);
    check("survival", {"--config", "c.json", "--generations", "1", "--out", "out", "--quiet"}, configs[i].names, 1);
    check("transfer",
          {"--config", "c.json", "--phase1", "1", "--phase2", "1", "--trials", "1", "--out", "out", "--quiet"},
          configs[i].names, 1);
    check("scene", {"--config", "c.json", "--steps", "1", "--file", "scene.json"}, configs[i].names, 1);
    check("bounds", {"--config", "c.json", "--lifetimes", "1", "--out", "out", "--quiet"}, configs[i].names, 1);
  }
  std::filesystem::remove(dir.path / "c.json");
  // Files that are not config files.
  ::mkfifo((dir.path / "fifo").c_str(), 0600);
  check("survival", {"--config", "fifo"}, "fifo: is not a regular file", 1);
  check("survival", {"--config", "/dev/zero"}, "/dev/zero: is not a regular file", 1);
  check("survival", {"--config", "."}, ".: is a folder", 1);
  check("survival", {"--config", "missing.json"}, "missing.json: expected a config file, but there is no such file", 1);
  (void)dir.file("big.json", std::string(3 << 20, ' '));
  check("survival", {"--config", "big.json"}, "big.json: expected a config file of at most 1 MiB", 2);
  std::filesystem::remove(dir.path / "big.json");
  std::filesystem::remove(dir.path / "fifo");
  // A non-empty --out is refused and left alone; --force refuses a folder that holds other files.
  std::filesystem::create_directory(dir.path / "used");
  (void)dir.file("used/config.json", "{}");
  check("survival", {"--generations", "1", "--agents", "1", "--out", "used"},
        "used: expected a new or empty output folder", 1);
  check("bounds", {"--lifetimes", "1", "--out", "used"}, "used: expected a new or empty output folder", 1);
  check("transfer", {"--phase1", "1", "--phase2", "1", "--trials", "1", "--agents", "2", "--out", "used"},
        "used: expected a new or empty output folder", 1);
  (void)dir.file("used/notes.txt", "mine");
  check("survival", {"--generations", "1", "--agents", "1", "--out", "used", "--force"}, "notes.txt", 1);
  CHECK(std::filesystem::exists(dir.path / "used" / "notes.txt"));
  CHECK(std::filesystem::exists(dir.path / "used" / "config.json"));
  std::filesystem::remove_all(dir.path / "used");
  // --out naming a file; scene's --file that exists; analyze of a folder that is not a run.
  (void)dir.file("plain", "x");
  check("survival", {"--generations", "1", "--out", "plain"}, "plain: exists and is not a folder", 1);
  check("scene", {"--steps", "1", "--file", "plain"}, "plain: expected a new --file, but it exists; add --force", 1);
  check("analyze", {"plain"}, "plain: is not a folder", 1);
  check("analyze", {"no_such_run"}, "no_such_run: expected a folder, but there is no such folder", 1);
  std::filesystem::create_directory(dir.path / "run");
  check("analyze", {"run"}, "run/config.json: expected a config file, but there is no such file", 2);
  check("learning_curves", {"--population", "plain"}, "plain: expected valid JSON", 2);
  for (const auto& f : failures) UNSCOPED_INFO(f);
  CHECK(failures.empty());
}
