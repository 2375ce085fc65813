#include "kinema/render/sequence.h"

#include <chrono>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "kinema/base/file.h"
#include "kinema/image/image.h"
#include "kinema/render/frame_slots.h"

namespace kinema::render {
namespace {

// One frame in flight: the renderer's pixels and the image made from them, both reused
// from frame to frame.
struct Slot {
  Pixels pixels;
  Image image;
  int frame_index = 0;
  std::size_t position = 0;  // in frame_indices
};

// The calling thread renders into the slots; the workers label, encode and write them.
class Pipeline : public FrameSlots<Slot> {
 public:
  Pipeline(const FrameSource& source, const SequenceOptions& options)
      : FrameSlots(std::size_t(2 * options.threads), options.progress),
        source_(source),
        options_(options) {}

  void submit(Slot* slot) {
    std::lock_guard lock(mutex_);
    ready_.push_back(slot);
    changed_.notify_all();
  }

  // The calling thread, after the last frame or on its own error: lets the workers run
  // out of frames, waits for them, and reports the last progress.
  void finish(std::vector<std::jthread>& workers) {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
      changed_.notify_all();
    }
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
        source_.finish(slot->frame_index, slot->pixels, slot->image);
        bytes = write_image_atomic(
            format_frame_path(options_.output_pattern, options_.file_numbers.empty()
                                                           ? source_.frame_number(slot->frame_index)
                                                           : options_.file_numbers[slot->position]),
            slot->image, options_.png_level);
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      --busy_workers_;
      if (failure) {
        fail_locked(failure, slot->position);
      } else {
        ++progress_.frames_written;
        progress_.bytes_written += (long long)bytes;
      }
      release_locked(slot);
    }
  }

  SequenceProgress progress() {
    std::lock_guard lock(mutex_);
    return progress_;
  }

 private:
  SequenceProgress progress_locked() const override { return progress_; }

  const FrameSource& source_;
  const SequenceOptions& options_;
  std::deque<Slot*> ready_;  // rendered, waiting for a worker
  bool closed_ = false;      // no more frames will be submitted
  int busy_workers_ = 0;     // workers with a frame in hand
  SequenceProgress progress_;
};

}  // namespace

int ClipFrames::frame_number(int frame_index) const { return view_.frame_number(frame_index); }

void ClipFrames::render(Renderer& renderer, int frame_index, Pixels& out) const {
  renderer.render(view_.scene(frame_index), out);
}

void ClipFrames::finish(int frame_index, const Pixels& pixels, Image& out) const {
  finish_frame(view_, frame_index, pixels, out);
}

SequenceSummary render_sequence(const ClipView& view, Renderer& renderer,
                                std::span<const int> frame_indices,
                                const SequenceOptions& options) {
  return render_sequence(ClipFrames(view), renderer, frame_indices, options);
}

SequenceSummary render_sequence(const FrameSource& source, Renderer& renderer,
                                std::span<const int> frame_indices,
                                const SequenceOptions& options) {
  if (options.threads < 1) throw std::invalid_argument("render_sequence: threads must be >= 1");
  if (!options.file_numbers.empty() && options.file_numbers.size() != frame_indices.size())
    throw std::invalid_argument("render_sequence: one file number per frame index, or none");
  const auto started = std::chrono::steady_clock::now();
  Pipeline pipeline(source, options);
  std::vector<std::jthread> workers;
  std::exception_ptr render_error;
  try {
    for (int i = 0; i < options.threads; ++i) workers.emplace_back([&] { pipeline.work(); });
    for (std::size_t position = 0; position < frame_indices.size(); ++position) {
      Slot* slot = pipeline.take_free();
      if (!slot) break;  // a write failed: render nothing more
      slot->frame_index = frame_indices[position];
      slot->position = position;
      source.render(renderer, slot->frame_index, slot->pixels);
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
