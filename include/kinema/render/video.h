// The videos kinema writes (MP4, MKV, WebM, animated GIF): their formats, options,
// defaults and checks, which need no FFmpeg and stay in the program. The writers are
// FFmpeg's part, in the module kinema_video.so (kinema/video/video.h, video_module.h).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/render/sequence.h"

namespace kinema::render {

enum class VideoFormat {
  mp4,   // H.264 (libx264), yuv420p, MP4 with its index at the front (plays while it loads)
  mkv,   // H.264 (libx264), yuv420p, Matroska
  webm,  // VP9 (libvpx-vp9), yuv420p, WebM
  gif,   // animated GIF, one palette for the clip, looping forever
};

// The format a file name's extension names (.mp4, .mkv, .webm, .gif, in any case), or none.
std::optional<VideoFormat> video_format_for_path(std::string_view path);
const char* video_format_name(VideoFormat format);  // "MP4", "GIF", ...

// H.264's constant rate factor: 18 is close to visually lossless; kinema's pictures (flat
// colours, smooth shading) look clean at 20 and decode to within 35 dB PSNR of the PNGs
// (tests/video/video_test.cpp). 0 to 51, lower is better and larger.
inline constexpr int default_h264_crf = 20;
// VP9's constant quality (crf with a bit rate of 0): 0 to 63. 32 gives slightly better
// PSNR against the PNG frames than H.264 at 20, in a somewhat larger file (the sample at
// 640x480).
inline constexpr int default_vp9_crf = 32;
// x264's speed preset: veryfast, nearly as small as the slower presets for less CPU, where
// the faster ones make files far larger (bench/RESULTS.md, "MP4: x264 at veryfast").
inline constexpr const char* default_h264_preset = "veryfast";
// The frame rate a video gets unless told: 30 frames/s for MP4, MKV and WebM; 15 for a GIF,
// whose every frame pays for each pixel that changed, and a following camera moves the
// floor's grid under the figure in every frame. 15 frames/s is what GIFs on the web commonly
// use; a walk still reads as smooth motion (bench/RESULTS.md, "GIF: 15 frames/s and 128
// colours").
double default_frames_per_second(VideoFormat format);
// The colours of a GIF's palette. 128 shade kinema's capsules and the grid without visible
// bands (64 band the orange and blue limbs), in a smaller file than 256 (bench/RESULTS.md,
// "GIF: 15 frames/s and 128 colours").
inline constexpr int gif_palette_colours = 128;
// The highest GIF frame rate: GIF counts delays in hundredths of a second, and browsers
// show a delay under 2/100 s as 1/10 s, so faster GIFs would play slower.
inline constexpr double max_gif_frames_per_second = 50.0;

// Speech beside the motion (gesture research: GENEA's main agent and interlocutor): sound
// files muxed into the video as one audio track. MP4 and MKV take AAC (FFmpeg's own
// encoder: every build has it, and every player plays AAC in MP4), WebM takes Opus (its only
// audio codec beside Vorbis; libopus when FFmpeg has it, else FFmpeg's own). A GIF has no
// sound.
struct AudioInput {
  std::string path;  // any file FFmpeg's demuxers read (WAV, FLAC, MP3, Ogg, ...): its audio
  // Sample 0 of the file is heard with the video's first frame, shifted by this: positive,
  // the audio starts this many seconds later (silence before it); negative, its first
  // -offset_seconds are left out.
  double offset_seconds = 0.0;
};

enum class AudioChannels {
  mix,    // the inputs summed into one track: mono when every input is, else stereo
  split,  // stereo: the first input (downmixed to mono) on the left, the second on the right
};
std::optional<AudioChannels> audio_channels_from_name(std::string_view name);  // "mix", "split"
const char* to_string(AudioChannels channels);

struct VideoOptions {
  std::string path;
  VideoFormat format = VideoFormat::mp4;
  // The clip's frame rate: frame i is shown at i / frames_per_second. Resample the motion
  // to this rate first (fps_warp), so that the video lasts as long as the motion.
  double frames_per_second = default_frames_per_second(VideoFormat::mp4);
  int crf = -1;        // -1: the codec's default above; H.264 0..51, VP9 0..63
  std::string preset;  // x264 preset (ultrafast ... veryslow); empty: default_h264_preset
  // Conversion workers, and the codec's own threads; 1 or more. The file's bytes are the
  // same for the same clip and options, whatever the machine; x264's frame threads change
  // its choices, so an H.264 file is the same bytes for the same `threads` only.
  int threads = 1;
  // Called on the calling thread whenever frames have been encoded since the last call,
  // and once at the end. frames_written counts frames handed to the encoder, bytes_written
  // the bytes written to the file so far.
  std::function<void(const SequenceProgress&)> progress;
  // The audio track, none when empty: cut, or padded with silence, to the video's length.
  std::vector<AudioInput> audio;
  AudioChannels audio_channels = AudioChannels::mix;
};

// Throws InputError ("path: what is wrong", in the library's words) for what the format
// cannot hold: an odd width or height for H.264 and VP9 (yuv420p halves the colour
// resolution, so both must be even: kinema refuses rather than change the picture's size),
// transparency (none of these has an alpha channel kinema writes), a GIF above
// max_gif_frames_per_second, a crf outside the codec's range, an unknown preset, audio for a
// GIF (subject "audio"), an offset that is not a finite number ("audio_offset"), more than
// two inputs to split into left and right ("audio_channels"). Whether the files are sound
// is FFmpeg's to say: the writers check that before the first frame is rendered.
void check_video_options(const VideoOptions& options, int width, int height, bool transparent);

}  // namespace kinema::render
