// Worker processes: one run of kinema split over several copies of the program, each with
// its shard (shard.h) of the run's frames or jobs, so that one command uses every core a
// machine has (a process's one render thread caps what one process can use) and the files
// are those one process writes. The copies are this same program with the same arguments;
// what makes each a worker is in its environment (worker_variable), so that nothing on the
// command line is parsed twice or rewritten.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/base/shard.h"

namespace kinema {

// Set in a worker's environment: "I/N T", its shard of the parent's run and its encoder
// threads.
inline constexpr const char* worker_variable = "KINEMA_WORKER";
// Set in a worker's environment: the file where it lists each temporary file before
// creating it (file.cpp), for the parent to remove after a worker killed outright.
inline constexpr const char* temporary_journal_variable = "KINEMA_TEMPORARY_JOURNAL";

// Set in a worker's environment: "FD I", the pipe to the parent where worker I (from 0)
// reports its progress and sends its lines of output (report_worker_progress,
// report_worker_line).
inline constexpr const char* progress_variable = "KINEMA_WORKER_PROGRESS";

// A worker's counts so far, or the sum of all the workers'.
struct WorkerProgress {
  int frames_to_render = 0;  // once known (kinema render)
  long long frames_written = 0;
  long long bytes_written = 0;
  long long skipped = 0;                         // --skip-existing
  int jobs = 0, jobs_done = 0, jobs_failed = 0;  // kinema batch
};

// In a worker, sends `progress` to the parent: at most every 0.1 s unless `last`. Does
// nothing in a process that is not a worker.
void report_worker_progress(const WorkerProgress& progress, bool last = false);

// In a worker, sends a line of its output (one terminal line: escape_for_terminal) to the
// parent, which prints it as it comes; `always` (a failure) even when the run is quiet.
// False in a process that is not a worker, which prints its lines itself.
bool report_worker_line(std::string_view line, bool always);

// What this process is to do as a worker, from worker_variable; nullopt when it is none.
struct WorkerAssignment {
  Shard shard;
  int threads = 1;
};
std::optional<WorkerAssignment> worker_assignment();

// How a run's shard is split among its workers. Frames go in blocks: worker i of n takes
// shard I*n + i of N*n, whose blocks tile shard I/N's block in order. Jobs go in turn (job
// k to shard k mod N): worker i takes shard I + N*i of N*n, the jobs of shard I/N that
// are i mod n among them.
enum class WorkerSplit { blocks, in_turn };
Shard worker_shard(const Shard& run, int workers, int index, WorkerSplit split);

struct WorkerRun {
  std::vector<std::string> arguments;  // the program's own argv, argv[0] included
  Shard shard;                         // of the whole run, which the workers split
  WorkerSplit split = WorkerSplit::blocks;
  int workers = 2;
  int cpus = 1;  // the CPUs the run may use, shared out among the workers
  // Called with the sum of the workers' reports whenever one comes, and with each line a
  // worker sends (on the calling thread).
  std::function<void(const WorkerProgress&)> progress;
  std::function<void(const std::string& line, bool always)> line;
};

// What became of the workers.
struct WorkersResult {
  // 0: every worker succeeded; 2: they failed on bad input; else 1 (a worker died, or
  // some of a worker's batch jobs failed: its status 1).
  int status = 0;
  // One line for each worker that failed (its exit status or the signal that ended it),
  // but for those with status 1, which said what failed themselves.
  std::vector<std::string> failures;
  // The distinct lines the workers wrote on standard error, in the order first seen.
  std::vector<std::string> messages;
  WorkerProgress done;  // the sum of the workers' last reports
};

// Runs `run.workers` copies of this program (/proc/self/exe) with `run.arguments`, each with
// worker_variable set to its shard and its share of the CPUs as encoder threads, and
// LP_NUM_THREADS (llvmpipe's rasteriser threads) sized to that share unless the caller's
// environment sets it. When one fails (a signal, or an exit status other than 0 and 1; 1
// is a worker's batch jobs that failed, which stop no others), the others are stopped (SIGTERM:
// they remove their temporary files), and every temporary file a worker listed in its journal is
// removed. The files renamed into place stay: the same run with --skip-existing resumes. Workers
// get SIGTERM if this process dies first.
WorkersResult run_workers(const WorkerRun& run);

// `text` for --jobs: a number of workers (1 or more) or "auto"; auto is `cpus`, a worker per
// CPU. InputError naming the text otherwise.
int parse_jobs(const std::string& text, int cpus);

}  // namespace kinema
