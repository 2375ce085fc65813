// Speech in the video (VideoOptions::audio, `kinema render --audio`): the audio stream
// lasts as long as the video whatever the offset and the file's length, is heard where the
// offset puts it and silent where it is padded, splits into left and right, and refuses
// files that are not sound before anything is written. Sines written here stand in for
// speech; ffprobe and ffmpeg read the videos back (support/audio_support.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/image/image.h"
#include "kinema/video/video.h"
#include "support/audio_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {
namespace fs = std::filesystem;
using test::Tone;

// Video of `seconds` at 30 frames/s, flat grey frames of 64x48, through write_video (the
// writer of scenes and strips).
constexpr double rate = 30.0;

class Audio : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }

  VideoOptions options(const std::string& name, std::vector<AudioInput> audio) const {
    VideoOptions video;
    video.path = dir_ + "/" + name;
    video.format = *video_format_for_path(name);
    video.frames_per_second = rate;
    video.audio = std::move(audio);
    return video;
  }
  static void write(const VideoOptions& video, double seconds) {
    Image grey(64, 48, 3);
    std::fill(grey.data.begin(), grey.data.end(), std::uint8_t(128));
    write_video(video, 64, 48, int(std::lround(seconds * rate)), [&](int) { return grey; });
  }
  std::string wav(const std::string& name, const std::vector<Tone>& tones, int sample_rate = 44100,
                  int channels = 1) const {
    const std::string path = dir_ + "/" + name;
    test::write_wav(path, tones, sample_rate, channels);
    return path;
  }
  std::string dir_;
};

// ffprobe reads a video stream and an audio stream of the codec, the audio within one video
// frame of the video's length.
void expect_audio_as_long_as_video(const std::string& path, const std::string& codec,
                                   double seconds) {
  const std::vector<test::StreamInfo> streams = test::probe_streams(path);
  ASSERT_EQ(streams.size(), 2u) << path;
  EXPECT_EQ(streams[0].type, "video");
  EXPECT_EQ(streams[1].type, "audio");
  EXPECT_EQ(streams[1].codec, codec);
  EXPECT_NEAR(streams[0].seconds, seconds, 0.002);
  EXPECT_LE(std::abs(streams[1].seconds - streams[0].seconds), 1 / rate)
      << "audio " << streams[1].seconds << " s, video " << streams[0].seconds << " s";
  ::testing::Test::RecordProperty(fs::path(path).filename().string() + "_audio_s",
                                  std::to_string(streams[1].seconds));
}

TEST_F(Audio, LastsAsLongAsTheVideoWhateverTheOffsetAndLength) {
  KINEMA_REQUIRE_FFMPEG();
  const std::string longer = wav("long.wav", {{440, 5.0}});
  const std::string shorter = wav("short.wav", {{440, 0.7}}, 16000);
  struct Case {
    const char* name;
    std::string audio;
    double offset;
    const char* codec;
  };
  const std::vector<Case> cases = {
      {"long.mp4", longer, 0.0, "aac"},     {"short.mp4", shorter, 0.0, "aac"},
      {"late.mkv", shorter, 1.5, "aac"},    {"past_end.mp4", shorter, 3.0, "aac"},
      {"early.webm", longer, -1.0, "opus"}, {"skipped_all.webm", shorter, -2.0, "opus"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const VideoOptions video = options(c.name, {{c.audio, c.offset}});
    write(video, 2.0);
    expect_audio_as_long_as_video(video.path, c.codec, 2.0);
  }
}

TEST_F(Audio, IsHeardWhereTheOffsetPutsItAndSilentWherePadded) {
  KINEMA_REQUIRE_FFMPEG();
  // 440 Hz for 0.5 s, then 880 Hz for 0.5 s: which one is heard tells where the file is.
  const std::string two = wav("two.wav", {{440, 0.5}, {880, 0.5}});
  const double sine_rms = 0.5 / std::sqrt(2.0);

  const VideoOptions late = options("late.mp4", {{two, 0.5}});  // silence, 440, 880, silence
  write(late, 2.0);
  const test::DecodedAudio a = test::decode_audio(late.path, 1);
  EXPECT_LT(a.rms(0, 0.0, 0.45), 0.01);
  EXPECT_NEAR(a.rms(0, 0.55, 0.95), sine_rms, 0.1 * sine_rms);
  EXPECT_NEAR(a.frequency_hz(0, 0.55, 0.95), 440, 10);
  EXPECT_NEAR(a.frequency_hz(0, 1.05, 1.45), 880, 10);
  EXPECT_LT(a.rms(0, 1.55, 1.95), 0.01);

  const VideoOptions early = options("early.webm", {{two, -0.5}});  // 880, then silence
  write(early, 1.0);
  const test::DecodedAudio b = test::decode_audio(early.path, 1);
  EXPECT_NEAR(b.rms(0, 0.05, 0.45), sine_rms, 0.1 * sine_rms);
  EXPECT_NEAR(b.frequency_hz(0, 0.05, 0.45), 880, 10);
  EXPECT_LT(b.rms(0, 0.55, 0.95), 0.01);
}

// GENEA's dyadic videos: the main agent's speech on the left, the interlocutor's on the
// right. Only the first given: the right is silent. Mixed: one mono track of both.
TEST_F(Audio, SplitPutsTheFirstOnTheLeftAndTheSecondOnTheRight) {
  KINEMA_REQUIRE_FFMPEG();
  const std::string main_agent = wav("main.wav", {{440, 1.0}});
  const std::string interlocutor = wav("other.wav", {{0, 0.5}, {880, 0.5}}, 48000, 2);

  VideoOptions both = options("both.mkv", {{main_agent, 0}, {interlocutor, 0}});
  both.audio_channels = AudioChannels::split;
  write(both, 1.0);
  EXPECT_EQ(test::probe_streams(both.path).at(1).channels, 2);
  const test::DecodedAudio a = test::decode_audio(both.path, 2);
  EXPECT_NEAR(a.frequency_hz(0, 0.1, 0.9), 440, 10);
  EXPECT_GT(a.rms(0, 0.1, 0.9), 0.3);
  EXPECT_LT(a.rms(1, 0.05, 0.45), 0.01);
  EXPECT_NEAR(a.frequency_hz(1, 0.55, 0.95), 880, 10);

  VideoOptions first_only = options("first.mp4", {{main_agent, 0}});
  first_only.audio_channels = AudioChannels::split;
  write(first_only, 1.0);
  const test::DecodedAudio b = test::decode_audio(first_only.path, 2);
  EXPECT_GT(b.rms(0, 0.1, 0.9), 0.3);
  EXPECT_LT(b.rms(1, 0.1, 0.9), 0.001);

  // Mixed, mono inputs make a mono track; the second starts after the first has ended.
  const VideoOptions mixed =
      options("mixed.mp4", {{main_agent, 0}, {wav("m2.wav", {{880, 1}}), 1}});
  write(mixed, 2.0);
  EXPECT_EQ(test::probe_streams(mixed.path).at(1).channels, 1);
  const test::DecodedAudio c = test::decode_audio(mixed.path, 1);
  EXPECT_NEAR(c.frequency_hz(0, 0.1, 0.9), 440, 10);
  EXPECT_NEAR(c.frequency_hz(0, 1.1, 1.9), 880, 10);
}

// MP3, FLAC and Ogg Vorbis as ffmpeg makes them: read as any sound file FFmpeg reads.
TEST_F(Audio, ReadsMp3FlacAndOgg) {
  KINEMA_REQUIRE_FFMPEG();
  for (const char* extension : {"mp3", "flac", "ogg"}) {
    SCOPED_TRACE(extension);
    const std::string input = dir_ + "/tone." + extension;
    const auto [out, status] = test::shell(
        "ffmpeg -v error -f lavfi -i sine=frequency=660:duration=1:sample_rate=44100 '" + input +
        "'");
    ASSERT_EQ(status, 0) << out;
    const VideoOptions video = options(std::string("from_") + extension + ".mp4", {{input, 0}});
    write(video, 1.0);
    const test::DecodedAudio a = test::decode_audio(video.path, 1);
    EXPECT_NEAR(a.frequency_hz(0, 0.1, 0.9), 660, 10);
  }
}

// "path: what is wrong", and nothing written under the video's name or beside it.
TEST_F(Audio, FilesThatAreNotSoundAreRefusedAndNothingIsWritten) {
  test::write_text(dir_ + "/notes.txt", "not a sound\n");
  const VideoOptions silent = options("silent.mp4", {});
  write(silent, 0.5);  // a video without an audio stream
  struct Case {
    std::string path, message;
  };
  const std::vector<Case> cases = {
      {dir_ + "/notes.txt", "not a sound file FFmpeg reads (give WAV, FLAC, MP3, Ogg, ...)"},
      {silent.path, "has no audio stream (a video without sound, or not a sound file)"},
      {dir_ + "/missing.wav", "cannot read the audio: No such file or directory"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    const VideoOptions video = options("out.mp4", {{c.path, 0}});
    try {
      write(video, 1.0);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.path + ": " + c.message);
    }
    EXPECT_EQ(test::directory_entries(dir_).size(), 2u);  // notes.txt, silent.mp4
  }
}

TEST_F(Audio, OptionsThatCannotHoldItAreRefused) {
  const std::string sound = wav("a.wav", {{440, 0.1}});
  const auto subject_of = [&](const VideoOptions& video) {
    try {
      check_video_options(video, 64, 48, false);
    } catch (const InputError& e) {
      return e.subject();
    }
    return std::string("none");
  };
  EXPECT_EQ(subject_of(options("a.gif", {{sound, 0}})), "audio");
  EXPECT_EQ(subject_of(options("a.mp4", {{sound, std::nan("")}})), "audio_offset");
  VideoOptions three = options("a.mp4", {{sound, 0}, {sound, 0}, {sound, 0}});
  EXPECT_EQ(subject_of(three), "none");  // mixed
  three.audio_channels = AudioChannels::split;
  EXPECT_EQ(subject_of(three), "audio_channels");
}

}  // namespace
}  // namespace kinema::render
