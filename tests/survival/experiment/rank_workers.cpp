// The compute threads of one survival_mpi rank (examples/survival/experiment/rank_workers.hpp), without MPI:
// runs assigned to the threads finish with the files run_evolution gives, and a rank's main thread, taking what
// the queues hold, always gets a run's checkpoints before the run's files. That order is what lets rank 0 stop
// receiving once every run's files are in; a checkpoint behind its run's files once left a rank blocked in
// MPI_Send for ever.
//
// The runs: the paper's world, N_va = 3, 3 time-sharings of 50 steps, 4 generations (the tiny configuration of
// evolution_run.cpp), so that a run takes milliseconds; with checkpoints every generation, a run makes one after
// each generation but the last: 1, 2, 3.
#include "survival/experiment/rank_workers.hpp"

#include "survival/config/survival_config.hpp"
#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/task/genotype_layout.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace survival;
using survival::mpi::FinishedRun;
using survival::mpi::RankWorkers;
using survival::mpi::SavedCheckpoint;

namespace {

SurvivalConfig tiny_config() {
  SurvivalConfig c;
  c.evolution.num_virtual_agents = 3;
  c.evolution.num_time_sharings = 3;
  c.evolution.time_sharing_steps = 50;
  c.evolution.generations = 4;
  c.evolution.selection = embevo::SelectionScheme::embodied;
  c.run.seed = 7;
  return c;
}

// Waits (1 ms naps, at most a minute) until every thread of `workers` is idle with nothing assigned: the runs
// handed out have finished, and what they left is in the queues.
void wait_until_idle(RankWorkers& workers, int threads) {
  for (int k = 0; k < 60000 && workers.free_threads() < threads; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(workers.free_threads() == threads);
}

}  // namespace

TEST_CASE("RankWorkers: a finished run is handed over only after every checkpoint queued before it",
          "[rank_workers]") {
  const auto jobs = make_jobs(tiny_config(), {"embodied"});
  REQUIRE(jobs.size() == 1);
  RankWorkers workers(jobs, 1, 1);  // one thread, checkpoints every generation, queued (no save)
  workers.assign(0);
  wait_until_idle(workers, 1);
  CHECK(workers.busy());  // the queues are not empty

  // The run is done and its checkpoints wait: the run itself is not handed over yet.
  FinishedRun run;
  CHECK_FALSE(workers.take(run));
  std::vector<int> generations;
  SavedCheckpoint checkpoint;
  while (workers.take_checkpoint(checkpoint)) {
    CHECK(checkpoint.index == 0);
    CHECK_FALSE(checkpoint.state.empty());
    generations.push_back(checkpoint.generation);
  }
  CHECK(generations == std::vector<int>{1, 2, 3});
  REQUIRE(workers.take(run));
  CHECK(run.index == 0);
  CHECK_FALSE(workers.take(run));
  CHECK_FALSE(workers.busy());

  // Its files are the run's own: those run_evolution gives for run 0 (by path: the contents hold the wall
  // time), and it computed all of its agent-steps.
  const RunResult whole = run_evolution(jobs[0].config, 0);
  CHECK(run.agent_steps == whole.agent_steps);
  const auto expected = run_output_files(whole, paper_genotype_layout(jobs[0].config.genotype));
  REQUIRE(run.files.size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(run.files[k].path == expected[k].path);
}

TEST_CASE("RankWorkers: with a save function the checkpoints go there, in order, and nothing waits for them",
          "[rank_workers]") {
  const auto jobs = make_jobs(tiny_config(), {"embodied"});
  std::mutex lock;
  std::vector<int> saved;
  RankWorkers workers(jobs, 1, 1, [&](const SavedCheckpoint& c) {
    std::lock_guard<std::mutex> guard(lock);
    CHECK(c.index == 0);
    saved.push_back(c.generation);
  });
  workers.assign(0);
  wait_until_idle(workers, 1);
  SavedCheckpoint checkpoint;
  CHECK_FALSE(workers.take_checkpoint(checkpoint));
  FinishedRun run;
  CHECK(workers.take(run));
  std::lock_guard<std::mutex> guard(lock);
  CHECK(saved == std::vector<int>{1, 2, 3});
}

TEST_CASE("RankWorkers: two threads run two runs; a run's failure reaches the main thread", "[rank_workers]") {
  SurvivalConfig c = tiny_config();
  c.run.runs = 2;
  const auto jobs = make_jobs(c, {"embodied"});
  REQUIRE(jobs.size() == 2);
  {
    RankWorkers workers(jobs, 2);
    CHECK(workers.free_threads() == 2);
    workers.assign(1);
    workers.assign(0);
    CHECK(workers.free_threads() == 0);
    wait_until_idle(workers, 2);
    std::vector<int> indices;
    FinishedRun run;
    while (workers.take(run)) indices.push_back(run.index);
    std::sort(indices.begin(), indices.end());
    CHECK(indices == std::vector<int>{0, 1});
  }
  SurvivalConfig bad = tiny_config();
  bad.evolution.initial_energy = 600.0;  // above E_max = 500: run_evolution throws
  const auto bad_jobs = make_jobs(bad, {"embodied"});
  RankWorkers workers(bad_jobs, 1);
  workers.assign(0);
  wait_until_idle(workers, 1);
  FinishedRun run;
  CHECK_THROWS_AS(workers.take(run), std::invalid_argument);
}
