// The compute threads of one survival_mpi rank (mpi_runs.hpp, docs/CLUSTER.md), apart from MPI so that they can
// be tested without it: runs assigned to the rank go to its threads; finished runs and, on ranks other than 0,
// the runs' checkpoints wait in queues for the rank's main thread, the only one that talks to MPI.
#pragma once

#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/run_message.hpp"
#include "survival/task/genotype_layout.hpp"

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace survival::mpi {

// A run's checkpoint made on some rank (RunCheckpoints, evolution_run.hpp), on its way to rank 0's folder.
struct SavedCheckpoint {
  int index = 0;  // the run's index in the run list
  int generation = 0;
  std::string state;
};

// A rank's compute threads: each takes a run index assigned to the rank (with the state it resumes from), runs it
// and leaves its files. Every `checkpoint_every` generations a run's state goes to `save` from the run's thread
// (rank 0 writes the file itself) or, without `save`, into a queue the rank's main thread sends to rank 0.
class RankWorkers {
 public:
  RankWorkers(const std::vector<RunJob>& runs, int threads, int checkpoint_every = 0,
              std::function<void(const SavedCheckpoint&)> save = {})
      : runs_(runs), idle_(threads), checkpoint_every_(checkpoint_every), save_(std::move(save)) {
    for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { work(); });
  }
  RankWorkers(const RankWorkers&) = delete;
  RankWorkers& operator=(const RankWorkers&) = delete;
  ~RankWorkers() {
    {
      std::lock_guard<std::mutex> guard(lock_);
      closed_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  // Threads with nothing to do and nothing waiting for them.
  [[nodiscard]] int free_threads() {
    std::lock_guard<std::mutex> guard(lock_);
    return idle_ - static_cast<int>(assigned_.size());
  }
  [[nodiscard]] bool busy() {
    std::lock_guard<std::mutex> guard(lock_);
    return idle_ < static_cast<int>(threads_.size()) || !assigned_.empty() || !done_.empty() || !saved_.empty();
  }
  void assign(int index, std::string resume = {}) {
    {
      std::lock_guard<std::mutex> guard(lock_);
      assigned_.push_back({index, std::move(resume)});
    }
    wake_.notify_one();
  }
  // A checkpoint to send, if any (queued only without `save`).
  bool take_checkpoint(SavedCheckpoint& out) {
    std::lock_guard<std::mutex> guard(lock_);
    if (saved_.empty()) return false;
    out = std::move(saved_.front());
    saved_.pop_front();
    return true;
  }
  // A finished run, if any, but only once no checkpoint waits in the queue; rethrows a run's failure. A run's
  // checkpoints are queued before it finishes, so a caller that sends what take_checkpoint gives before it asks
  // again sends every checkpoint of a run before the run's files. Without the wait, a checkpoint queued between
  // the caller's two calls would follow its run's files, and rank 0, which stops receiving once every run's
  // files are in, would never take it: the sender's MPI_Send then blocks for ever (it did: survival_mpi hung
  // after all runs were written, in a test with --checkpoint-every 1).
  bool take(FinishedRun& out) {
    std::lock_guard<std::mutex> guard(lock_);
    if (failure_) std::rethrow_exception(failure_);
    if (done_.empty() || !saved_.empty()) return false;
    out = std::move(done_.front());
    done_.pop_front();
    return true;
  }

 private:
  void work() {
    for (;;) {
      int index = -1;
      RunCheckpoints checkpoints;
      {
        std::unique_lock<std::mutex> guard(lock_);
        wake_.wait(guard, [&] { return closed_ || !assigned_.empty(); });
        if (assigned_.empty()) return;
        index = assigned_.front().first;
        checkpoints.resume = std::move(assigned_.front().second);
        assigned_.pop_front();
        --idle_;
      }
      checkpoints.every = checkpoint_every_;
      checkpoints.save = [&](int generation, const std::string& state) {
        if (save_) {
          save_({index, generation, state});
          return;
        }
        std::lock_guard<std::mutex> guard(lock_);
        saved_.push_back({index, generation, state});
      };
      FinishedRun finished;
      std::exception_ptr failure;
      try {
        const RunJob& job = runs_.at(static_cast<std::size_t>(index));
        const RunResult r = run_evolution(job.config, job.run, nullptr, {}, nullptr, &checkpoints);
        finished = {index, r.computed_agent_steps(), run_output_files(r, paper_genotype_layout(job.config.genotype))};
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> guard(lock_);
      ++idle_;
      if (failure && !failure_) failure_ = failure;
      if (!failure) done_.push_back(std::move(finished));
    }
  }

  const std::vector<RunJob>& runs_;
  std::mutex lock_;
  std::condition_variable wake_;
  std::deque<std::pair<int, std::string>> assigned_;  // (run index, the state it resumes from)
  std::deque<FinishedRun> done_;
  std::deque<SavedCheckpoint> saved_;
  std::exception_ptr failure_;
  int idle_;
  int checkpoint_every_;
  std::function<void(const SavedCheckpoint&)> save_;
  bool closed_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace survival::mpi
