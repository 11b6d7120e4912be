// survival_mpi: survival's job spread over MPI ranks (docs/CLUSTER.md): `mpirun -np N survival_mpi FLAGS`
// takes survival's flags (--shard, --resume and --merge too; not --record) and writes, from rank 0, the files
// survival writes with the same flags, byte for byte except the wall-clock fields. Rank 0 checks the input,
// opens the folder and writes config.json and job.json, as survival does; then every rank, rank 0 included,
// runs runs taken from rank 0's work queue (experiment/mpi_runs.hpp) on --threads threads each.
#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/job_folder.hpp"
#include "survival/experiment/model_fingerprint.hpp"
#include "survival/experiment/mpi_runs.hpp"
#include "survival/experiment/outputs.hpp"
#include "survival/experiment/parallel_runs.hpp"
#include "survival/experiment/program_options.hpp"
#include "survival/experiment/survival_job.hpp"
#include "survival/input/read_file.hpp"
#include "survival/task/genotype_layout.hpp"

#include <mpi.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

// What rank 0 tells the other ranks once its checks are done: the exit code when there is nothing to run
// (bad input, --help, --merge), else go with each part's folder, config.json and job.json (one part; a sweep's
// points), from which every rank builds the same run list.
struct PartText {
  std::string folder;
  std::string config_text;
  std::string job_text;
};

struct Announcement {
  int exit_code = 0;
  bool go = false;
  std::vector<PartText> parts;
};

void broadcast_text(std::string& text) {
  unsigned long long size = text.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(size));
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
}

void broadcast(Announcement& a) {
  int head[3] = {a.exit_code, a.go ? 1 : 0, static_cast<int>(a.parts.size())};
  MPI_Bcast(head, 3, MPI_INT, 0, MPI_COMM_WORLD);
  a.exit_code = head[0];
  a.go = head[1] != 0;
  if (!a.go) return;
  a.parts.resize(static_cast<std::size_t>(head[2]));
  for (auto& p : a.parts) {
    broadcast_text(p.folder);
    broadcast_text(p.config_text);
    broadcast_text(p.job_text);
  }
}

// The whole run list of every part (not sliced by --shard: the indices rank 0 hands out are into this list).
std::vector<survival::RunJob> run_list(const std::vector<PartText>& parts) {
  std::vector<survival::RunJob> all;
  for (const auto& p : parts) {
    const survival::JobSpec spec = survival::parse_job_json(p.job_text, p.folder + "/job.json");
    survival::SurvivalConfig config;
    survival::merge_config_text(config, p.config_text, p.folder + "/config.json");
    config.run.threads = spec.threads;
    for (auto& job : survival::make_jobs(config, spec.selections)) {
      job.folder = p.folder;
      all.push_back(std::move(job));
    }
  }
  return all;
}

int index_in(const std::vector<survival::RunJob>& all, const survival::RunJob& job) {
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].folder == job.folder && all[i].run == job.run &&
        all[i].config.evolution.selection == job.config.evolution.selection) {
      return static_cast<int>(i);
    }
  }
  throw std::logic_error("survival_mpi: a run not in the job's list");
}

int run_rank0(int argc, char** argv, int size) {
  bool announced = false;
  const auto announce = [&](Announcement a) {
    broadcast(a);
    announced = true;
  };
  const int code = survival::run_program("survival_mpi", [&](survival::ProgramState& state) {
    survival::ProgramOptions o;
    survival::CommandLine cli("survival_mpi",
                              "survival_mpi: survival over MPI ranks (mpirun -np N survival_mpi ...): " +
                                  survival::program_description("survival").substr(10));
    survival::define_program("survival", cli, o);
    if (!cli.parse(argc, argv)) return 0;
    if (!o.merge.empty()) {  // no run to spread: rank 0 merges alone
      survival::require_only(cli, "--merge", {"--merge", "--out", "--force", "--quiet"});
      survival::merge_shards(o.merge, cli.out(), cli.existing_output(), state);
      return 0;
    }
    survival::JobRun job = [&] {
      if (!o.resume.empty()) {
        survival::require_only(cli, "--resume", {"--resume", "--quiet"});
        return survival::resume_job(o.resume, state);
      }
      return survival::start_new_job(cli, o, state, [&](const survival::SurvivalConfig&,
                                                        std::vector<survival::RunJob>&) {
        if (o.record.enabled()) {
          throw survival::InputError("--record: survival_mpi records no replay; record the run with survival");
        }
      });
    }();
    Announcement go;
    go.go = true;
    for (const auto& part : job.parts) {
      const auto dir = job.out.path() / part.folder;
      go.parts.push_back({part.folder, survival::read_input_file(dir / "config.json", "config file"),
                          survival::read_input_file(dir / "job.json", "job file")});
    }
    announce(go);
    const std::vector<survival::RunJob> all = run_list(go.parts);
    std::vector<int> pending;
    for (const auto& r : job.pending) pending.push_back(index_in(all, r));
    // Checkpoints: rank 0 reads and writes them in the folder, as survival does (run_checkpoints); the other
    // ranks get a run's state with the run and send theirs back.
    const auto run_of = [&](int index) -> const survival::RunJob& { return all.at(static_cast<std::size_t>(index)); };
    survival::mpi::CheckpointStore store;
    store.every = job.checkpoints.every;
    if (!job.checkpoints.model.empty()) {
      store.resume = [&](int index) {
        return survival::run_checkpoints(job.out.path(), run_of(index), job.checkpoints).resume;
      };
      store.save = [&](const survival::mpi::SavedCheckpoint& c) {
        survival::save_run_checkpoint(job.out.path(), run_of(c.index), job.checkpoints, c.generation, c.state);
      };
    }
    const auto done = survival::finish_job(job, [&](const survival::JobRun& j) {
      std::int64_t steps = 0;
      survival::mpi::coordinate(all, pending, j.threads, size, store, [&](const survival::mpi::FinishedRun& run) {
        const survival::RunJob& r = run_of(run.index);
        survival::write_output_files(j.out.path() / r.folder, run.files);
        if (!j.checkpoints.model.empty()) survival::remove_checkpoint(j.out.path(), r);
        steps += run.agent_steps;
      });
      return steps;
    });
    survival::print_job_done("survival_mpi", job, done);
    std::fprintf(stderr, "survival_mpi: %d rank(s) x %d thread(s)\n", size, job.threads);
    return 0;
  });
  if (!announced) {
    Announcement stop;
    stop.exit_code = code;
    broadcast(stop);
  } else if (code != 0) {
    MPI_Abort(MPI_COMM_WORLD, code);  // the other ranks may be waiting for runs
  }
  return code;
}

int run_other_rank(int rank) {
  Announcement a;
  broadcast(a);
  if (!a.go) return a.exit_code;
  try {
    // A rank whose build computes another model (a node with another build or libm) would write runs that rank
    // 0's build would not: refuse it.
    const std::string model = survival::model_fingerprint();
    for (const auto& p : a.parts) {
      const survival::JobSpec spec = survival::parse_job_json(p.job_text, p.folder + "/job.json");
      if (spec.model != model) {
        throw survival::InputError("expected rank 0's model (fingerprint " + spec.model + "), but this rank's build " +
                                   "computes another (" + model + "): run every rank with the same build");
      }
    }
    const std::vector<survival::RunJob> all = run_list(a.parts);
    const int every =
        a.parts.empty() ? 0 : survival::parse_job_json(a.parts.front().job_text, "job.json").checkpoint_every;
    survival::mpi::serve(all, all.empty() ? 1 : all.front().config.run.threads, every);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "survival_mpi: error: rank %d: %s\n", rank,
                 survival::printable(e.what(), 2000, false).c_str());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int code = rank == 0 ? run_rank0(argc, argv, size) : run_other_rank(rank);
  MPI_Finalize();
  return code;
}
