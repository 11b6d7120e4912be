// learning_curves: the within-lifetime learning of fixed, evolved genotypes (docs/RESULTS.md, "Learning within a
// lifetime"). From a saved population (populations/*.json of a survival run), trial k puts agent k mod N_va of
// every subpopulation into its robot for one continuous lifetime (N_ts x T_ts steps, Theta = 0 at the start,
// no evolution, embevo::evaluate_lifetime), in a fresh arena; the captures and matings are counted per bin of
// steps. Run it with the --config the population evolved under (its config.json), or with another reading to
// see how the same genotypes learn there. Writes learning_curve.csv and prints it.
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/preflight.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/input/population_file.hpp"
#include "survival/input/read_file.hpp"
#include "survival/output/atomic_file.hpp"
#include "survival/output/output_folder.hpp"
#include "survival/task/survival_world.hpp"

#include <embevo/evolution/genotype.hpp>
#include <embevo/evolution/lifetime_evaluation.hpp>
#include <embevo/random/xoshiro256.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Bins {
  std::vector<double> captures;
  std::vector<double> matings;
  std::vector<double> controlled;  // robot-steps under a live agent
};

}  // namespace

int main(int argc, char** argv) {
  return survival::run_program("learning_curves", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("learning_curves", survival::program_description("learning_curves"));
    survival::define_program("learning_curves", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    const survival::SurvivalConfig config = cli.resolve();
    const std::string population = o.population;
    const int trials = o.trials;
    const int bin = o.bin;
    const auto layout = survival::paper_genotype_layout(config.genotype);
    const survival::PopulationFile file = survival::read_population_file(population, layout);
    const int robots = config.robots;
    if (file.genotypes.size() % static_cast<std::size_t>(robots) != 0) {
      throw survival::InputError(survival::printable(population, 300) + ": expected a multiple of robots = " +
                                 std::to_string(robots) + " genotypes (a subpopulation per robot), got " +
                                 std::to_string(file.genotypes.size()));
    }
    const int per_robot = static_cast<int>(file.genotypes.size()) / robots;
    const int steps = config.evolution.num_time_sharings * config.evolution.time_sharing_steps;
    const int bins = (steps + bin - 1) / bin;
    survival::check_runnable(config);  // the whole configuration, before any work
    const survival::OutputFolder out = survival::OutputFolder::open(cli.out(), cli.existing_output());
    state.started = true;

    std::vector<Bins> per_trial(static_cast<std::size_t>(trials));
    std::atomic<int> next{0};
    std::mutex lock;
    std::exception_ptr failure;
    auto worker = [&]() {
      for (int k = next.fetch_add(1); k < trials; k = next.fetch_add(1)) {
        try {
          std::vector<embevo::Genotype> genotypes;
          for (int r = 0; r < robots; ++r) {
            genotypes.push_back(file.genotypes[static_cast<std::size_t>(r * per_robot + k % per_robot)]);
          }
          survival::SurvivalWorld world(config, layout, survival::lifetime_seed(config.run.seed, k));
          Bins b{std::vector<double>(static_cast<std::size_t>(bins)),
                 std::vector<double>(static_cast<std::size_t>(bins)),
                 std::vector<double>(static_cast<std::size_t>(bins))};
          embevo::evaluate_lifetime(world, std::span<const embevo::Genotype>(genotypes),
                                    {steps, config.evolution.initial_energy, config.evolution.max_energy},
                                    [&](int t, auto slots) {
                                      const auto i = static_cast<std::size_t>(t / bin);
                                      for (const auto& s : slots) {
                                        if (s.agent == nullptr) continue;
                                        b.captures[i] += s.outcome.task_events;
                                        b.matings[i] += s.outcome.mating_partner >= 0 ? 1 : 0;
                                        b.controlled[i] += 1;
                                      }
                                    });
          per_trial[static_cast<std::size_t>(k)] = std::move(b);
        } catch (...) {
          std::lock_guard<std::mutex> guard(lock);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min(std::max(1, config.run.threads), trials); ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);

    // Per bin: captures and matings per robot and per `bin` steps of control, mean over trials +- standard error.
    std::string csv = "bin_start,bin_end,captures_per_bin,captures_se,matings_per_bin,matings_se,alive_fraction\n";
    if (!cli.quiet()) std::printf("%10s %18s %18s %8s\n", "steps", "captures/bin", "matings/bin", "alive");
    for (int i = 0; i < bins; ++i) {
      const auto bi = static_cast<std::size_t>(i);
      const int width = std::min(bin, steps - i * bin);
      double c = 0, c2 = 0, m = 0, m2 = 0, alive = 0;
      for (const Bins& b : per_trial) {
        // Rates per robot-bin of control: a robot that died mid-bin counts for its steps only.
        const double control = b.controlled[bi];
        const double cr = control > 0 ? b.captures[bi] * width / control : 0.0;
        const double mr = control > 0 ? b.matings[bi] * width / control : 0.0;
        c += cr;
        c2 += cr * cr;
        m += mr;
        m2 += mr * mr;
        alive += control / (static_cast<double>(robots) * width);
      }
      const double n = trials;
      const auto se = [n](double sum, double sum2) {
        return n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1)) / n) : 0.0;
      };
      char line[200];
      std::snprintf(line, sizeof line, "%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g\n", i * bin, i * bin + width, c / n, se(c, c2),
                    m / n, se(m, m2), alive / n);
      csv += line;
      if (!cli.quiet()) {
        std::printf("%4d-%-5d %9.2f ± %5.2f %9.2f ± %5.2f %8.3f\n", i * bin, i * bin + width, c / n, se(c, c2), m / n,
                    se(m, m2), alive / n);
      }
    }
    survival::write_file_atomically(out / "learning_curve.csv", csv);
    return 0;
  });
}
