// SIGINT, SIGTERM and SIGHUP: a run stops cleanly instead of dying with temporary files
// left behind. The signals are blocked in every thread and taken by one thread of their
// own, which removes the temporary files of writes in progress, says how far the run got,
// and exits with 128 + the signal's number (130, 143, 129), as a shell reports it.
#pragma once

#include <atomic>

namespace kinema::cli {

// Call first in main(), before any other thread exists, so that all threads inherit the
// blocked signals.
void handle_interruptions();

// For the message "kinema: interrupted after N of M frames": a command that writes one
// file per frame sets the total before its first; N counts the files renamed into place.
inline std::atomic<long long> frames_total{0};

// For "kinema: interrupted after J of K jobs and N frames": a command that runs jobs (kinema
// batch) sets the total before the first and counts the jobs it has finished; N is then all
// the files renamed into place.
inline std::atomic<long long> jobs_total{0};
inline std::atomic<long long> jobs_finished{0};

}  // namespace kinema::cli
