#include "kinema/base/workers.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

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
  WorkerProgress progress;  // its last report
};

CStrings worker_environment(const WorkerRun& run, const Shard& shard, const std::string& journal,
                            int progress_fd, int index) {
  const int share = std::max(1, run.cpus / run.workers);
  CStrings env;
  bool rasteriser_threads_given = false;
  for (char** e = environ; *e; ++e) {
    const std::string_view entry(*e);
    if (entry.starts_with(std::string(worker_variable) + "=") ||
        entry.starts_with(std::string(temporary_journal_variable) + "=") ||
        entry.starts_with(std::string(progress_variable) + "="))
      continue;
    rasteriser_threads_given = rasteriser_threads_given || entry.starts_with("LP_NUM_THREADS=");
    env.strings.emplace_back(entry);
  }
  env.strings.push_back(std::string(worker_variable) + "=" + std::to_string(shard.index) + "/" +
                        std::to_string(shard.count) + " " + std::to_string(share));
  env.strings.push_back(std::string(temporary_journal_variable) + "=" + journal);
  env.strings.push_back(std::string(progress_variable) + "=" + std::to_string(progress_fd) + " " +
                        std::to_string(index));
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

// Takes what the workers sent: lines of a worker's index, then P and report_worker_progress's
// numbers, or L or E (always) and a line of its output, which goes to `run.line` at once.
// Returns whether a progress report came.
bool take_reports(std::vector<Worker>& workers, const WorkerRun& run, std::string& pending,
                  const char* data, std::size_t size) {
  pending.append(data, size);
  bool any = false;
  for (std::size_t end; (end = pending.find('\n')) != std::string::npos;) {
    std::istringstream line(pending.substr(0, end));
    pending.erase(0, end + 1);
    std::size_t index = 0;
    char kind = 0;
    if (!(line >> index >> kind) || index >= workers.size()) continue;
    if (kind == 'L' || kind == 'E') {
      std::string text;
      std::getline(line >> std::ws, text);
      if (run.line) run.line(text, kind == 'E');
      continue;
    }
    WorkerProgress p;
    if (kind == 'P' && line >> p.frames_to_render >> p.frames_written >> p.bytes_written >>
                           p.skipped >> p.jobs >> p.jobs_done >> p.jobs_failed) {
      workers[index].progress = p;
      any = true;
    }
  }
  return any;
}

WorkerProgress sum(const std::vector<Worker>& workers) {
  WorkerProgress total;
  for (const Worker& w : workers) {
    total.frames_to_render += w.progress.frames_to_render;
    total.frames_written += w.progress.frames_written;
    total.bytes_written += w.progress.bytes_written;
    total.skipped += w.progress.skipped;
    total.jobs += w.progress.jobs;
    total.jobs_done += w.progress.jobs_done;
    total.jobs_failed += w.progress.jobs_failed;
  }
  return total;
}

// Records the end of worker `pid`; after the first failure, stops the others. False when
// `pid` is none of them.
bool ended(std::vector<Worker>& workers, pid_t pid, int status) {
  auto it = std::find_if(workers.begin(), workers.end(), [&](auto& w) { return w.pid == pid; });
  if (it == workers.end()) return false;
  it->status = status;
  it->done = true;
  // Status 1: the worker ran its share and some of its jobs failed (kinema batch), as
  // one process goes on past a failed job.
  if (succeeded(status) || it->stopped || (WIFEXITED(status) && WEXITSTATUS(status) == 1))
    return true;
  for (Worker& other : workers) {
    if (!other.done && !other.stopped) {
      other.stopped = true;
      ::kill(other.pid, SIGTERM);
    }
  }
  return true;
}

// Waits for every worker, passing what they send on `reports` (the pipe's reading end) to
// `run.progress` and `run.line` as it comes.
void wait_for(std::vector<Worker>& workers, int reports, const WorkerRun& run) {
  std::size_t running = workers.size();
  std::string pending;
  char buffer[4096];
  while (running > 0) {
    if (reports >= 0) {
      pollfd ready{reports, POLLIN, 0};
      if (::poll(&ready, 1, 100) > 0) {
        const ssize_t got = ::read(reports, buffer, sizeof buffer);
        if (got > 0 && take_reports(workers, run, pending, buffer, std::size_t(got)) &&
            run.progress)
          run.progress(sum(workers));
        if (got == 0) reports = -1;  // every worker has closed it: wait for them below
      }
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, reports >= 0 ? WNOHANG : 0);
    if (pid < 0 && errno != EINTR) break;  // ECHILD: none left
    if (pid > 0 && ended(workers, pid, status)) --running;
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
  result.done = sum(workers);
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

// A pipe whose writing end the workers inherit (their progress_variable names it).
struct ReportPipe {
  int read = -1, write = -1;
  ReportPipe() {
    int ends[2];
    if (::pipe2(ends, O_CLOEXEC) != 0)
      throw InputError(std::string("cannot start the workers: ") + std::strerror(errno));
    read = ends[0];
    write = ends[1];
    ::fcntl(write, F_SETFD, 0);
  }
  ~ReportPipe() {
    ::close(read);
    close_writing();
  }
  void close_writing() {
    if (write >= 0) ::close(write);
    write = -1;
  }
};

WorkersResult run_workers(const WorkerRun& run) {
  const std::string directory = make_work_directory();
  CStrings argv{run.arguments, {}};
  ReportPipe pipe;
  std::vector<Worker> workers(std::size_t(run.workers));
  for (int i = 0; i < run.workers; ++i) {
    Worker& w = workers[std::size_t(i)];
    w.shard = worker_shard(run.shard, run.workers, i, run.split);
    w.journal = directory + "/journal-" + std::to_string(i);
    w.errors = directory + "/stderr-" + std::to_string(i);
    w.environment = worker_environment(run, w.shard, w.journal, pipe.write, i);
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
    wait_for(workers, -1, run);
    collect(workers);
    fs::remove_all(directory);
    throw;
  }
  pipe.close_writing();  // the workers hold it now: the end of their reports is theirs
  wait_for(workers, pipe.read, run);
  WorkersResult result = collect(workers);
  std::error_code ignored;
  fs::remove_all(directory, ignored);
  return result;
}

namespace {

// This worker's pipe to the parent and its index, from progress_variable; nullopt when
// this process is no worker.
const std::optional<std::pair<int, int>>& report_target() {
  static const auto target = []() -> std::optional<std::pair<int, int>> {
    const char* value = std::getenv(progress_variable);
    int fd = -1, index = -1;
    if (!value || std::sscanf(value, "%d %d", &fd, &index) != 2 || fd < 0 || index < 0)
      return std::nullopt;
    return std::pair{fd, index};
  }();
  return target;
}

// One write of at most PIPE_BUF bytes, which is never interleaved with another worker's.
void send(int fd, std::string message) {
  if (message.size() > PIPE_BUF) message.replace(PIPE_BUF - 4, std::string::npos, "...\n");
  [[maybe_unused]] const ssize_t ignored = ::write(fd, message.data(), message.size());
}

}  // namespace

void report_worker_progress(const WorkerProgress& progress, bool last) {
  const auto& target = report_target();
  if (!target) return;
  using Clock = std::chrono::steady_clock;
  static Clock::time_point last_sent{};
  if (!last && Clock::now() - last_sent < std::chrono::milliseconds(100)) return;
  last_sent = Clock::now();
  char line[160];
  std::snprintf(line, sizeof line, "%d P %d %lld %lld %lld %d %d %d\n", target->second,
                progress.frames_to_render, progress.frames_written, progress.bytes_written,
                progress.skipped, progress.jobs, progress.jobs_done, progress.jobs_failed);
  send(target->first, line);
}

bool report_worker_line(std::string_view line, bool always) {
  const auto& target = report_target();
  if (!target) return false;
  send(target->first,
       std::to_string(target->second) + (always ? " E " : " L ") + std::string(line) + "\n");
  return true;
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
