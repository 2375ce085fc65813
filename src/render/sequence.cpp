#include "kinema/render/sequence.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "kinema/file.h"
#include "kinema/image.h"

namespace kinema::render {
namespace {

// One frame in flight: the renderer's pixels and the image made from them, both reused
// from frame to frame.
struct Slot {
  Pixels pixels;
  OIIO::ImageBuf image;
  int frame_index = 0;
  std::size_t position = 0;  // in frame_indices
};

// What the calling thread and the workers share, under one mutex.
class Pipeline {
 public:
  Pipeline(const ClipView& view, const SequenceOptions& options)
      : view_(view), options_(options), slots_(std::size_t(2 * options.threads)) {
    for (Slot& slot : slots_) free_.push_back(&slot);
  }

  // The calling thread: a free slot, or null once a worker has failed. Reports progress
  // while it waits.
  Slot* take_free_slot() {
    std::unique_lock lock(mutex_);
    for (;;) {
      report(lock);
      if (error_) return nullptr;
      if (!free_.empty()) break;
      changed_.wait(lock);
    }
    Slot* slot = free_.back();
    free_.pop_back();
    return slot;
  }

  void submit(Slot* slot) {
    {
      std::lock_guard lock(mutex_);
      ready_.push_back(slot);
    }
    changed_.notify_all();
  }

  // The calling thread, after the last frame or on its own error: lets the workers run
  // out of frames, waits for them, and reports the last progress.
  void finish(std::vector<std::jthread>& workers) {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    changed_.notify_all();
    for (;;) {
      std::unique_lock lock(mutex_);
      report(lock);
      if (busy_workers_ == 0 && (ready_.empty() || error_)) break;
      changed_.wait(lock);
    }
    for (std::jthread& worker : workers) worker.join();
    std::unique_lock lock(mutex_);
    report(lock, /*always=*/true);
  }

  void work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [&] { return error_ || closed_ || !ready_.empty(); });
      if (error_ || ready_.empty()) return;  // a failure, or closed with nothing left
      ++busy_workers_;
      Slot* slot = ready_.front();
      ready_.pop_front();
      lock.unlock();
      std::size_t bytes = 0;
      std::exception_ptr failure;
      try {
        finish_frame(view_, slot->frame_index, slot->pixels, slot->image);
        bytes = write_image_atomic(
            format_frame_path(options_.output_pattern, options_.file_numbers.empty()
                                                           ? view_.frame_number(slot->frame_index)
                                                           : options_.file_numbers[slot->position]),
            slot->image, options_.png_level);
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      --busy_workers_;
      free_.push_back(slot);
      if (failure) {
        // Of the frames that failed, the earliest in the sequence is the one reported, so
        // that the message does not depend on which worker was quicker.
        if (!error_ || slot->position < error_position_) {
          error_ = failure;
          error_position_ = slot->position;
        }
      } else {
        ++progress_.frames_written;
        progress_.bytes_written += (long long)bytes;
      }
      changed_.notify_all();
    }
  }

  std::exception_ptr error() {
    std::lock_guard lock(mutex_);
    return error_;
  }
  SequenceProgress progress() {
    std::lock_guard lock(mutex_);
    return progress_;
  }

 private:
  // Calls the progress callback, outside the lock, when frames were written since the
  // last call.
  void report(std::unique_lock<std::mutex>& lock, bool always = false) {
    if (!options_.progress) return;
    if (!always && progress_.frames_written == reported_) return;
    const SequenceProgress now = progress_;
    reported_ = now.frames_written;
    lock.unlock();
    options_.progress(now);
    lock.lock();
  }

  const ClipView& view_;
  const SequenceOptions& options_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable changed_;  // any change below: one condition for all waits
  std::vector<Slot*> free_;
  std::deque<Slot*> ready_;  // rendered, waiting for a worker
  bool closed_ = false;      // no more frames will be submitted
  int busy_workers_ = 0;     // workers with a frame in hand
  std::exception_ptr error_;
  std::size_t error_position_ = 0;
  SequenceProgress progress_;
  int reported_ = -1;
};

}  // namespace

SequenceSummary render_sequence(const ClipView& view, Renderer& renderer,
                                std::span<const int> frame_indices,
                                const SequenceOptions& options) {
  if (options.threads < 1) throw std::invalid_argument("render_sequence: threads must be >= 1");
  if (!options.file_numbers.empty() && options.file_numbers.size() != frame_indices.size())
    throw std::invalid_argument("render_sequence: one file number per frame index, or none");
  const auto started = std::chrono::steady_clock::now();
  Pipeline pipeline(view, options);
  std::vector<std::jthread> workers;
  std::exception_ptr render_error;
  try {
    for (int i = 0; i < options.threads; ++i) workers.emplace_back([&] { pipeline.work(); });
    for (std::size_t position = 0; position < frame_indices.size(); ++position) {
      Slot* slot = pipeline.take_free_slot();
      if (!slot) break;  // a write failed: render nothing more
      slot->frame_index = frame_indices[position];
      slot->position = position;
      renderer.render(view.scene(slot->frame_index), slot->pixels);
      pipeline.submit(slot);
    }
  } catch (...) {
    render_error = std::current_exception();
  }
  pipeline.finish(workers);
  if (render_error) std::rethrow_exception(render_error);
  if (const std::exception_ptr error = pipeline.error()) std::rethrow_exception(error);
  const SequenceProgress done = pipeline.progress();
  return {done.frames_written, done.bytes_written,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()};
}

}  // namespace kinema::render
