// SIGINT, SIGTERM, SIGHUP, SIGUSR1 and every other signal whose default action ends the
// process (but for a thread's own faults, SIGSEGV and the like): a run stops cleanly instead
// of dying with temporary files left behind. The signals are blocked in every thread and
// taken by one thread of their own, which removes the temporary files of writes in
// progress, says how far the run got, and exits with 128 + the signal's number (130, 143,
// 129, 138), as a shell reports it.
#pragma once

#include <atomic>

namespace kinema::cli {

// Call first in main(), before any other thread exists, so that all threads inherit the
// blocked signals.
void handle_interruptions();

// For the message "kinema: interrupted after N of M frames": a command that writes one
// file per frame sets the total before its first; N counts the files renamed into place.
inline std::atomic<long long> frames_total{0};

// For a video, whose one file is renamed into place at its end: the frames encoded into it
// so far, which the message gives instead (-1: no video is being written).
inline std::atomic<long long> video_frames_encoded{-1};

// For "kinema: interrupted after J of K jobs and N frames": a command that runs jobs (kinema
// batch) sets the total before the first and counts the jobs it has finished; N is then all
// the files renamed into place.
inline std::atomic<long long> jobs_total{0};
inline std::atomic<long long> jobs_finished{0};

}  // namespace kinema::cli
