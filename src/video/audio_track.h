// The audio track of a video (AudioInput, kinema/render/video.h), the video module's own:
// each input decoded and resampled (libswresample) to the encoder's rate and channels,
// shifted by its offset, mixed or split into left and right, cut or padded with silence to
// the video's length, and encoded, in step with the video's frames so that the muxer
// interleaves the two (av_interleaved_write_frame) from a short queue.
#pragma once

extern "C" {
#include <libavformat/avformat.h>
}

#include <cstdint>
#include <functional>
#include <memory>

#include "kinema/render/video.h"

namespace kinema::render {

class AudioTrack {
 public:
  // Opens every input of `options.audio` (InputError "path: what is wrong" for a file that
  // cannot be read, has no audio stream or cannot be decoded) and the encoder, and adds the
  // track's stream to `container`, whose header is not written yet. The track lasts
  // `frame_count` ticks of `video_time_base`: as long as the video.
  AudioTrack(const VideoOptions& options, AVFormatContext* container, AVRational video_time_base,
             std::int64_t frame_count);
  ~AudioTrack();
  AudioTrack(const AudioTrack&) = delete;
  AudioTrack& operator=(const AudioTrack&) = delete;

  // Each packet, its stream index and timestamps set for the container, goes to `write`.
  using Writer = std::function<void(AVPacket*)>;
  // Encodes the audio that is heard before video frame `frame` starts (whole codec frames).
  void encode_until(std::int64_t frame, const Writer& write);
  // The rest of the audio, to the video's end, and the encoder's delayed packets.
  void finish(const Writer& write);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace kinema::render
