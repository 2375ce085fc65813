#include "kinema/base/workers.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "kinema/base/error.h"
#include "kinema/base/text.h"

extern char** environ;

namespace kinema {
namespace fs = std::filesystem;
namespace {

// The argv or environment of a worker, as execve takes it: made before fork, since the
// child may not allocate between fork and exec.
struct CStrings {
  std::vector<std::string> strings;
  std::vector<char*> pointers;
  char** get() {
    pointers.clear();
    for (std::string& s : strings) pointers.push_back(s.data());
    pointers.push_back(nullptr);
    return pointers.data();
  }
};

struct Worker {
  Shard shard;
  CStrings environment;
  std::string journal, errors;
  pid_t pid = -1;
  int status = 0;
  bool done = false, stopped = false;
};

CStrings worker_environment(const WorkerRun& run, const Shard& shard, const std::string& journal) {
  const int share = std::max(1, run.cpus / run.workers);
  CStrings env;
  bool rasteriser_threads_given = false;
  for (char** e = environ; *e; ++e) {
    const std::string_view entry(*e);
    if (entry.starts_with(std::string(worker_variable) + "=") ||
        entry.starts_with(std::string(temporary_journal_variable) + "="))
      continue;
    rasteriser_threads_given = rasteriser_threads_given || entry.starts_with("LP_NUM_THREADS=");
    env.strings.emplace_back(entry);
  }
  env.strings.push_back(std::string(worker_variable) + "=" + std::to_string(shard.index) + "/" +
                        std::to_string(shard.count) + " " + std::to_string(share));
  env.strings.push_back(std::string(temporary_journal_variable) + "=" + journal);
  // One CPU each: the worker's render thread rasterises itself (0 threads of llvmpipe's).
  if (!rasteriser_threads_given)
    env.strings.push_back("LP_NUM_THREADS=" + std::to_string(share > 1 ? share : 0));
  return env;
}

// Forks and runs the worker; in the child, only calls that are safe after fork.
void start(Worker& worker, char** argv, pid_t parent) {
  const int errors = ::open(worker.errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (errors < 0) throw InputError("cannot create " + worker.errors + ": " + std::strerror(errno));
  char** env = worker.environment.get();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(errors);
    throw InputError(std::string("cannot start a worker process: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(1);  // the parent died before prctl
    ::dup2(errors, STDERR_FILENO);
    ::execve("/proc/self/exe", argv, env);
    ::_exit(127);
  }
  ::close(errors);
  worker.pid = pid;
}

std::string describe_end(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    return "was killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  }
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

bool succeeded(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

// Waits for every worker; after the first failure, stops the others.
void wait_for(std::vector<Worker>& workers) {
  std::size_t running = workers.size();
  while (running > 0) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // ECHILD: none left
    }
    auto it = std::find_if(workers.begin(), workers.end(), [&](auto& w) { return w.pid == pid; });
    if (it == workers.end()) continue;
    it->status = status;
    it->done = true;
    --running;
    // Status 1: the worker ran its share and some of its jobs failed (kinema batch), as
    // one process goes on past a failed job.
    if (succeeded(status) || it->stopped || (WIFEXITED(status) && WEXITSTATUS(status) == 1))
      continue;
    for (Worker& other : workers) {
      if (!other.done && !other.stopped) {
        other.stopped = true;
        ::kill(other.pid, SIGTERM);
      }
    }
  }
}

std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

WorkersResult collect(const std::vector<Worker>& workers) {
  WorkersResult result;
  std::set<std::string> seen;
  bool only_bad_input = true, jobs_failed = false;
  for (std::size_t i = 0; i < workers.size(); ++i) {
    const Worker& w = workers[i];
    for (const std::string& path : lines_of(w.journal)) ::unlink(path.c_str());
    for (const std::string& line : lines_of(w.errors)) {
      if (seen.insert(line).second) result.messages.push_back(line);
    }
    if (succeeded(w.status) || w.stopped) continue;
    if (WIFEXITED(w.status) && WEXITSTATUS(w.status) == 1) {  // it said which jobs failed
      jobs_failed = true;
      continue;
    }
    only_bad_input = only_bad_input && WIFEXITED(w.status) && WEXITSTATUS(w.status) == 2;
    result.failures.push_back("worker " + std::to_string(i + 1) + " of " +
                              std::to_string(workers.size()) + " (shard " +
                              std::to_string(w.shard.index) + "/" + std::to_string(w.shard.count) +
                              ") " + describe_end(w.status));
  }
  if (!result.failures.empty())
    result.status = only_bad_input ? 2 : 1;
  else if (jobs_failed)
    result.status = 1;
  return result;
}

std::string make_work_directory() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/kinema-workers-XXXXXX";
  if (!::mkdtemp(pattern.data()))
    throw InputError("cannot create a directory in " + fs::path(pattern).parent_path().string() +
                     ": " + std::strerror(errno));
  return pattern;
}

}  // namespace

std::optional<WorkerAssignment> worker_assignment() {
  const char* value = std::getenv(worker_variable);
  if (!value || !*value) return std::nullopt;
  const std::string text(value);
  const std::size_t space = text.find(' ');
  WorkerAssignment assignment;
  assignment.shard = parse_shard(text.substr(0, space));
  assignment.threads =
      space == std::string::npos ? 1 : std::max(1, std::atoi(text.c_str() + space + 1));
  return assignment;
}

Shard worker_shard(const Shard& run, int workers, int index, WorkerSplit split) {
  const int count = run.count * workers;
  return {
      split == WorkerSplit::blocks ? run.index * workers + index : run.index + run.count * index,
      count};
}

WorkersResult run_workers(const WorkerRun& run) {
  const std::string directory = make_work_directory();
  CStrings argv{run.arguments, {}};
  std::vector<Worker> workers(std::size_t(run.workers));
  for (int i = 0; i < run.workers; ++i) {
    Worker& w = workers[std::size_t(i)];
    w.shard = worker_shard(run.shard, run.workers, i, run.split);
    w.journal = directory + "/journal-" + std::to_string(i);
    w.errors = directory + "/stderr-" + std::to_string(i);
    w.environment = worker_environment(run, w.shard, w.journal);
  }
  const pid_t self = ::getpid();
  try {
    for (Worker& w : workers) start(w, argv.get(), self);
  } catch (...) {
    for (Worker& w : workers) {
      if (w.pid > 0) {
        w.stopped = true;
        ::kill(w.pid, SIGTERM);
      }
    }
    workers.erase(std::remove_if(workers.begin(), workers.end(), [](auto& w) { return w.pid < 0; }),
                  workers.end());
    wait_for(workers);
    collect(workers);
    fs::remove_all(directory);
    throw;
  }
  wait_for(workers);
  WorkersResult result = collect(workers);
  std::error_code ignored;
  fs::remove_all(directory, ignored);
  return result;
}

int parse_jobs(const std::string& text, int cpus) {
  if (text == "auto") return std::max(1, cpus);
  try {
    return parse_shard_count(text);
  } catch (const InputError&) {
    throw InputError(quote(text) + " is not a number of workers (1 or more) or auto");
  }
}

}  // namespace kinema
