// A clip rendered to one video file (MP4, MKV, WebM) or animated GIF through FFmpeg's own
// libraries (libavformat, libavcodec, libswscale, libavfilter; libswresample for the audio,
// audio_track.h), never an ffmpeg binary. Audio (VideoOptions::audio) is a second stream.
// Its own library (kinema_video), so that the rest of kinema stays free of FFmpeg.
//
// The pipeline is render_sequence's with an encoder at its end: the calling thread renders
// (one OpenGL context), a pool of workers labels each frame and converts it (RGB to YUV
// 4:2:0 for H.264 and VP9), and one encoder thread takes the frames in order and hands them
// to the codec, which has threads of its own (x264's frame threads, libvpx's row threads).
// A fixed set of frame buffers sits between them, so memory stays bounded.
//
// Time: frame i of the clip is shown at i / frames_per_second, exactly: the codec's time
// base is 1/frames_per_second (a rational, so 29.97 is 2997/100) and every frame lasts
// one tick, so the file lasts frame_count / frames_per_second.
//
// The file is written through an AtomicFile (file.h): a temporary file beside it, renamed
// into place when the trailer is written and the file synced; on any error, and on an
// interruption, the temporary file is removed, and nothing appears under the final name.
#pragma once

#include <functional>

#include "kinema/image/image.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/renderer.h"
#include "kinema/render/sequence.h"
#include "kinema/render/video.h"

namespace kinema::render {

// The frames of one video: what draws them (ClipFrames for one clip, a SceneView for several
// motions), how many there are, and the picture they make: its size, whether it is
// transparent, and whether finish() draws on it (the label), so that a frame must be
// converted from its finished image rather than straight from the rendered pixels.
struct VideoFrames {
  const FrameSource& source;
  int frame_count = 0;
  const ClipOptions& picture;
};

// Renders every frame of `frames`, in order, into the video `options.path`. The first error,
// in rendering, converting, encoding or writing, stops the run and is rethrown here; the
// temporary file is removed then, and the final name is never touched. A write error is
// InputError "path: cannot write: <reason>" (e.g. "No space left on device").
SequenceSummary render_video(const VideoFrames& frames, Renderer& renderer,
                             const VideoOptions& options);

// The frames `frame_at` draws, 8-bit RGB of width x height, into the video `options.path`:
// frame i is frame_at(i), asked for in order on the calling thread (and, for a GIF, for a
// sample of frames first, for the palette). For pictures that are not a FrameSource's
// (kinema strip's video); written atomically and checked as render_video, but serially.
SequenceSummary write_video(const VideoOptions& options, int width, int height, int frame_count,
                            const std::function<Image(int)>& frame_at);

}  // namespace kinema::render
