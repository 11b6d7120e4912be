// bounds: how many captures and matings per lifetime the survival arena allows at all, under hand-written
// controllers (bounds/controllers.hpp) instead of learners: every robot runs the same controller for one
// lifetime (N_ts x T_ts = 1200 steps), from fresh arenas. Run it with the --config of a model variant to see
// what that reading permits (docs/RESULTS.md, "Bounds"). Writes bounds.csv (one row per controller, lifetime
// and robot) and bounds_summary.json into --out, and prints the table.
#include "survival/bounds/controlled_lifetime.hpp"
#include "survival/bounds/controllers.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/input/read_file.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"

#include <embevo/random/xoshiro256.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return survival::run_program("bounds", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("bounds", survival::program_description("bounds"));
    survival::define_program("bounds", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    const survival::SurvivalConfig config = cli.resolve();
    const int lifetimes = o.lifetimes;
    std::vector<std::string> names;
    for (const auto& c : survival::bounds::kControllers) names.emplace_back(c.name);
    if (cli.given("--controllers")) names = split(o.controllers);  // each name checked by the option
    std::vector<survival::bounds::AnyController> controllers;
    for (const auto& n : names) controllers.push_back(survival::bounds::make_controller(n, config.task));
    (void)survival::Arena(survival::arena_setup(config), 0);  // the whole arena configuration, before any output
    const survival::OutputFolder out = survival::OutputFolder::open(cli.out(), cli.existing_output());
    state.started = true;
    const int steps = config.evolution.num_time_sharings * config.evolution.time_sharing_steps;

    // tallies[controller][lifetime] = per robot
    std::vector<std::vector<std::vector<survival::bounds::RobotTally>>> tallies(
        controllers.size(),
        std::vector<std::vector<survival::bounds::RobotTally>>(static_cast<std::size_t>(lifetimes)));
    const std::size_t jobs = controllers.size() * static_cast<std::size_t>(lifetimes);
    std::atomic<std::size_t> next{0};
    std::mutex lock;
    std::exception_ptr failure;
    auto worker = [&]() {
      for (std::size_t j = next.fetch_add(1); j < jobs; j = next.fetch_add(1)) {
        const std::size_t c = j / static_cast<std::size_t>(lifetimes);
        const std::size_t l = j % static_cast<std::size_t>(lifetimes);
        try {
          tallies[c][l] = survival::bounds::controlled_lifetime(
              config, controllers[c], steps, survival::lifetime_seed(config.run.seed, static_cast<int>(l)));
        } catch (...) {
          std::lock_guard<std::mutex> guard(lock);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    const auto threads = static_cast<std::size_t>(std::max(1, config.run.threads));
    for (std::size_t t = 0; t < std::min(threads, jobs); ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);

    std::string csv = "controller,lifetime,robot,captures,matings,steps_alive,blocked_moves\n";
    nlohmann::ordered_json summary;
    summary["program"] = "bounds";
    summary["lifetimes"] = lifetimes;
    summary["steps"] = steps;
    summary["master_seed"] = config.run.seed;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    if (!cli.quiet()) {
      std::printf("%-22s %10s %10s %10s %10s\n", "controller", "captures", "matings", "alive", "blocked");
    }
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      double captures = 0, captures2 = 0, matings = 0, alive = 0, blocked = 0, moves = 0;
      double n = 0;
      for (std::size_t l = 0; l < tallies[c].size(); ++l) {
        for (std::size_t r = 0; r < tallies[c][l].size(); ++r) {
          const auto& t = tallies[c][l][r];
          char line[160];
          std::snprintf(line, sizeof line, "%s,%zu,%zu,%d,%d,%d,%d\n", names[c].c_str(), l, r, t.captures, t.matings,
                        t.steps_alive, t.blocked_moves);
          csv += line;
          captures += t.captures;
          captures2 += static_cast<double>(t.captures) * t.captures;
          matings += t.matings;
          alive += t.steps_alive == steps ? 1 : 0;
          blocked += t.blocked_moves;
          moves += t.steps_alive;
          n += 1;
        }
      }
      const double mean = captures / n;
      const double sd = std::sqrt(std::max(0.0, captures2 / n - mean * mean));
      rows.push_back({{"controller", names[c]},
                      {"captures_per_lifetime", mean},
                      {"captures_std", sd},
                      {"matings_per_lifetime", matings / n},
                      {"survived_fraction", alive / n},
                      {"blocked_move_fraction", moves > 0 ? blocked / moves : 0.0}});
      if (!cli.quiet()) {
        std::printf("%-22s %10.2f %10.2f %10.2f %10.3f\n", names[c].c_str(), mean, matings / n, alive / n,
                    moves > 0 ? blocked / moves : 0.0);
      }
    }
    summary["controllers"] = rows;
    survival::write_file_atomically(out / "bounds.csv", csv);
    survival::write_file_atomically(out / "bounds_summary.json", summary.dump(2) + "\n");
    return 0;
  });
}
