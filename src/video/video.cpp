#include "kinema/video/video.h"

#include <unistd.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "audio_track.h"
#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/render/frame_slots.h"

namespace kinema::render {
namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct FrameDeleter {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct PacketDeleter {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};
struct CodecDeleter {
  void operator()(AVCodecContext* codec) const { avcodec_free_context(&codec); }
};
struct ScalerDeleter {
  void operator()(SwsContext* scaler) const { sws_freeContext(scaler); }
};
struct GraphDeleter {
  void operator()(AVFilterGraph* graph) const { avfilter_graph_free(&graph); }
};
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using CodecPtr = std::unique_ptr<AVCodecContext, CodecDeleter>;
using ScalerPtr = std::unique_ptr<SwsContext, ScalerDeleter>;
using GraphPtr = std::unique_ptr<AVFilterGraph, GraphDeleter>;

FramePtr make_frame(AVPixelFormat format, int width, int height) {
  FramePtr frame(av_frame_alloc());
  if (!frame) throw std::bad_alloc();
  frame->format = format;
  frame->width = width;
  frame->height = height;
  if (const int result = av_frame_get_buffer(frame.get(), 0); result < 0)
    throw std::runtime_error("cannot allocate a video frame: " + av_error_text(result));
  return frame;
}

AVRational frame_rate_of(double frames_per_second) {
  // 30 is 30/1, 29.97 is 2997/100, 23.976 is 2997/125: exact for any rate typed in decimals.
  return av_d2q(frames_per_second, 1'000'000);
}

bool is_h264(VideoFormat format) {
  return format == VideoFormat::mp4 || format == VideoFormat::mkv;
}

// ---------------------------------------------------------------------------------------------
// The container, written through an AtomicFile by a custom AVIOContext over its descriptor:
// the muxer never opens a path of its own, so it cannot be led through a planted symlink.

class Output {
 public:
  Output(const VideoOptions& options) : file_(options.path) {
    const char* muxer = options.format == VideoFormat::mp4    ? "mp4"
                        : options.format == VideoFormat::mkv  ? "matroska"
                        : options.format == VideoFormat::webm ? "webm"
                                                              : "gif";
    if (avformat_alloc_output_context2(&context_, nullptr, muxer, nullptr) < 0 || !context_)
      throw std::runtime_error(std::string("FFmpeg has no ") + muxer + " muxer");
    constexpr int buffer_size = 1 << 16;
    auto* buffer = static_cast<unsigned char*>(av_malloc(buffer_size));
    if (!buffer) throw std::bad_alloc();
    io_ = avio_alloc_context(buffer, buffer_size, 1, this, &Output::read, &Output::write,
                             &Output::seek);
    if (!io_) {
      av_free(buffer);
      throw std::bad_alloc();
    }
    context_->pb = io_;
    // Bit-exact: no random IDs (Matroska and WebM draw a segment and track UID otherwise),
    // so that the same video made twice, or by another shard, is the same bytes.
    context_->flags |= AVFMT_FLAG_CUSTOM_IO | AVFMT_FLAG_BITEXACT;
    // MP4's faststart moves the index to the front when the trailer is written, reading the
    // file back through a second context that it opens by this name: the temporary file.
    context_->url = av_strdup(file_.temporary_path().c_str());
  }
  ~Output() {
    if (io_) av_freep(&io_->buffer);
    avio_context_free(&io_);
    avformat_free_context(context_);
  }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  AVFormatContext* context() { return context_; }
  const std::string& path() const { return file_.path(); }
  // Bytes written so far; after commit(), the file's size.
  long long bytes_written() const { return bytes_; }

  // After every muxer call: a failed write is reported as the system said it (a full disk is
  // "No space left on device"), whatever the muxer made of it; any other failure by `what`.
  void check(int result, const char* what) {
    if (write_error_) file_.cannot_write(write_error_);
    if (result < 0)
      fail_at(file_.path(), 0,
              std::string("cannot write the video (") + what + "): " + av_error_text(result));
  }

  void commit() {
    avio_flush(io_);
    check(io_->error, "flushing");
    // The file's size: faststart wrote most of it twice.
    struct stat status {};
    if (::fstat(file_.descriptor(), &status) == 0) bytes_ = status.st_size;
    file_.commit();
  }

 private:
  static int write(void* opaque, std::uint8_t* data, int size) {
    auto* self = static_cast<Output*>(opaque);
    int done = 0;
    while (done < size) {
      const ssize_t n = ::write(self->file_.descriptor(), data + done, std::size_t(size - done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (!self->write_error_) self->write_error_ = n == 0 ? EIO : errno;
        return AVERROR(self->write_error_);
      }
      done += int(n);
    }
    self->bytes_ += size;
    return size;
  }
  static int read(void* opaque, std::uint8_t* data, int size) {
    auto* self = static_cast<Output*>(opaque);
    for (;;) {
      const ssize_t n = ::read(self->file_.descriptor(), data, std::size_t(size));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return AVERROR(errno);
      return n == 0 ? AVERROR_EOF : int(n);
    }
  }
  static std::int64_t seek(void* opaque, std::int64_t offset, int whence) {
    auto* self = static_cast<Output*>(opaque);
    const int fd = self->file_.descriptor();
    if (whence & AVSEEK_SIZE) {
      struct stat status {};
      return ::fstat(fd, &status) == 0 ? std::int64_t(status.st_size) : AVERROR(errno);
    }
    const off_t position = ::lseek(fd, off_t(offset), whence & ~AVSEEK_FORCE);
    return position < 0 ? AVERROR(errno) : std::int64_t(position);
  }

  AtomicFile file_;
  AVFormatContext* context_ = nullptr;
  AVIOContext* io_ = nullptr;
  int write_error_ = 0;
  std::atomic<long long> bytes_{0};  // read by the progress report on the calling thread
};

// ---------------------------------------------------------------------------------------------
// The codec and its stream.

class Encoder {
 public:
  Encoder(const VideoOptions& options, int width, int height, Output& output)
      : output_(output), packet_(av_packet_alloc()) {
    if (!packet_) throw std::bad_alloc();
    const char* name = is_h264(options.format)               ? "libx264"
                       : options.format == VideoFormat::webm ? "libvpx-vp9"
                                                             : "gif";
    const AVCodec* codec = avcodec_find_encoder_by_name(name);
    if (!codec) throw std::runtime_error(std::string("FFmpeg has no ") + name + " encoder");
    codec_.reset(avcodec_alloc_context3(codec));
    if (!codec_) throw std::bad_alloc();
    const AVRational rate = frame_rate_of(options.frames_per_second);
    codec_->width = width;
    codec_->height = height;
    codec_->time_base = av_inv_q(rate);  // one tick per frame: timestamps are frame numbers
    codec_->framerate = rate;
    codec_->sample_aspect_ratio = {1, 1};
    codec_->thread_count = options.threads;
    if (options.format == VideoFormat::gif) {
      codec_->pix_fmt = AV_PIX_FMT_PAL8;
    } else {
      codec_->pix_fmt = AV_PIX_FMT_YUV420P;
      // The frames are sRGB; the YUV conversion uses BT.709's matrix in limited range (see
      // make_scaler), and the stream says so, so that players convert back the same way.
      codec_->color_primaries = AVCOL_PRI_BT709;
      codec_->color_trc = AVCOL_TRC_IEC61966_2_1;
      codec_->colorspace = AVCOL_SPC_BT709;
      codec_->color_range = AVCOL_RANGE_MPEG;
    }
    AVDictionary* settings = nullptr;
    if (is_h264(options.format)) {
      const int crf = options.crf >= 0 ? options.crf : default_h264_crf;
      av_dict_set(&settings, "crf", std::to_string(crf).c_str(), 0);
      av_dict_set(&settings, "preset",
                  options.preset.empty() ? default_h264_preset : options.preset.c_str(), 0);
    } else if (options.format == VideoFormat::webm) {
      // Constant quality: crf with a bit rate of 0. "realtime" with cpu-used 8 is libvpx's
      // fastest mode; row-mt spreads each frame's rows over the threads.
      const int crf = options.crf >= 0 ? options.crf : default_vp9_crf;
      av_dict_set(&settings, "crf", std::to_string(crf).c_str(), 0);
      av_dict_set(&settings, "b", "0", 0);
      av_dict_set(&settings, "deadline", "realtime", 0);
      av_dict_set(&settings, "cpu-used", "8", 0);
      av_dict_set(&settings, "row-mt", "1", 0);
    }
    if (output_.context()->oformat->flags & AVFMT_GLOBALHEADER)
      codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    const int opened = avcodec_open2(codec_.get(), codec, &settings);
    av_dict_free(&settings);
    if (opened < 0)
      fail_at(output_.path(), 0,
              std::string("cannot open the ") + name + " encoder: " + av_error_text(opened));

    stream_ = avformat_new_stream(output_.context(), nullptr);
    if (!stream_) throw std::bad_alloc();
    stream_->time_base = codec_->time_base;  // a wish: the muxer may choose a finer one
    stream_->avg_frame_rate = rate;
    stream_->r_frame_rate = rate;
    if (avcodec_parameters_from_context(stream_->codecpar, codec_.get()) < 0)
      throw std::runtime_error("cannot copy the codec's parameters to the stream");
  }

  void write_header(const VideoOptions& options, int frame_count) {
    // The audio's stream comes second, so that a video without audio is the same bytes as
    // one made before audio was added; its inputs are opened (and refused) here, before the
    // first frame is rendered, and before the muxer's settings are made (which would be
    // left behind by a refusal).
    if (!options.audio.empty())
      audio_ =
          std::make_unique<AudioTrack>(options, output_.context(), codec_->time_base, frame_count);
    AVDictionary* settings = nullptr;
    // The index at the front: the file plays while it downloads.
    if (options.format == VideoFormat::mp4) av_dict_set(&settings, "movflags", "+faststart", 0);
    if (options.format == VideoFormat::gif) {
      av_dict_set(&settings, "loop", "0", 0);  // forever
      // The muxer shows the last frame as long as the one before it unless told: it lasts
      // from its rounded start to the rounded end of the clip.
      const auto hundredths = [&](int frame) {
        return av_rescale_q(frame, codec_->time_base, {1, 100});
      };
      av_dict_set(&settings, "final_delay",
                  std::to_string(hundredths(frame_count) - hundredths(frame_count - 1)).c_str(), 0);
    }
    const int result = avformat_write_header(output_.context(), &settings);
    av_dict_free(&settings);
    output_.check(result, "header");
  }

  // Frame `frame->pts` (its number) into the codec and its packets into the file; null
  // flushes the codec's delayed frames.
  void send(AVFrame* frame) {
    const int sent = avcodec_send_frame(codec_.get(), frame);
    if (sent < 0) fail_at(output_.path(), 0, "cannot encode a frame: " + av_error_text(sent));
    for (;;) {
      const int received = avcodec_receive_packet(codec_.get(), packet_.get());
      if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
      if (received < 0)
        fail_at(output_.path(), 0, "cannot encode a frame: " + av_error_text(received));
      // Every frame lasts one tick, the last one included, so the file lasts exactly
      // frame_count / frames_per_second. In a coarser stream time base (GIF's hundredths,
      // Matroska's milliseconds) a frame lasts from its rounded start to the next one's, so
      // that rounding never adds up.
      const std::int64_t pts = packet_->pts;
      packet_->stream_index = stream_->index;
      av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
      packet_->duration = av_rescale_q(pts + 1, codec_->time_base, stream_->time_base) -
                          av_rescale_q(pts, codec_->time_base, stream_->time_base);
      output_.check(av_interleaved_write_frame(output_.context(), packet_.get()), "frame");
    }
    // The audio heard up to the next frame: the muxer interleaves the two by time.
    if (audio_ && frame) audio_->encode_until(frame->pts + 1, write_audio());
  }

  void finish() {
    send(nullptr);
    if (audio_) audio_->finish(write_audio());
    output_.check(av_write_trailer(output_.context()), "trailer");
  }

 private:
  AudioTrack::Writer write_audio() {
    return [this](AVPacket* packet) {
      output_.check(av_interleaved_write_frame(output_.context(), packet), "audio");
    };
  }

  Output& output_;
  CodecPtr codec_;
  PacketPtr packet_;
  AVStream* stream_ = nullptr;
  std::unique_ptr<AudioTrack> audio_;
};

// ---------------------------------------------------------------------------------------------
// RGB to YUV 4:2:0, one converter per worker (a SwsContext is not shared between threads).

ScalerPtr make_scaler(int width, int height, AVPixelFormat from) {
  ScalerPtr scaler(sws_getContext(width, height, from, width, height, AV_PIX_FMT_YUV420P,
                                  SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
  if (!scaler) throw std::runtime_error("cannot convert RGB to YUV at this size");
  // BT.709 in limited range, as the stream is tagged (swscale's default matrix is BT.601).
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(scaler.get(), bt709, /*srcRange=*/1, bt709, /*dstRange=*/0, 0, 1 << 16,
                           1 << 16);
  return scaler;
}

// ---------------------------------------------------------------------------------------------
// The GIF's palette: one for the whole clip, from FFmpeg's palettegen over a sample of its
// frames (the figure's colours, the floor and its shadow are the same throughout), then
// paletteuse to map every frame to it.

AVFilterContext* add_filter(AVFilterGraph* graph, const char* filter, const char* name,
                            const std::string& arguments) {
  AVFilterContext* context = nullptr;
  const int result = avfilter_graph_create_filter(&context, avfilter_get_by_name(filter), name,
                                                  arguments.c_str(), nullptr, graph);
  if (result < 0)
    throw std::runtime_error(std::string("cannot make the ") + filter +
                             " filter: " + av_error_text(result));
  return context;
}

void link(AVFilterContext* from, AVFilterContext* to, unsigned to_pad = 0) {
  if (avfilter_link(from, 0, to, to_pad) < 0) throw std::runtime_error("cannot link filters");
}

std::string source_arguments(int width, int height, AVPixelFormat format, AVRational time_base) {
  return "video_size=" + std::to_string(width) + "x" + std::to_string(height) +
         ":pix_fmt=" + std::to_string(int(format)) + ":time_base=" + std::to_string(time_base.num) +
         "/" + std::to_string(time_base.den) + ":pixel_aspect=1/1";
}

void configure(AVFilterGraph* graph) {
  if (const int result = avfilter_graph_config(graph, nullptr); result < 0)
    throw std::runtime_error("cannot configure the GIF filters: " + av_error_text(result));
}

// Frames in, the palette (a 16x16 image of 256 colours) out.
class PaletteMaker {
 public:
  PaletteMaker(int width, int height, AVRational time_base) : graph_(avfilter_graph_alloc()) {
    if (!graph_) throw std::bad_alloc();
    source_ = add_filter(graph_.get(), "buffer", "in",
                         source_arguments(width, height, AV_PIX_FMT_RGB24, time_base));
    AVFilterContext* palette = add_filter(graph_.get(), "palettegen", "palettegen",
                                          "max_colors=" + std::to_string(gif_palette_colours));
    sink_ = add_filter(graph_.get(), "buffersink", "out", "");
    link(source_, palette);
    link(palette, sink_);
    configure(graph_.get());
  }
  void add(AVFrame* frame) {
    if (av_buffersrc_add_frame_flags(source_, frame, AV_BUFFERSRC_FLAG_KEEP_REF) < 0)
      throw std::runtime_error("palettegen refused a frame");
  }
  FramePtr palette() {
    if (av_buffersrc_add_frame(source_, nullptr) < 0) throw std::runtime_error("palettegen: EOF");
    FramePtr palette(av_frame_alloc());
    if (const int result = av_buffersink_get_frame(sink_, palette.get()); result < 0)
      throw std::runtime_error("palettegen made no palette: " + av_error_text(result));
    return palette;
  }

 private:
  GraphPtr graph_;
  AVFilterContext* source_ = nullptr;
  AVFilterContext* sink_ = nullptr;
};

// RGB frames in, frames of palette indices out, through paletteuse with the clip's palette.
class PaletteMapper {
 public:
  PaletteMapper(int width, int height, AVRational time_base, AVFrame* palette)
      : graph_(avfilter_graph_alloc()) {
    if (!graph_) throw std::bad_alloc();
    source_ = add_filter(graph_.get(), "buffer", "in",
                         source_arguments(width, height, AV_PIX_FMT_RGB24, time_base));
    AVFilterContext* palette_source =
        add_filter(graph_.get(), "buffer", "palette",
                   source_arguments(palette->width, palette->height, AVPixelFormat(palette->format),
                                    time_base));
    // No dithering: the palette shades kinema's capsules without visible bands, and dither
    // patterns change from frame to frame where the picture hardly does, which the GIF
    // pays for (bench/RESULTS.md, "GIF: 15 frames/s and 128 colours"). diff_mode=rectangle
    // re-maps only the part of each frame that changed.
    AVFilterContext* mapper =
        add_filter(graph_.get(), "paletteuse", "paletteuse", "dither=none:diff_mode=rectangle");
    sink_ = add_filter(graph_.get(), "buffersink", "out", "");
    link(source_, mapper, 0);
    link(palette_source, mapper, 1);
    link(mapper, sink_);
    configure(graph_.get());
    // The palette is one frame, then the end of its stream: paletteuse keeps using it.
    if (av_buffersrc_add_frame_flags(palette_source, palette, AV_BUFFERSRC_FLAG_KEEP_REF) < 0 ||
        av_buffersrc_add_frame(palette_source, nullptr) < 0)
      throw std::runtime_error("paletteuse refused the palette");
    mapped_.reset(av_frame_alloc());
    if (!mapped_) throw std::bad_alloc();
  }

  // Maps `frame` (null: the end) and hands every frame that comes out to `encoder`.
  void map(AVFrame* frame, Encoder& encoder) {
    if (av_buffersrc_add_frame_flags(source_, frame, frame ? AV_BUFFERSRC_FLAG_KEEP_REF : 0) < 0)
      throw std::runtime_error("paletteuse refused a frame");
    for (;;) {
      const int result = av_buffersink_get_frame(sink_, mapped_.get());
      if (result == AVERROR(EAGAIN) || result == AVERROR_EOF) return;
      if (result < 0) throw std::runtime_error("paletteuse failed: " + av_error_text(result));
      keep_near_colours(mapped_.get());
      encoder.send(mapped_.get());
      av_frame_unref(mapped_.get());
    }
  }

 private:
  // A pixel whose colour is close to what the GIF shows there already keeps that colour's
  // index: the encoder then finds it unchanged, makes it transparent (gifflags transdiff)
  // and crops each frame to the rectangle that changed (offsetting). Sub-pixel shifts of a
  // following camera otherwise change most of the floor's pixels a little in every frame.
  void keep_near_colours(AVFrame* frame) {
    const int width = frame->width, height = frame->height;
    const auto* palette = reinterpret_cast<const std::uint32_t*>(frame->data[1]);
    if (shown_.empty()) {
      shown_.resize(std::size_t(width) * height);
      for (int y = 0; y < height; ++y)
        std::memcpy(&shown_[std::size_t(y) * width],
                    frame->data[0] + std::ptrdiff_t(y) * frame->linesize[0], std::size_t(width));
      return;
    }
    const auto channel = [](std::uint32_t c, int shift) { return int((c >> shift) & 0xff); };
    for (int y = 0; y < height; ++y) {
      std::uint8_t* row = frame->data[0] + std::ptrdiff_t(y) * frame->linesize[0];
      std::uint8_t* shown = &shown_[std::size_t(y) * width];
      for (int x = 0; x < width; ++x) {
        if (row[x] == shown[x]) continue;
        const std::uint32_t a = palette[row[x]], b = palette[shown[x]];
        const int dr = channel(a, 16) - channel(b, 16), dg = channel(a, 8) - channel(b, 8),
                  db = channel(a, 0) - channel(b, 0);
        if (dr * dr + dg * dg + db * db <= tolerance_squared_)
          row[x] = shown[x];
        else
          shown[x] = row[x];
      }
    }
  }

  GraphPtr graph_;
  AVFilterContext* source_ = nullptr;
  AVFilterContext* sink_ = nullptr;
  FramePtr mapped_;
  std::vector<std::uint8_t> shown_;
  // Squared distance in 8-bit RGB: 48 is about 4 levels in each channel, below what shows
  // on kinema's frames (at 100 faint trails follow the figure's edges), and it makes a
  // following camera's GIF much smaller (bench/RESULTS.md, "GIF: 15 frames/s and 128
  // colours").
  static constexpr int tolerance_squared_ = 48;
};

// Frames the palette is made from: evenly spread over the clip, at most this many. The
// colours hardly change along a clip; rendering a sample costs far less than the whole twice.
constexpr int palette_sample_frames = 24;

// ---------------------------------------------------------------------------------------------
// The pipeline.

struct Slot {
  Pixels pixels;
  Image image;
  FramePtr frame;  // what the encoder takes: YUV 4:2:0, or RGB for a GIF
  int frame_index = 0;
};

// A rendered frame into `slot.frame`: RGB24 for a GIF, or through `scaler` to YUV. Only a
// labelled frame goes through an image (the label is drawn into it, image.h); the others are
// converted straight from the renderer's RGBA, which saves a copy of every pixel.
void convert(const VideoFrames& frames, Slot& slot, SwsContext* scaler) {
  AVFrame* frame = slot.frame.get();
  // The encoder may still hold a reference to the frame's last contents.
  if (const int result = av_frame_make_writable(frame); result < 0)
    throw std::runtime_error("cannot allocate a video frame: " + av_error_text(result));
  frame->pts = slot.frame_index;
  const int width = slot.pixels.width, height = slot.pixels.height;
  if (scaler && !frames.picture.label) {
    const std::uint8_t* rgba = slot.pixels.rgba.data();
    const int stride = width * 4;
    sws_scale(scaler, &rgba, &stride, 0, height, frame->data, frame->linesize);
    return;
  }
  frames.source.finish(slot.frame_index, slot.pixels, slot.image);
  const std::uint8_t* rgb = slot.image.data.data();
  const int stride = width * 3;
  if (scaler) {
    sws_scale(scaler, &rgb, &stride, 0, height, frame->data, frame->linesize);
  } else {
    for (int y = 0; y < height; ++y)
      std::memcpy(frame->data[0] + std::ptrdiff_t(y) * frame->linesize[0],
                  rgb + std::ptrdiff_t(y) * stride, std::size_t(stride));
  }
}

// What the three stages share, under one mutex: render (the calling thread) → convert (the
// workers, in any order) → encode (one thread, in frame order).
class Stages : public FrameSlots<Slot> {
 public:
  Stages(int frame_count, int slot_count, const VideoOptions& options, const Output& output)
      : FrameSlots(std::size_t(slot_count), options.progress),
        frame_count_(frame_count),
        output_(output) {}

  void rendered(Slot* slot) {
    std::lock_guard lock(mutex_);
    rendered_.push_back(slot);
    changed_.notify_all();
  }
  // No more frames will be rendered.
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    changed_.notify_all();
  }

  // A worker: the next frame to convert, or null when there is none left or a stage failed.
  Slot* take_rendered() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return error_ || closed_ || !rendered_.empty(); });
    if (error_ || rendered_.empty()) return nullptr;
    Slot* slot = rendered_.front();
    rendered_.pop_front();
    return slot;
  }
  void converted(Slot* slot) {
    std::lock_guard lock(mutex_);
    converted_[slot->frame_index] = slot;
    changed_.notify_all();
  }

  // The encoder: the next frame in order, or null after the last or once a stage failed.
  Slot* take_next() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock,
                  [&] { return error_ || next_ == frame_count_ || converted_.count(next_) > 0; });
    if (error_ || next_ == frame_count_) return nullptr;
    Slot* slot = converted_[next_];
    converted_.erase(next_);
    return slot;
  }
  void encoded(Slot* slot) {
    std::lock_guard lock(mutex_);
    ++next_;
    release_locked(slot);
  }
  void encoder_done() {
    std::lock_guard lock(mutex_);
    encoder_done_ = true;
    changed_.notify_all();
  }

  // The calling thread: waits for the encoder to finish (or give up), reporting progress.
  void wait_for_encoder() {
    std::unique_lock lock(mutex_);
    for (;;) {
      report(lock);
      if (encoder_done_) break;
      changed_.wait(lock);
    }
    report(lock, /*always=*/true);
  }
  int frames_encoded() {
    std::lock_guard lock(mutex_);
    return next_;
  }

 private:
  SequenceProgress progress_locked() const override { return {next_, output_.bytes_written()}; }

  const int frame_count_;
  const Output& output_;
  std::deque<Slot*> rendered_;
  std::map<int, Slot*> converted_;  // by frame index
  bool closed_ = false;
  int next_ = 0;  // the next frame index to encode; frames before it are encoded
  bool encoder_done_ = false;
};

FramePtr make_palette(const VideoFrames& frames, Renderer& renderer, AVRational time_base) {
  const int count = frames.frame_count;
  const int width = frames.picture.width, height = frames.picture.height;
  PaletteMaker maker(width, height, time_base);
  Slot slot;
  slot.frame = make_frame(AV_PIX_FMT_RGB24, width, height);
  const int samples = std::min(count, palette_sample_frames);
  for (int k = 0; k < samples; ++k) {
    slot.frame_index = samples > 1 ? int((long long)k * (count - 1) / (samples - 1)) : 0;
    frames.source.render(renderer, slot.frame_index, slot.pixels);
    convert(frames, slot, nullptr);
    maker.add(slot.frame.get());
  }
  return maker.palette();
}

// The encoder's thread: the converted frames in order into the codec (through the palette
// for a GIF), then the codec's last packets when nothing failed.
void encode_in_order(Stages& stages, Encoder& encoder, PaletteMapper* mapper) {
  try {
    while (Slot* slot = stages.take_next()) {
      if (mapper)
        mapper->map(slot->frame.get(), encoder);
      else
        encoder.send(slot->frame.get());
      stages.encoded(slot);
    }
    if (!stages.error()) {
      if (mapper) mapper->map(nullptr, encoder);
      encoder.finish();
    }
  } catch (...) {
    stages.fail(std::current_exception());
  }
  stages.encoder_done();
}

// A worker: rendered frames, in any order, converted for the encoder.
void convert_rendered(Stages& stages, const VideoFrames& frames, bool gif) {
  try {
    const ScalerPtr scaler =
        gif ? nullptr
            : make_scaler(frames.picture.width, frames.picture.height,
                          frames.picture.label ? AV_PIX_FMT_RGB24 : AV_PIX_FMT_RGBA);
    while (Slot* slot = stages.take_rendered()) {
      convert(frames, *slot, scaler.get());
      stages.converted(slot);
    }
  } catch (...) {
    stages.fail(std::current_exception());
  }
}

// The calling thread, which holds the OpenGL context: every frame rendered in order, until
// a later stage fails.
void render_in_order(Stages& stages, const VideoFrames& frames, Renderer& renderer) {
  try {
    for (int index = 0; index < frames.frame_count; ++index) {
      Slot* slot = stages.take_free();
      if (!slot) break;
      slot->frame_index = index;
      frames.source.render(renderer, index, slot->pixels);
      stages.rendered(slot);
    }
  } catch (...) {
    stages.fail(std::current_exception());
  }
}

}  // namespace

SequenceSummary render_video(const VideoFrames& frames, Renderer& renderer,
                             const VideoOptions& options) {
  if (options.threads < 1) throw std::invalid_argument("render_video: threads must be >= 1");
  const int width = frames.picture.width, height = frames.picture.height;
  check_video_options(options, width, height, frames.picture.transparent);
  const auto started = std::chrono::steady_clock::now();
  av_log_set_level(AV_LOG_ERROR);  // FFmpeg's own chatter stays off kinema's stderr

  const bool gif = options.format == VideoFormat::gif;
  const AVRational time_base = av_inv_q(frame_rate_of(options.frames_per_second));
  Output output(options);
  Encoder encoder(options, width, height, output);
  encoder.write_header(options, frames.frame_count);
  std::unique_ptr<PaletteMapper> mapper;
  if (gif) {
    const FramePtr palette = make_palette(frames, renderer, time_base);
    mapper = std::make_unique<PaletteMapper>(width, height, time_base, palette.get());
  }
  Stages stages(frames.frame_count, 2 * options.threads + 2, options, output);
  for (Slot& slot : stages.slots())
    slot.frame = make_frame(gif ? AV_PIX_FMT_RGB24 : AV_PIX_FMT_YUV420P, width, height);

  std::thread encoding(encode_in_order, std::ref(stages), std::ref(encoder), mapper.get());
  std::vector<std::jthread> workers;
  for (int i = 0; i < options.threads; ++i)
    workers.emplace_back(convert_rendered, std::ref(stages), std::cref(frames), gif);
  render_in_order(stages, frames, renderer);
  stages.close();
  stages.wait_for_encoder();
  encoding.join();
  for (std::jthread& worker : workers) worker.join();
  if (const std::exception_ptr error = stages.error()) std::rethrow_exception(error);

  output.commit();
  return {stages.frames_encoded(), output.bytes_written(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()};
}

namespace {
// An image from write_video's caller into `frame` (RGB24 for a GIF, else through `scaler`).
void convert_image(const Image& image, int width, int height, AVFrame* frame, SwsContext* scaler) {
  if (image.width != width || image.height != height || image.channels != 3)
    throw std::invalid_argument("write_video: a frame is not 8-bit RGB of the video's size");
  if (const int result = av_frame_make_writable(frame); result < 0)
    throw std::runtime_error("cannot allocate a video frame: " + av_error_text(result));
  const std::uint8_t* rgb = image.data.data();
  const int stride = int(image.row_bytes());
  if (scaler) {
    sws_scale(scaler, &rgb, &stride, 0, height, frame->data, frame->linesize);
    return;
  }
  for (int y = 0; y < height; ++y)
    std::memcpy(frame->data[0] + std::ptrdiff_t(y) * frame->linesize[0],
                rgb + std::ptrdiff_t(y) * stride, std::size_t(width) * 3);
}
}  // namespace

SequenceSummary write_video(const VideoOptions& options, int width, int height, int frame_count,
                            const std::function<Image(int)>& frame_at) {
  if (frame_count < 1) throw std::invalid_argument("write_video: no frames");
  check_video_options(options, width, height, /*transparent=*/false);
  const auto started = std::chrono::steady_clock::now();
  av_log_set_level(AV_LOG_ERROR);
  const bool gif = options.format == VideoFormat::gif;
  const AVRational time_base = av_inv_q(frame_rate_of(options.frames_per_second));
  Output output(options);
  Encoder encoder(options, width, height, output);
  encoder.write_header(options, frame_count);
  const FramePtr frame = make_frame(gif ? AV_PIX_FMT_RGB24 : AV_PIX_FMT_YUV420P, width, height);
  const ScalerPtr scaler = gif ? nullptr : make_scaler(width, height, AV_PIX_FMT_RGB24);
  std::unique_ptr<PaletteMapper> mapper;
  if (gif) {
    PaletteMaker maker(width, height, time_base);
    const int samples = std::min(frame_count, palette_sample_frames);
    for (int k = 0; k < samples; ++k) {
      const int index = samples > 1 ? int((long long)k * (frame_count - 1) / (samples - 1)) : 0;
      convert_image(frame_at(index), width, height, frame.get(), nullptr);
      frame->pts = index;
      maker.add(frame.get());
    }
    const FramePtr palette = maker.palette();
    mapper = std::make_unique<PaletteMapper>(width, height, time_base, palette.get());
  }
  for (int index = 0; index < frame_count; ++index) {
    convert_image(frame_at(index), width, height, frame.get(), scaler.get());
    frame->pts = index;
    if (mapper)
      mapper->map(frame.get(), encoder);
    else
      encoder.send(frame.get());
    if (options.progress) options.progress({index + 1, output.bytes_written()});
  }
  if (mapper) mapper->map(nullptr, encoder);
  encoder.finish();
  output.commit();
  return {frame_count, output.bytes_written(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()};
}

}  // namespace kinema::render
