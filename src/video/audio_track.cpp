#include "audio_track.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/audio_fifo.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinema/base/error.h"

namespace kinema::render {
namespace {

// 48 kHz: Opus's own rate (it takes no 44.1 kHz), and one AAC takes; speech recorded at
// 16 or 44.1 kHz is resampled to it (libswresample), as are the sample format and channels,
// so that inputs of any kind mix sample by sample.
constexpr int track_rate = 48000;
constexpr AVRational track_time_base{1, track_rate};

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct FormatDeleter {
  void operator()(AVFormatContext* format) const { avformat_close_input(&format); }
};
struct CodecDeleter {
  void operator()(AVCodecContext* codec) const { avcodec_free_context(&codec); }
};
struct FrameDeleter {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct PacketDeleter {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
struct ResamplerDeleter {
  void operator()(SwrContext* resampler) const { swr_free(&resampler); }
};
struct FifoDeleter {
  void operator()(AVAudioFifo* fifo) const { av_audio_fifo_free(fifo); }
};
using FormatPtr = std::unique_ptr<AVFormatContext, FormatDeleter>;
using CodecPtr = std::unique_ptr<AVCodecContext, CodecDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using ResamplerPtr = std::unique_ptr<SwrContext, ResamplerDeleter>;
using FifoPtr = std::unique_ptr<AVAudioFifo, FifoDeleter>;

template <typename T>
T* checked_alloc(T* allocated) {
  if (!allocated) throw std::bad_alloc();
  return allocated;
}

// The file's audio stream opened for decoding: InputError "path: what is wrong" otherwise.
FormatPtr open_input(const std::string& path) {
  AVFormatContext* opened = nullptr;
  // Files only: a name such as "http://..." or "concat:a|b" is not a way out of the path.
  AVDictionary* settings = nullptr;
  av_dict_set(&settings, "protocol_whitelist", "file", 0);
  const int result = avformat_open_input(&opened, path.c_str(), nullptr, &settings);
  av_dict_free(&settings);
  if (result == AVERROR_INVALIDDATA)
    fail_at(path, 0, "not a sound file FFmpeg reads (give WAV, FLAC, MP3, Ogg, ...)");
  if (result < 0) fail_at(path, 0, "cannot read the audio: " + av_error_text(result));
  FormatPtr format(opened);
  if (const int found = avformat_find_stream_info(format.get(), nullptr); found < 0)
    fail_at(path, 0, "not a sound file FFmpeg reads: " + av_error_text(found));
  return format;
}

// Sample 0 of the file at offset_seconds of the track, in the track's channels: it pads
// with silence before the file starts and after it ends.
class Source {
 public:
  explicit Source(const AudioInput& input)
      : path_(input.path),
        format_(open_input(input.path)),
        packet_(checked_alloc(av_packet_alloc())),
        frame_(checked_alloc(av_frame_alloc())) {
    const AVCodec* codec = nullptr;
    stream_ = av_find_best_stream(format_.get(), AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
    if (stream_ == AVERROR_STREAM_NOT_FOUND)
      fail_at(path_, 0, "has no audio stream (a video without sound, or not a sound file)");
    if (stream_ < 0 || !codec) fail_at(path_, 0, "FFmpeg has no decoder for its audio");
    decoder_.reset(checked_alloc(avcodec_alloc_context3(codec)));
    const AVCodecParameters* parameters = format_->streams[stream_]->codecpar;
    if (avcodec_parameters_to_context(decoder_.get(), parameters) < 0 ||
        avcodec_open2(decoder_.get(), codec, nullptr) < 0)
      fail_at(path_, 0, std::string("cannot open the ") + codec->name + " decoder");
    if (decoder_->ch_layout.nb_channels < 1 || decoder_->sample_rate < 1)
      fail_at(path_, 0, "its audio has no channels or no sample rate");
    const std::int64_t shift = std::llround(input.offset_seconds * track_rate);
    (shift > 0 ? silence_ : skip_) = std::abs(shift);
  }

  int channel_count() const { return decoder_->ch_layout.nb_channels; }

  // Resamples to float planes of `layout` at the track's rate from now on.
  void start(AVChannelLayout layout) {  // a native layout: a copy owns nothing
    AVChannelLayout from{};
    if (decoder_->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC)
      av_channel_layout_default(&from, decoder_->ch_layout.nb_channels);
    else
      av_channel_layout_copy(&from, &decoder_->ch_layout);
    SwrContext* resampler = nullptr;
    const int made = swr_alloc_set_opts2(&resampler, &layout, AV_SAMPLE_FMT_FLTP, track_rate, &from,
                                         decoder_->sample_fmt, decoder_->sample_rate, 0, nullptr);
    av_channel_layout_uninit(&from);
    resampler_.reset(resampler);
    // A downmix whose gains add up to at most 1: a stereo file of the same speech in both
    // channels comes out of split's mono as loud as it went in, not 3 dB louder.
    if (made >= 0) av_opt_set_double(resampler, "rematrix_maxval", 1.0, 0);
    if (made < 0 || swr_init(resampler) < 0)
      fail_at(path_, 0, "cannot convert its audio to " + std::to_string(track_rate) + " Hz");
    channels_ = layout.nb_channels;
    fifo_.reset(checked_alloc(av_audio_fifo_alloc(AV_SAMPLE_FMT_FLTP, channels_, 4096)));
  }

  // The next `count` samples into `planes` (a channel each, as start's layout).
  void read(int count, float* const* planes) {
    int done = int(std::min<std::int64_t>(silence_, count));
    silence_ -= done;
    for (int c = 0; c < channels_; ++c) std::fill(planes[c], planes[c] + done, 0.0f);
    while (done < count) {
      if (av_audio_fifo_size(fifo_.get()) == 0 && !decode_more()) break;
      const int n = std::min(av_audio_fifo_size(fifo_.get()), count - done);
      std::vector<void*> at(static_cast<std::size_t>(channels_));
      for (int c = 0; c < channels_; ++c) at[std::size_t(c)] = planes[c] + done;
      av_audio_fifo_read(fifo_.get(), at.data(), n);
      done += n;
    }
    for (int c = 0; c < channels_; ++c) std::fill(planes[c] + done, planes[c] + count, 0.0f);
  }

 private:
  // Decodes one more frame into the queue (or the resampler's last samples at the end);
  // false once there is nothing more.
  bool decode_more() {
    if (ended_) return false;
    for (;;) {
      const int received = avcodec_receive_frame(decoder_.get(), frame_.get());
      if (received == 0) {
        queue(const_cast<const std::uint8_t**>(frame_->extended_data), frame_->nb_samples);
        av_frame_unref(frame_.get());
        return true;
      }
      if (received == AVERROR_EOF) {
        queue(nullptr, 0);  // what the resampler holds back
        ended_ = true;
        return true;
      }
      if (received != AVERROR(EAGAIN)) fail_decoding(received);
      send_packet();
    }
  }

  void send_packet() {
    const int read = draining_ ? AVERROR_EOF : av_read_frame(format_.get(), packet_.get());
    if (read == AVERROR_EOF) {
      draining_ = true;
      avcodec_send_packet(decoder_.get(), nullptr);
      return;
    }
    if (read < 0) fail_decoding(read);
    if (packet_->stream_index == stream_) {
      const int sent = avcodec_send_packet(decoder_.get(), packet_.get());
      if (sent < 0 && sent != AVERROR(EAGAIN)) fail_decoding(sent);
    }
    av_packet_unref(packet_.get());
  }

  // Resamples `count` samples (none: flush) into the queue, less those the offset skips.
  void queue(const std::uint8_t** input, int count) {
    const int room = swr_get_out_samples(resampler_.get(), count);
    if (room <= 0) return;
    scratch_.resize(std::size_t(channels_) * std::size_t(room));
    std::vector<std::uint8_t*> out(static_cast<std::size_t>(channels_));
    for (int c = 0; c < channels_; ++c)
      out[std::size_t(c)] = reinterpret_cast<std::uint8_t*>(&scratch_[std::size_t(c) * room]);
    const int made = swr_convert(resampler_.get(), out.data(), room, input, count);
    if (made < 0) fail_decoding(made);
    const int skipped = int(std::min<std::int64_t>(skip_, made));
    skip_ -= skipped;
    std::vector<void*> from(static_cast<std::size_t>(channels_));
    for (int c = 0; c < channels_; ++c)
      from[std::size_t(c)] = &scratch_[std::size_t(c) * room + std::size_t(skipped)];
    if (made > skipped && av_audio_fifo_write(fifo_.get(), from.data(), made - skipped) < 0)
      throw std::bad_alloc();
  }

  [[noreturn]] void fail_decoding(int code) const {
    fail_at(path_, 0, "cannot decode its audio: " + av_error_text(code));
  }

  std::string path_;
  FormatPtr format_;
  CodecPtr decoder_;
  PacketPtr packet_;
  FramePtr frame_;
  ResamplerPtr resampler_;
  FifoPtr fifo_;
  std::vector<float> scratch_;
  int stream_ = -1;
  int channels_ = 0;
  std::int64_t silence_ = 0;  // samples of silence still to give before the file's first
  std::int64_t skip_ = 0;     // samples of the file still to leave out
  bool draining_ = false, ended_ = false;
};

// AAC for MP4 and MKV: FFmpeg's own encoder, in every build. Opus for WebM: libopus, the
// reference encoder, when FFmpeg has it, else FFmpeg's own (experimental, but it plays).
const AVCodec* find_encoder(VideoFormat format) {
  if (format != VideoFormat::webm) return avcodec_find_encoder(AV_CODEC_ID_AAC);
  if (const AVCodec* libopus = avcodec_find_encoder_by_name("libopus")) return libopus;
  return avcodec_find_encoder_by_name("opus");
}

// Float planar when the encoder takes it (FFmpeg's AAC and Opus), else float interleaved
// (libopus): the mix is summed in float either way.
AVSampleFormat sample_format_for(const AVCodec* codec) {
  bool interleaved = false;
  for (const AVSampleFormat* f = codec->sample_fmts; f && *f != AV_SAMPLE_FMT_NONE; ++f) {
    if (*f == AV_SAMPLE_FMT_FLTP) return *f;
    interleaved = interleaved || *f == AV_SAMPLE_FMT_FLT;
  }
  if (!interleaved)
    throw std::runtime_error(std::string("the ") + codec->name + " encoder takes no float samples");
  return AV_SAMPLE_FMT_FLT;
}

}  // namespace

struct AudioTrack::State {
  std::string path;
  std::vector<Source> sources;
  AudioChannels placement = AudioChannels::mix;
  CodecPtr encoder;
  AVStream* stream = nullptr;
  PacketPtr packet{checked_alloc(av_packet_alloc())};
  FramePtr frame{checked_alloc(av_frame_alloc())};
  AVRational video_time_base{1, 1};
  std::int64_t total = 0, written = 0;  // samples
  int frame_size = 0, channels = 0;
  std::vector<float> input, mixed;  // planar, frame_size a channel

  void open_encoder(VideoFormat format, AVFormatContext* container);
  void encode(int count, const Writer& write);
  void mix(int count);
  void send(AVFrame* frame, const Writer& write);
};

AudioTrack::AudioTrack(const VideoOptions& options, AVFormatContext* container,
                       AVRational video_time_base, std::int64_t frame_count)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = options.path;
  s.placement = options.audio_channels;
  s.video_time_base = video_time_base;
  s.total = av_rescale_q(frame_count, video_time_base, track_time_base);
  s.sources.reserve(options.audio.size());
  for (const AudioInput& input : options.audio) s.sources.emplace_back(input);
  // Split: two channels of one input each. Mix: as many as the widest input, at most two
  // (speech is mono; a stereo file keeps its sides).
  s.channels = 2;
  if (s.placement == AudioChannels::mix) {
    s.channels = 1;
    for (const Source& source : s.sources)
      s.channels = std::max(s.channels, source.channel_count());
    s.channels = std::min(s.channels, 2);
  }
  AVChannelLayout each{};
  av_channel_layout_default(&each, s.placement == AudioChannels::split ? 1 : s.channels);
  for (Source& source : s.sources) source.start(each);
  s.open_encoder(options.format, container);
}

AudioTrack::~AudioTrack() = default;

void AudioTrack::State::open_encoder(VideoFormat format, AVFormatContext* container) {
  const AVCodec* codec = find_encoder(format);
  if (!codec) throw std::runtime_error("FFmpeg has no audio encoder for this format");
  encoder.reset(checked_alloc(avcodec_alloc_context3(codec)));
  encoder->sample_fmt = sample_format_for(codec);
  encoder->sample_rate = track_rate;
  av_channel_layout_default(&encoder->ch_layout, channels);
  encoder->time_base = track_time_base;
  // Speech, not music: 64 kb/s a channel for AAC and 48 kb/s for Opus, well above what
  // speech needs to stay clear, and a small part of the video's bytes.
  encoder->bit_rate = std::int64_t(format == VideoFormat::webm ? 48000 : 64000) * channels;
  encoder->flags |= AV_CODEC_FLAG_BITEXACT;                     // the same file for the same inputs
  encoder->strict_std_compliance = FF_COMPLIANCE_EXPERIMENTAL;  // FFmpeg's own Opus
  if (container->oformat->flags & AVFMT_GLOBALHEADER) encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (const int opened = avcodec_open2(encoder.get(), codec, nullptr); opened < 0)
    fail_at(path, 0,
            std::string("cannot open the ") + codec->name + " encoder: " + av_error_text(opened));
  const bool any_size = codec->capabilities & AV_CODEC_CAP_VARIABLE_FRAME_SIZE;
  frame_size = any_size || encoder->frame_size <= 0 ? 1024 : encoder->frame_size;
  input.resize(std::size_t(frame_size) * 2);
  mixed.resize(std::size_t(frame_size) * std::size_t(channels));

  stream = checked_alloc(avformat_new_stream(container, nullptr));
  stream->time_base = encoder->time_base;
  if (avcodec_parameters_from_context(stream->codecpar, encoder.get()) < 0)
    throw std::runtime_error("cannot copy the audio codec's parameters to the stream");
  frame->format = encoder->sample_fmt;
  frame->nb_samples = frame_size;
  frame->sample_rate = track_rate;
  av_channel_layout_copy(&frame->ch_layout, &encoder->ch_layout);
  if (av_frame_get_buffer(frame.get(), 0) < 0) throw std::bad_alloc();
}

// The sources' next `count` samples into `mixed`: summed into every channel (mix), or the
// first on the left and the second on the right (split). A sum past full scale is clipped:
// two speakers seldom talk at once, and scaling every input down would quieten both.
void AudioTrack::State::mix(int count) {
  std::fill(mixed.begin(), mixed.end(), 0.0f);
  const int each = placement == AudioChannels::split ? 1 : channels;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    std::vector<float*> planes;
    for (int c = 0; c < each; ++c) planes.push_back(&input[std::size_t(c) * frame_size]);
    sources[k].read(count, planes.data());
    for (int c = 0; c < each; ++c) {
      const std::size_t to = placement == AudioChannels::split ? k : std::size_t(c);
      float* out = &mixed[to * std::size_t(frame_size)];
      for (int i = 0; i < count; ++i) out[i] += planes[std::size_t(c)][i];
    }
  }
  for (float& sample : mixed) sample = std::clamp(sample, -1.0f, 1.0f);
}

void AudioTrack::State::encode(int count, const Writer& write) {
  mix(count);
  if (const int result = av_frame_make_writable(frame.get()); result < 0) throw std::bad_alloc();
  frame->nb_samples = count;
  for (int c = 0; c < channels; ++c) {
    const float* from = &mixed[std::size_t(c) * std::size_t(frame_size)];
    if (encoder->sample_fmt == AV_SAMPLE_FMT_FLTP) {
      std::copy(from, from + count, reinterpret_cast<float*>(frame->data[c]));
    } else {
      auto* to = reinterpret_cast<float*>(frame->data[0]);
      for (int i = 0; i < count; ++i) to[i * channels + c] = from[i];
    }
  }
  frame->pts = written;
  written += count;
  send(frame.get(), write);
}

void AudioTrack::State::send(AVFrame* samples, const Writer& write) {
  if (const int sent = avcodec_send_frame(encoder.get(), samples); sent < 0)
    fail_at(path, 0, "cannot encode the audio: " + av_error_text(sent));
  for (;;) {
    const int received = avcodec_receive_packet(encoder.get(), packet.get());
    if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
    if (received < 0) fail_at(path, 0, "cannot encode the audio: " + av_error_text(received));
    packet->stream_index = stream->index;
    av_packet_rescale_ts(packet.get(), encoder->time_base, stream->time_base);
    write(packet.get());
  }
}

void AudioTrack::encode_until(std::int64_t frame, const Writer& write) {
  State& s = *state_;
  const std::int64_t until =
      std::min(s.total, av_rescale_q(frame, s.video_time_base, track_time_base));
  while (until - s.written >= s.frame_size) s.encode(s.frame_size, write);
}

void AudioTrack::finish(const Writer& write) {
  State& s = *state_;
  while (s.written < s.total)
    s.encode(int(std::min<std::int64_t>(s.frame_size, s.total - s.written)), write);
  s.send(nullptr, write);
}

}  // namespace kinema::render
