// survival_mpi: survival's job spread over MPI ranks (docs/CLUSTER.md): `mpirun -np N survival_mpi FLAGS`
// takes survival's flags (--shard, --resume and --merge too; not --record) and writes, from rank 0, the files
// survival writes with the same flags, byte for byte except the wall-clock fields. Rank 0 checks the input,
// opens the folder and writes config.json and job.json, as survival does; then every rank, rank 0 included,
// runs runs taken from rank 0's work queue (experiment/mpi_runs.hpp) on --threads threads each.
#include "survival/config/config_file.hpp"
#include "survival/config/survival_config.hpp"
#include "survival/experiment/command_line.hpp"
#include "survival/experiment/job_folder.hpp"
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
// (bad input, --help, --merge), else go with the job's config.json and job.json.
struct Announcement {
  int exit_code = 0;
  bool go = false;
  std::string config_text;
  std::string job_text;
};

void broadcast_text(std::string& text) {
  unsigned long long size = text.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(size));
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
}

void broadcast(Announcement& a) {
  int head[2] = {a.exit_code, a.go ? 1 : 0};
  MPI_Bcast(head, 2, MPI_INT, 0, MPI_COMM_WORLD);
  a.exit_code = head[0];
  a.go = head[1] != 0;
  if (!a.go) return;
  broadcast_text(a.config_text);
  broadcast_text(a.job_text);
}

// The job's whole run list as every rank builds it from config.json and job.json, and the index of each run.
std::vector<survival::RunJob> run_list(const std::string& config_text, const survival::JobSpec& spec) {
  survival::SurvivalConfig config;
  survival::merge_config_text(config, config_text, "config.json");
  config.run.threads = spec.threads;
  return survival::make_jobs(config, spec.selections);
}

int index_in(const std::vector<survival::RunJob>& all, const survival::RunJob& job) {
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].run == job.run && all[i].config.evolution.selection == job.config.evolution.selection) {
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
    survival::CommandLine cli("survival_mpi", "survival_mpi: survival over MPI ranks (mpirun -np N survival_mpi ...): " +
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
      return survival::start_new_job(cli, o, state, [&](const survival::SurvivalConfig&, std::vector<survival::RunJob>&) {
        if (o.record.enabled()) {
          throw survival::InputError("--record: survival_mpi records no replay; record the run with survival");
        }
      });
    }();
    Announcement go;
    go.go = true;
    go.config_text = survival::read_input_file(job.out / "config.json", "config file");
    go.job_text = survival::read_input_file(job.out / "job.json", "job file");
    announce(go);
    const std::vector<survival::RunJob> all = run_list(go.config_text, job.spec);
    std::vector<int> pending;
    for (const auto& r : job.pending) pending.push_back(index_in(all, r));
    const auto done = survival::finish_job(job, [&](const survival::JobRun& j) {
      std::int64_t steps = 0;
      survival::mpi::coordinate(all, pending, j.layout, j.config.run.threads, size,
                                [&](const survival::mpi::FinishedRun& run) {
                                  survival::write_output_files(j.out.path(), run.files);
                                  steps += run.agent_steps;
                                });
      return steps;
    });
    survival::print_job_done("survival_mpi", job, done);
    std::fprintf(stderr, "survival_mpi: %d rank(s) x %d thread(s)\n", size, job.config.run.threads);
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
    const survival::JobSpec spec = survival::parse_job_json(a.job_text, "job.json");
    const std::vector<survival::RunJob> all = run_list(a.config_text, spec);
    const auto layout = survival::paper_genotype_layout(all.front().config.genotype);
    survival::mpi::serve(all, layout, spec.threads);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "survival_mpi: error: rank %d: %s\n", rank, survival::printable(e.what(), 2000, false).c_str());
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
