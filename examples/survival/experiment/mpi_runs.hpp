// survival_mpi's work queue (docs/CLUSTER.md): rank 0 holds the job's pending runs and hands them out one at a
// time to whichever rank has an idle thread (run lengths differ by 2x, so a static split would leave ranks
// waiting); each rank runs its runs on its own threads and sends every finished run's files to rank 0, which
// writes them as survival does. Only the calling (main) thread of a rank calls MPI (MPI_THREAD_FUNNELED), and
// it polls (MPI_Iprobe, 1 ms naps) instead of blocking, since Open MPI's blocking calls spin and would take a
// core from the compute threads.
#pragma once

#include "survival/experiment/rank_workers.hpp"
#include "survival/experiment/run_message.hpp"

#include <mpi.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace survival::mpi {

enum Tag : int { kRequest = 1, kAssign = 2, kResult = 3, kCheckpoint = 4 };

// The messages of the checkpoints: a run handed out with the state it resumes from (kAssign: index, then the
// state, empty for a run from its start), and a checkpoint sent to rank 0 (kCheckpoint: index, generation, state).
inline std::string pack_assignment(int index, const std::string& resume) {
  std::string bytes(sizeof(int), '\0');
  std::memcpy(bytes.data(), &index, sizeof(int));
  return bytes + resume;
}
inline std::pair<int, std::string> unpack_assignment(const std::string& bytes) {
  if (bytes.size() < sizeof(int)) throw std::runtime_error("survival_mpi: a run's assignment message is too short");
  int index = 0;
  std::memcpy(&index, bytes.data(), sizeof(int));
  return {index, bytes.substr(sizeof(int))};
}
inline std::string pack_checkpoint(const SavedCheckpoint& c) {
  std::string bytes(2 * sizeof(int), '\0');
  std::memcpy(bytes.data(), &c.index, sizeof(int));
  std::memcpy(bytes.data() + sizeof(int), &c.generation, sizeof(int));
  return bytes + c.state;
}
inline SavedCheckpoint unpack_checkpoint(const std::string& bytes) {
  if (bytes.size() < 2 * sizeof(int)) throw std::runtime_error("survival_mpi: a checkpoint message is too short");
  SavedCheckpoint c;
  std::memcpy(&c.index, bytes.data(), sizeof(int));
  std::memcpy(&c.generation, bytes.data() + sizeof(int), sizeof(int));
  c.state = bytes.substr(2 * sizeof(int));
  return c;
}

inline void nap() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

inline void send_bytes(const std::string& bytes, int to, int tag) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("survival_mpi: a run's files exceed 2 GiB, more than one MPI message holds");
  }
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// How rank 0 keeps the runs' checkpoints: every `every` generations (0: none); `resume(index)` is the state run
// `index` resumes from ("" : its start); `save(checkpoint)` writes one (called from any thread).
struct CheckpointStore {
  int every = 0;
  std::function<std::string(int)> resume;
  std::function<void(const SavedCheckpoint&)> save;
};

// Rank 0: hands out `pending` (indices into `runs`) to itself and to ranks 1..size-1, each with the state it
// resumes from, writes the checkpoints they send, and gives every finished run's files to `write(run)`, in the
// order they arrive. Returns when all are written and every rank was told that no run is left.
template <class Write>
void coordinate(const std::vector<RunJob>& runs, const std::vector<int>& pending, int threads, int size,
                const CheckpointStore& store, Write&& write) {
  RankWorkers local(runs, threads, store.every, store.save);
  const auto resume = [&](int index) { return store.resume ? store.resume(index) : std::string(); };
  std::size_t next = 0;
  std::size_t written = 0;
  int released = 0;  // ranks told that no run is left
  while (written < pending.size() || released < size - 1) {
    bool progressed = false;
    while (next < pending.size() && local.free_threads() > 0) {
      const int index = pending[next++];
      local.assign(index, resume(index));
    }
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
        send_bytes(pack_assignment(reply, reply < 0 ? std::string() : resume(reply)), status.MPI_SOURCE, kAssign);
      } else if (status.MPI_TAG == kCheckpoint) {
        if (store.save) store.save(unpack_checkpoint(bytes));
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
inline void serve(const std::vector<RunJob>& runs, int threads, int checkpoint_every) {
  RankWorkers local(runs, threads, checkpoint_every);
  bool more = true;
  for (;;) {
    bool progressed = false;
    while (more && local.free_threads() > 0) {
      const char nothing = 0;
      MPI_Send(&nothing, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
      int flag = 0;
      MPI_Status status;
      for (MPI_Iprobe(0, kAssign, MPI_COMM_WORLD, &flag, &status); flag == 0;
           MPI_Iprobe(0, kAssign, MPI_COMM_WORLD, &flag, &status)) {
        nap();
      }
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::string bytes(static_cast<std::size_t>(count), '\0');
      MPI_Recv(bytes.data(), count, MPI_BYTE, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      auto [reply, resume] = unpack_assignment(bytes);
      if (reply < 0) {
        more = false;
      } else {
        local.assign(reply, std::move(resume));
      }
      progressed = true;
    }
    SavedCheckpoint checkpoint;
    while (local.take_checkpoint(checkpoint)) {
      send_bytes(pack_checkpoint(checkpoint), 0, kCheckpoint);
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
