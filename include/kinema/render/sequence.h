// Rendering many frames of a clip to files: the pipeline behind `kinema render`.
//
// The calling thread renders (one OpenGL context, so rendering stays on one thread) and a
// pool of worker threads turns the pixels into images, encodes and writes them with
// write_image_atomic. Between them is a fixed set of frame buffers, about two per worker:
// rendering waits for a free one, so memory stays bounded however long the clip, and no
// frame allocates pixel memory of its own.
#pragma once

#include <functional>
#include <span>
#include <string>

#include "kinema/image/png.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/renderer.h"

namespace kinema::render {

struct SequenceProgress {
  int frames_written = 0;  // files renamed into place so far
  long long bytes_written = 0;
};

struct SequenceOptions {
  // The file for each frame: the AMC frame number through format_frame_path.
  std::string output_pattern;
  // When not empty, the number in each frame's file name instead, one per frame_indices
  // entry (`kinema render --number index`).
  std::span<const int> file_numbers;
  int png_level = default_png_level;
  int threads = 1;  // encoder and writer threads, 1 or more
  // Called on the calling thread, whenever frames have been written since the last call,
  // and once at the end with the final counts.
  std::function<void(const SequenceProgress&)> progress;
};

struct SequenceSummary {
  int frames_written = 0;
  long long bytes_written = 0;
  double seconds = 0.0;  // wall-clock time of the whole sequence
};

// What render_sequence renders: a clip's frames (ClipView), or a scene of several motions
// (scene_view.h). render() runs on the calling thread (it has the OpenGL context); finish()
// on any worker thread, for frames rendered before.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The number in frame `frame_index`'s file name when no file numbers are given.
  virtual int frame_number(int frame_index) const = 0;
  virtual void render(Renderer& renderer, int frame_index, Pixels& out) const = 0;
  // The image of the frame from what render() drew for it, into `out` (memory reused).
  virtual void finish(int frame_index, const Pixels& pixels, Image& out) const = 0;
};

// A clip's frames as a source: its view's scene and label.
class ClipFrames : public FrameSource {
 public:
  explicit ClipFrames(const ClipView& view) : view_(view) {}
  int frame_number(int frame_index) const override;
  void render(Renderer& renderer, int frame_index, Pixels& out) const override;
  void finish(int frame_index, const Pixels& pixels, Image& out) const override;

 private:
  const ClipView& view_;
};

// Renders the frames `frame_indices` (indices into `source`, in this order) and writes each
// to its file. The first error, in rendering or in writing, stops the run: no frame is
// rendered after it, the frames waiting to be written are dropped, the workers finish the
// file in hand and stop, and the error is rethrown here (of writes failing together, that
// of the earliest frame in `frame_indices`). Files already written stay; the
// writer never leaves a partial or temporary file.
SequenceSummary render_sequence(const FrameSource& source, Renderer& renderer,
                                std::span<const int> frame_indices, const SequenceOptions& options);
// The frames of one clip's view (ClipFrames).
SequenceSummary render_sequence(const ClipView& view, Renderer& renderer,
                                std::span<const int> frame_indices, const SequenceOptions& options);

}  // namespace kinema::render
