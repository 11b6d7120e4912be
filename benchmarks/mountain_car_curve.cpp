// Prints Mountain Car's learning curve (benchmarks/mountain_car.hpp) in exact mode and with trace cutoffs: the mean
// steps per episode over seeds, per block of episodes, the mean number of listed trace rows per step, and the
// wall-clock Sarsa steps per second of each setting (a rough figure; bench_mountain_car is the measurement).
// Usage: mountain_car_curve [seeds (default 10)] [episodes (default 200)] [one cutoff (default: 0, 1e-4, 1e-2)].
#include "mountain_car.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 10;
  const int episodes = argc > 2 ? std::atoi(argv[2]) : 200;
  if (seeds < 1 || episodes < 1) {
    std::fprintf(stderr, "mountain_car_curve: seeds and episodes must be >= 1\n");
    return 2;
  }
  std::vector<double> cutoffs{0.0, 1e-4, 1e-2};
  if (argc > 3) cutoffs = {std::atof(argv[3])};
  if (cutoffs.front() < 0.0) {
    std::fprintf(stderr, "mountain_car_curve: the cutoff must be >= 0\n");
    return 2;
  }
  const int block = episodes >= 100 ? 20 : 1;
  const auto coder = mountain_car::make_coder();
  std::printf("Mountain Car, Sarsa(lambda = 0.9), 10 tilings of 10 x 10, replacing traces with clearing, "
              "alpha = 0.5\n");
  std::printf("mean steps per episode over %d seeds, by blocks of %d episodes\n", seeds, block);
  for (const double cutoff : cutoffs) {
    std::vector<double> mean(static_cast<std::size_t>(episodes), 0.0);
    std::vector<double> sq(static_cast<std::size_t>(episodes), 0.0);
    double rows = 0.0;
    long long steps = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int s = 0; s < seeds; ++s) {
      auto learner = mountain_car::make_learner(coder, cutoff);
      embevo::Rng rng(embevo::derive_seed(2011, static_cast<std::uint64_t>(s)));
      for (int e = 0; e < episodes; ++e) {
        const int n = mountain_car::run_episode(learner, coder, rng, &rows);
        mean[static_cast<std::size_t>(e)] += n;
        sq[static_cast<std::size_t>(e)] += static_cast<double>(n) * n;
        steps += n;
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("\ncutoff %-6g  (%.2f M steps/s, %.0f trace rows per step on average)\n", cutoff,
                static_cast<double>(steps) / seconds / 1e6, rows / static_cast<double>(steps));
    std::printf("  episodes    mean steps   (s.e.)\n");
    for (int b = 0; b < episodes; b += block) {
      double m = 0.0;
      double q = 0.0;
      for (int e = b; e < b + block && e < episodes; ++e) {
        m += mean[static_cast<std::size_t>(e)];
        q += sq[static_cast<std::size_t>(e)];
      }
      const double count = static_cast<double>(seeds) * std::min(block, episodes - b);
      m /= count;
      const double var = q / count - m * m;
      std::printf("  %4d-%-4d  %10.1f   (%.1f)\n", b + 1, std::min(b + block, episodes), m,
                  std::sqrt(var > 0 ? var / count : 0.0));
    }
  }
  return 0;
}
