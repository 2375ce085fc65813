// Sound for the audio tests (speech in the video, issue 25): WAV files of sine tones written
// here, and a video's streams and audio read back through Debian's ffprobe and ffmpeg
// (scripts/bootstrap.sh), which kinema itself never runs.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/test_support.h"

namespace kinema::test {

// Skips the test when the ffmpeg and ffprobe programs are missing, or fails it when CI is set.
#define KINEMA_REQUIRE_FFMPEG()                                                               \
  do {                                                                                        \
    if (std::system("ffmpeg -version >/dev/null 2>&1 && ffprobe -version >/dev/null 2>&1")) { \
      if (std::getenv("CI")) FAIL() << "ffmpeg/ffprobe are missing and CI is set";            \
      GTEST_SKIP() << "ffmpeg/ffprobe are missing (Debian's ffmpeg)";                         \
    }                                                                                         \
  } while (0)

// A tone: `seconds` of a sine of `frequency_hz` (0: silence) at `amplitude` of full scale.
struct Tone {
  double frequency_hz = 440.0;
  double seconds = 1.0;
  double amplitude = 0.5;
};

// A 16-bit PCM WAV of the tones one after another, the same in every channel.
inline void write_wav(const std::string& path, const std::vector<Tone>& tones, int rate = 44100,
                      int channels = 1) {
  std::vector<std::int16_t> samples;
  for (const Tone& tone : tones) {
    const long count = std::lround(tone.seconds * rate);
    for (long i = 0; i < count; ++i) {
      const double value =
          tone.amplitude * std::sin(2 * M_PI * tone.frequency_hz * double(i) / rate);
      for (int c = 0; c < channels; ++c)
        samples.push_back(std::int16_t(std::lround(value * 32767)));
    }
  }
  std::ofstream out(path, std::ios::binary);
  const auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  const auto u16 = [&](std::uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
  const std::uint32_t bytes = std::uint32_t(samples.size() * 2);
  out.write("RIFF", 4), u32(36 + bytes), out.write("WAVEfmt ", 8), u32(16), u16(1);
  u16(std::uint16_t(channels)), u32(std::uint32_t(rate)), u32(std::uint32_t(rate * channels * 2));
  u16(std::uint16_t(channels * 2)), u16(16), out.write("data", 4), u32(bytes);
  out.write(reinterpret_cast<const char*>(samples.data()), std::streamsize(bytes));
}

// One stream as ffprobe reads it: its type, codec, channels, and how long it lasts in
// seconds: MP4's stream duration, or in Matroska and WebM its DURATION tag (where it ends)
// less its start time. An audio track in Matroska moves the video's start a little later:
// the encoder's priming samples (AAC's 1024, Opus's 312) come before the first frame's.
struct StreamInfo {
  std::string type, codec;
  int channels = 0;
  double seconds = -1;
  double start_seconds = 0, end_seconds = -1;  // the latter from the DURATION tag
};

inline std::vector<StreamInfo> probe_streams(const std::string& path) {
  const auto [out, status] = shell(
      "ffprobe -v error -show_entries stream=codec_type,codec_name,channels,duration,start_time:"
      "stream_tags=DURATION -of default=noprint_wrappers=1 '" +
      path + "'");
  EXPECT_EQ(status, 0) << out;
  std::vector<StreamInfo> streams;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) continue;
    const std::string key = line.substr(0, equals), value = line.substr(equals + 1);
    if (key == "codec_name") streams.emplace_back().codec = value;
    if (streams.empty()) continue;
    StreamInfo& stream = streams.back();
    if (key == "codec_type") stream.type = value;
    if (key == "channels") stream.channels = std::stoi(value);
    if (key == "duration" && value != "N/A") stream.seconds = std::stod(value);
    if (key == "start_time" && value != "N/A") stream.start_seconds = std::stod(value);
    if (key == "TAG:DURATION") {  // HH:MM:SS.fraction
      int hours = 0, minutes = 0;
      double seconds = 0;
      if (std::sscanf(value.c_str(), "%d:%d:%lf", &hours, &minutes, &seconds) == 3)
        stream.end_seconds = hours * 3600.0 + minutes * 60.0 + seconds;
    }
  }
  for (StreamInfo& stream : streams)
    if (stream.seconds < 0 && stream.end_seconds >= 0)
      stream.seconds = stream.end_seconds - stream.start_seconds;
  return streams;
}

// A file's first audio stream decoded by ffmpeg to float samples at 48 kHz, one vector a
// channel.
struct DecodedAudio {
  static constexpr int rate = 48000;
  std::vector<std::vector<float>> channels;

  // The RMS of channel `c` from t0 to t1 seconds.
  double rms(int c, double t0, double t1) const {
    const std::vector<float>& s = channels.at(std::size_t(c));
    const std::size_t a = std::size_t(t0 * rate), b = std::min(s.size(), std::size_t(t1 * rate));
    double sum = 0;
    for (std::size_t i = a; i < b; ++i) sum += double(s[i]) * s[i];
    return b > a ? std::sqrt(sum / double(b - a)) : -1;
  }
  // The frequency of a sine in channel `c` from t0 to t1 seconds, from its zero crossings.
  double frequency_hz(int c, double t0, double t1) const {
    const std::vector<float>& s = channels.at(std::size_t(c));
    const std::size_t a = std::size_t(t0 * rate), b = std::min(s.size(), std::size_t(t1 * rate));
    int crossings = 0;
    for (std::size_t i = a + 1; i < b; ++i) crossings += (s[i - 1] < 0) != (s[i] < 0);
    return crossings / (2.0 * (t1 - t0));
  }
};

inline DecodedAudio decode_audio(const std::string& path, int channel_count) {
  const std::string raw = path + ".f32";
  const auto [out, status] =
      shell("ffmpeg -v error -y -i '" + path +
            "' -map 0:a:0 -f f32le -acodec pcm_f32le -ar 48000 '" + raw + "'");
  EXPECT_EQ(status, 0) << out;
  std::ifstream in(raw, std::ios::binary);
  std::vector<float> interleaved;
  float sample = 0;
  while (in.read(reinterpret_cast<char*>(&sample), sizeof sample)) interleaved.push_back(sample);
  std::remove(raw.c_str());
  DecodedAudio audio;
  audio.channels.resize(std::size_t(channel_count));
  for (std::size_t i = 0; i < interleaved.size(); ++i)
    audio.channels[i % std::size_t(channel_count)].push_back(interleaved[i]);
  return audio;
}

}  // namespace kinema::test
