#include "interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include "kinema/base/file.h"

namespace kinema::cli {

void handle_interruptions() {
  // A file size limit (ulimit -f) makes a write fail with EFBIG, an error kinema reports,
  // instead of killing the process with a half-written file.
  std::signal(SIGXFSZ, SIG_IGN);
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) {
    // A signal the parent chose to ignore stays ignored (nohup, a shell's background job).
    struct sigaction current {};
    if (sigaction(s, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaddset(&signals, s);
  }
  if (sigisemptyset(&signals)) return;
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    int signal_number = 0;
    if (sigwait(&signals, &signal_number) != 0) return;
    // The frame being encoded is abandoned with the rest: its temporary file goes too.
    const long long written = abandon_temporary_files();
    const long long total = frames_total;
    char message[128];
    const long long jobs = jobs_total;
    const int length =
        jobs > 0 ? std::snprintf(message, sizeof message,
                                 "\nkinema: interrupted after %lld of %lld jobs and %lld frames\n",
                                 (long long)jobs_finished, jobs, written)
        : total > 0
            ? std::snprintf(message, sizeof message,
                            "\nkinema: interrupted after %lld of %lld frames\n", written, total)
            : std::snprintf(message, sizeof message, "\nkinema: interrupted\n");
    // The leading newline ends a progress line; without a terminal it is not needed.
    const int skip = ::isatty(STDERR_FILENO) ? 0 : 1;
    if (::write(STDERR_FILENO, message + skip, std::size_t(length - skip)) < 0) {
    }
    ::_exit(128 + signal_number);
  }).detach();
}

}  // namespace kinema::cli
