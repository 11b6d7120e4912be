// survival_mpi's work queue (docs/CLUSTER.md): rank 0 holds the job's pending runs and hands them out one at a
// time to whichever rank has an idle thread (run lengths differ by 2x, so a static split would leave ranks
// waiting); each rank runs its runs on its own threads and sends every finished run's files to rank 0, which
// writes them as survival does. Only the calling (main) thread of a rank calls MPI (MPI_THREAD_FUNNELED), and
// it polls (MPI_Iprobe, 1 ms naps) instead of blocking, since Open MPI's blocking calls spin and would take a
// core from the compute threads.
#pragma once

#include "survival/experiment/evolution_run.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/run_message.hpp"
#include "survival/task/genotype_layout.hpp"

#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace survival::mpi {

enum Tag : int { kRequest = 1, kAssign = 2, kResult = 3 };

// A rank's compute threads: each takes a run index assigned to the rank, runs it and leaves its files.
class RankWorkers {
 public:
  RankWorkers(const std::vector<RunJob>& runs, int threads) : runs_(runs), idle_(threads) {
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
    return idle_ < static_cast<int>(threads_.size()) || !assigned_.empty() || !done_.empty();
  }
  void assign(int index) {
    {
      std::lock_guard<std::mutex> guard(lock_);
      assigned_.push_back(index);
    }
    wake_.notify_one();
  }
  // A finished run, if any; rethrows a run's failure.
  bool take(FinishedRun& out) {
    std::lock_guard<std::mutex> guard(lock_);
    if (failure_) std::rethrow_exception(failure_);
    if (done_.empty()) return false;
    out = std::move(done_.front());
    done_.pop_front();
    return true;
  }

 private:
  void work() {
    for (;;) {
      int index = -1;
      {
        std::unique_lock<std::mutex> guard(lock_);
        wake_.wait(guard, [&] { return closed_ || !assigned_.empty(); });
        if (assigned_.empty()) return;
        index = assigned_.front();
        assigned_.pop_front();
        --idle_;
      }
      FinishedRun finished;
      std::exception_ptr failure;
      try {
        const RunJob& job = runs_.at(static_cast<std::size_t>(index));
        const RunResult r = run_evolution(job.config, job.run);
        finished = {index, r.agent_steps, run_output_files(r, paper_genotype_layout(job.config.genotype))};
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
  std::deque<int> assigned_;
  std::deque<FinishedRun> done_;
  std::exception_ptr failure_;
  int idle_;
  bool closed_ = false;
  std::vector<std::thread> threads_;
};

inline void nap() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

inline void send_bytes(const std::string& bytes, int to, int tag) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("survival_mpi: a run's files exceed 2 GiB, more than one MPI message holds");
  }
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// Rank 0: hands out `pending` (indices into `runs`) to itself and to ranks 1..size-1, and gives every finished
// run's files to `write(run)`, in the order they arrive. Returns when all are written and every rank was told
// that no run is left.
template <class Write>
void coordinate(const std::vector<RunJob>& runs, const std::vector<int>& pending, int threads, int size, Write&& write) {
  RankWorkers local(runs, threads);
  std::size_t next = 0;
  std::size_t written = 0;
  int released = 0;  // ranks told that no run is left
  while (written < pending.size() || released < size - 1) {
    bool progressed = false;
    while (next < pending.size() && local.free_threads() > 0) local.assign(pending[next++]);
    FinishedRun run;
    while (local.take(run)) {
      write(run);
      ++written;
      progressed = true;
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag != 0) {
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::string bytes(static_cast<std::size_t>(count), '\0');
      MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (status.MPI_TAG == kRequest) {
        const int reply = next < pending.size() ? pending[next++] : -1;
        if (reply < 0) ++released;
        MPI_Send(&reply, 1, MPI_INT, status.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
      } else if (status.MPI_TAG == kResult) {
        write(unpack(bytes));
        ++written;
      }
      progressed = true;
    }
    if (!progressed) nap();
  }
}

// Ranks 1..size-1: asks rank 0 for a run whenever a thread is free, runs it, sends its files back; returns once
// rank 0 has no run left and every run of this rank has been sent.
inline void serve(const std::vector<RunJob>& runs, int threads) {
  RankWorkers local(runs, threads);
  bool more = true;
  for (;;) {
    bool progressed = false;
    while (more && local.free_threads() > 0) {
      const char nothing = 0;
      MPI_Send(&nothing, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
      int reply = -1;
      int flag = 0;
      MPI_Request request;
      MPI_Irecv(&reply, 1, MPI_INT, 0, kAssign, MPI_COMM_WORLD, &request);
      for (MPI_Test(&request, &flag, MPI_STATUS_IGNORE); flag == 0; MPI_Test(&request, &flag, MPI_STATUS_IGNORE)) {
        nap();
      }
      if (reply < 0) {
        more = false;
      } else {
        local.assign(reply);
      }
      progressed = true;
    }
    FinishedRun run;
    while (local.take(run)) {
      send_bytes(pack(run), 0, kResult);
      progressed = true;
    }
    if (!more && !local.busy()) return;
    if (!progressed) nap();
  }
}

}  // namespace survival::mpi
