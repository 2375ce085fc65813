// `kinema render --audio` (issue 25, speech in the video) through the binary: one motion's
// speech, a GENEA-style dyad with its two speakers on the left and right, a batch manifest's
// audio column, and bad input as exit status 2 with one line and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "support/audio_support.h"
#include "support/test_support.h"
#include "support/walker_support.h"

namespace kinema {
namespace {

class AudioCli : public test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    test::Walker agent, interlocutor;
    agent.frames_per_second = 60, agent.seconds = 1.0;
    interlocutor.frames_per_second = 30, interlocutor.seconds = 1.0, interlocutor.swing_deg = 40;
    test::write_text(dir + "/agent.bvh", test::walker_bvh(agent));
    test::write_text(dir + "/interlocutor.bvh", test::walker_bvh(interlocutor));
    test::write_wav(dir + "/agent.wav", {{440, 1.5}});
    test::write_wav(dir + "/interlocutor.wav", {{880, 0.5}}, 16000);
    test::write_text(dir + "/notes.txt", "not a sound\n");
  }
};

// ffprobe reads both streams; the audio lasts as long as the video, to one frame.
void expect_both_streams(const std::string& path, int channels) {
  const std::vector<test::StreamInfo> streams = test::probe_streams(path);
  ASSERT_EQ(streams.size(), 2u) << path;
  EXPECT_EQ(streams[0].type, "video");
  EXPECT_EQ(streams[1].type, "audio");
  EXPECT_EQ(streams[1].channels, channels);
  EXPECT_GT(streams[0].seconds, 0.9);
  EXPECT_LE(std::abs(streams[1].seconds - streams[0].seconds), 1 / 30.0)
      << "audio " << streams[1].seconds << " s, video " << streams[0].seconds << " s";
}

TEST_F(AudioCli, OneMotionsSpeechIsCutToTheVideo) {
  KINEMA_REQUIRE_FFMPEG();
  // --audio takes one file: the motion after it is the motion.
  const auto r = run("render --audio agent.wav agent.bvh -o walk.mp4 --size 160x120 -q");
  ASSERT_EQ(r.status, 0) << r.err;
  expect_both_streams(dir + "/walk.mp4", 1);
  const test::DecodedAudio audio = test::decode_audio(dir + "/walk.mp4", 1);
  EXPECT_NEAR(audio.frequency_hz(0, 0.2, 0.8), 440, 10);
}

// GENEA's dyadic video: two agents side by side, the main agent's speech on the left and the
// interlocutor's, half a second late, on the right.
TEST_F(AudioCli, DyadSplitsTheTwoSpeakersIntoLeftAndRight) {
  KINEMA_REQUIRE_FFMPEG();
  const auto r =
      run("render agent.bvh interlocutor.bvh --layout side -o dyad.webm --size 320x120 -q "
          "--audio agent.wav --audio interlocutor.wav --audio-offset 0 --audio-offset 0.5 "
          "--audio-channels split");
  ASSERT_EQ(r.status, 0) << r.err;
  expect_both_streams(dir + "/dyad.webm", 2);
  const test::DecodedAudio audio = test::decode_audio(dir + "/dyad.webm", 2);
  EXPECT_NEAR(audio.frequency_hz(0, 0.1, 0.9), 440, 10);
  EXPECT_LT(audio.rms(1, 0.05, 0.45), 0.01);
  EXPECT_NEAR(audio.frequency_hz(1, 0.55, 0.95), 880, 10);

  // The default mixes; only the first motion's audio is fine.
  ASSERT_EQ(run("render agent.bvh interlocutor.bvh -o mix.mp4 --size 160x120 -q --audio "
                "agent.wav --audio interlocutor.wav")
                .status,
            0);
  expect_both_streams(dir + "/mix.mp4", 1);
  ASSERT_EQ(run("render agent.bvh interlocutor.bvh -o one.mkv --size 160x120 -q --audio agent.wav")
                .status,
            0);
  expect_both_streams(dir + "/one.mkv", 1);
}

TEST_F(AudioCli, ABatchLineListsItsMotionsAudio) {
  KINEMA_REQUIRE_FFMPEG();
  test::write_text(dir + "/jobs.csv",
                   "motions,output,size,audio,audio_offset,audio-channels\n"
                   "agent.bvh;interlocutor.bvh,out/dyad.mp4,160x120,agent.wav;interlocutor.wav,"
                   "0;0.5,split\n"
                   "agent.bvh,out/one.mp4,160x120,agent.wav,,\n");
  const auto r = test::run_kinema("batch jobs.csv -q", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  expect_both_streams(dir + "/out/dyad.mp4", 2);
  expect_both_streams(dir + "/out/one.mp4", 1);
  const test::DecodedAudio audio = test::decode_audio(dir + "/out/dyad.mp4", 2);
  EXPECT_LT(audio.rms(1, 0.05, 0.45), 0.01);
  EXPECT_NEAR(audio.frequency_hz(1, 0.55, 0.95), 880, 10);
}

TEST_F(AudioCli, BadAudioIsRefusedWithOneLineAndNothingIsWritten) {
  ASSERT_EQ(run("render agent.bvh -o silent.mp4 --size 160x120 -q").status, 0);
  expect_refused("render agent.bvh -o x.mp4 --size 160x120 --audio notes.txt",
                 "kinema: notes.txt: not a sound file FFmpeg reads");
  expect_refused("render agent.bvh -o x.mp4 --size 160x120 --audio silent.mp4",
                 "kinema: silent.mp4: has no audio stream");
  expect_refused("render agent.bvh -o x.mp4 --size 160x120 --audio missing.wav",
                 "kinema: missing.wav: cannot read the audio: No such file or directory");
  expect_refused("render agent.bvh -o 'f_%03d.png' --audio agent.wav",
                 "--audio: audio goes into a video: write NAME.mp4, .mkv or .webm");
  expect_refused("render agent.bvh -o x.gif --audio agent.wav", "a GIF has no sound");
  expect_refused("render agent.bvh -o x.mp4 --audio agent.wav --audio agent.wav",
                 "--audio: 2 audio inputs for 1 motion");
  expect_refused("render agent.bvh -o x.mp4 --audio-offset 1", "give --audio FILE");
  expect_refused(
      "render agent.bvh interlocutor.bvh -o x.mp4 --audio agent.wav --audio "
      "interlocutor.wav --audio-offset 1 --audio-offset 2 --audio-offset 3",
      "--audio-offset: 3 offsets for 2 --audio files");
  expect_refused(
      "render agent.bvh interlocutor.bvh agent.bvh -o x.mp4 --audio agent.wav --audio "
      "agent.wav --audio agent.wav --audio-channels split",
      "--audio-channels: x.mp4: split places two audio inputs");
  expect_refused("render agent.bvh -o x.mp4 --audio agent.wav --audio-channels both",
                 "--audio-channels");
  std::vector<std::string> left = test::directory_entries(dir);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"agent.bvh", "agent.wav", "interlocutor.bvh",
                                            "interlocutor.wav", "notes.txt", "silent.mp4"}));
}

}  // namespace
}  // namespace kinema
