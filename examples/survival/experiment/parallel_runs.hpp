// Runs independent evolutionary runs on a pool of threads. Each run depends only on its own seed, and results
// are returned in (selection, run) order, so every output is byte-identical whatever the thread count.
// A progress line on stderr (runs done, generation, rate, ETA, current mean reproductive matings) is drawn
// only when stderr is a terminal and not --quiet.
#pragma once

#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace survival {

struct RunJob {
  SurvivalConfig config;  // with its selection set
  int run = 0;
  EvolutionReplay* replay = nullptr;  // records a stretch of this run (replay/), or nullptr
  std::string folder;                 // where its files go, inside the output folder ("": the folder itself)
};

inline std::vector<RunJob> make_jobs(const SurvivalConfig& base, const std::vector<std::string>& selections) {
  std::vector<RunJob> jobs;
  for (const auto& s : selections) {
    SurvivalConfig c = base;
    c.evolution.selection = embevo::selection_scheme_from_name(s);
    for (int run = 0; run < base.run.runs; ++run) jobs.push_back({c, run, nullptr, ""});
  }
  return jobs;
}

namespace detail {

inline std::string format_duration(double seconds) {
  if (!(seconds >= 0.0) || seconds > 1e7) return "--";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", s);
  }
  return buf;
}

}  // namespace detail

// A run's checkpoints (RunCheckpoints: how often, where they go, the state to resume from), asked for as the
// run starts on its thread.
using CheckpointsFor = std::function<RunCheckpoints(const RunJob&)>;

// Runs every job; `on_done(job, result)` is called (under a lock, in completion order) as each run finishes,
// e.g. to write its files. Returns the results in job order; with `keep_results` false, empty results instead
// (a caller that wrote each run's files in on_done need not hold thousands of runs' populations in memory).
// With `checkpoints_for`, each run checkpoints (and resumes) as it says.
inline std::vector<RunResult> run_jobs(const std::vector<RunJob>& jobs, int threads, bool quiet,
                                       const std::function<void(const RunJob&, const RunResult&)>& on_done,
                                       bool keep_results = true, const CheckpointsFor& checkpoints_for = {}) {
  const std::size_t n = jobs.size();
  std::vector<RunResult> results(n);
  std::vector<std::unique_ptr<RunProgress>> progress;
  for (std::size_t i = 0; i < n; ++i) progress.push_back(std::make_unique<RunProgress>());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex lock;
  std::exception_ptr failure;

  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        RunCheckpoints checkpoints;
        if (checkpoints_for) checkpoints = checkpoints_for(jobs[i]);
        RunResult r = run_evolution(jobs[i].config, jobs[i].run, progress[i].get(), {}, jobs[i].replay,
                                    checkpoints_for ? &checkpoints : nullptr);
        std::lock_guard<std::mutex> guard(lock);
        if (on_done) on_done(jobs[i], r);
        if (keep_results) results[i] = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock);
        if (!failure) failure = std::current_exception();
        next.store(n);
      }
      done.fetch_add(1);
    }
  };

  const bool draw = !quiet && isatty(STDERR_FILENO) == 1;
  std::mutex wake_lock;
  std::condition_variable wake;
  bool finished = false;
  std::thread monitor;
  const auto start = std::chrono::steady_clock::now();
  if (draw) {
    monitor = std::thread([&]() {
      std::int64_t total_steps = 0;
      for (const auto& j : jobs) {
        total_steps += static_cast<std::int64_t>(j.config.evolution.generations) * j.config.robots *
                       j.config.evolution.num_virtual_agents * j.config.evolution.num_time_sharings *
                       j.config.evolution.time_sharing_steps;
      }
      std::unique_lock<std::mutex> guard(wake_lock);
      while (!wake.wait_for(guard, std::chrono::milliseconds(500), [&] { return finished; })) {
        std::int64_t steps = 0;
        int generation = 0;
        double repro = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const std::int64_t s = progress[i]->agent_steps.load(std::memory_order_relaxed);
          steps += s;
          if (s > 0 && i >= done.load()) {
            generation = progress[i]->generation.load(std::memory_order_relaxed);
            repro = progress[i]->reproductive_matings.load(std::memory_order_relaxed);
          }
        }
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double rate = elapsed > 0 ? static_cast<double>(steps) / elapsed : 0.0;
        const double eta = rate > 0 ? static_cast<double>(total_steps - steps) / rate : -1.0;
        std::fprintf(stderr, "\r\033[Kruns %zu/%zu  gen %d  %.2f M agent-steps/s  ETA %s  repro matings %.2f",
                     done.load(), n, generation, rate / 1e6, detail::format_duration(eta).c_str(), repro);
        std::fflush(stderr);
      }
      std::fprintf(stderr, "\r\033[K");
      std::fflush(stderr);
    });
  }

  const int pool = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> workers;
  for (int t = 0; t < pool; ++t) workers.emplace_back(worker);
  for (auto& w : workers) w.join();
  if (draw) {
    {
      std::lock_guard<std::mutex> guard(wake_lock);
      finished = true;
    }
    wake.notify_all();
    monitor.join();
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace survival
