// `kinema render` of several motions (issue 25) through the binary: BVH files, ASF/AMC
// pairs, joint positions, mixed skeletons, every output, and bad input as exit status 2
// with one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "kinema/mocap/positions/npy.h"
#include "support/positions_support.h"
#include "support/test_support.h"
#include "support/walker_support.h"

namespace kinema {
namespace {

class SceneCli : public test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    test::write_three_walkers(dir);
  }
};

TEST_F(SceneCli, ThreeBvhFilesToFramesAtTheFirstMotionsRate) {
  const auto r = run("render gt.bvh pred1.bvh pred2.bvh -o out/f_%03d.png --size 160x120 -q");
  ASSERT_EQ(r.status, 0) << r.err;
  // 1 s at 60 frames/s: 61 frames, numbered from 0.
  EXPECT_EQ(test::files_with_bytes(dir + "/out").size(), 61u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/f_060.png"));
}

TEST_F(SceneCli, EveryLayoutToEveryVideoFormat) {
  for (const char* args :
       {"--layout side --columns 2 -o side.mp4", "--offset 60 -o offset.webm --label",
        "--label --names 'ground truth,model A,model B' -o overlay.gif"}) {
    const auto r = run(std::string("render gt.bvh pred1.bvh pred2.bvh --size 320x240 -q ") + args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  }
  for (const char* file : {"side.mp4", "offset.webm", "overlay.gif"})
    EXPECT_GT(std::filesystem::file_size(dir + "/" + file), 1000u) << file;
}

TEST_F(SceneCli, TransparentFramesHaveAlpha) {
  const auto r = run("render gt.bvh pred1.bvh --layout side --transparent --frames 0 -o t.png -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = test::read_text(dir + "/t.png");
  EXPECT_EQ(png[25], 6) << "colour type RGBA";
}

TEST_F(SceneCli, AsfAmcPairsBesideBvhFiles) {
  const std::string asf = "'" + test::sample_asf + "' ", amc = "'" + test::sample_amc + "' ";
  // Two motions of the sample's skeleton (the AMC after a BVH file still takes the ASF before
  // it) and a BVH figure of another skeleton.
  const auto r = run("render " + asf + amc + "gt.bvh " + amc +
                     "--frames 0,100 -o mixed/f_%03d.png --size 160x120 -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::files_with_bytes(dir + "/mixed").size(), 2u);
  // The sample's units are not the walker's centimetres: said, once, and drawn all the same.
  EXPECT_NE(r.err.find("kinema: warning: gt is 4 times the size of sample: different length "
                       "units?"),
            std::string::npos)
      << r.err;
  const auto same = run("render gt.bvh pred1.bvh --frames 0 -o same.png -q");
  EXPECT_EQ(same.err, "");
}

TEST_F(SceneCli, JointPositionFilesWithAChain) {
  const int frames = 20;
  test::write_text(dir + "/a.npy", npy_bytes(test::t2m_walk(frames, 20.0), frames, 22));
  test::write_text(dir + "/b.npy", npy_bytes(test::t2m_walk(frames - 5, 20.0), frames - 5, 22));
  const auto r = run("render a.npy b.npy --chain t2m --layout side -o p.mp4 --size 320x120 -q");
  EXPECT_EQ(r.status, 0) << r.err;
}

// A prediction's joint positions beside the BVH of the ground truth: the chain goes to the
// file of joint positions only (the BVH would refuse it), as in a strip.
TEST_F(SceneCli, JointPositionsWithAChainBesideABvh) {
  ASSERT_EQ(run("positions gt.bvh -o p.npy").status, 0);
  const std::string parents = " --parents -1,0,1,2,3,1,5,6,1,8,9,0,11,12,0,14,15";
  const auto r = run("render gt.bvh p.npy" + parents + " --fps-in 60 --layout side --frames 0,30 " +
                     "--size 320x120 -o f_%02d.png -q");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/f_30.png"));
  expect_refused("render gt.bvh pred1.bvh" + parents + " -o g_%02d.png",
                 "a chain is for joint positions");
}

TEST_F(SceneCli, BadInputIsOneLineAndStatusTwo) {
  expect_refused("render gt.bvh pred1.bvh walk.amc -o x.mp4",
                 "'walk.amc': an AMC motion needs its ASF skeleton before it");
  expect_refused("render '" + test::sample_asf + "' gt.bvh pred1.bvh -o x.mp4",
                 "an ASF skeleton with no AMC motion after it");
  expect_refused("render gt.bvh pred1.bvh pred2.bvh gt.bvh --layout side --size 200x100 -o x.mp4",
                 "--size: 4 panels in 4 columns leave each 48x100 pixels of 200x100, under 64x48: "
                 "give a larger --size or another --columns");
  expect_refused("render gt.bvh pred1.bvh --names a -o x.mp4", "--names: 1 name for 2 motions");
  expect_refused("render gt.bvh pred1.bvh --layout side --offset 10 -o x.mp4",
                 "--offset: an offset places the figures in one world");
  expect_refused("render gt.bvh pred1.bvh --speed 2 -o x.mp4", "a warp is of one motion");
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.mp4"));
}

TEST_F(SceneCli, HelpSaysHowFilesPair) {
  const auto r = run("render --help");
  EXPECT_NE(r.out.find("SKELETON [MOTION] [MORE...]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("takes the nearest ASF skeleton before it"), std::string::npos) << r.out;
}

// A manifest's 'motions' cell lists a line's motions, separated by ';', with the scene's
// options as columns; one motion there is a line like any other.
TEST_F(SceneCli, BatchManifestColumnOfSeveralMotions) {
  test::write_text(dir + "/jobs.csv",
                   "motions,output,layout,names,size,label\n"
                   "\"gt.bvh;pred1.bvh;pred2.bvh\",side.mp4,side,\"a,b,c\",480x240,true\n"
                   "\"gt.bvh;pred1.bvh\",overlay/f_%03d.png,,,160x120,\n"
                   "gt.bvh,one/f_%03d.png,,,160x120,\n");
  const auto r = run("batch -q jobs.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(dir + "/side.mp4"), 1000u);
  EXPECT_EQ(test::files_with_bytes(dir + "/overlay").size(), 61u);  // 1 s at gt's 60 frames/s
  EXPECT_EQ(test::files_with_bytes(dir + "/one").size(), 61u);
  test::write_text(dir + "/bad.csv",
                   "motions,skeleton,output\n\"gt.bvh;pred1.bvh\",gt.bvh,b.mp4\n");
  expect_refused("batch bad.csv", "bad.csv:2: a line names its motions in the 'motions' cell");
  test::write_text(dir + "/bad2.csv", "motions,output\n\"gt.bvh;walk.amc\",b.mp4\n");
  expect_refused("batch bad2.csv", "bad2.csv:2: 'walk.amc': an AMC motion needs its ASF");
}

TEST_F(SceneCli, StillOfSeveralMotionsTransparent) {
  const auto r =
      run("still gt.bvh pred1.bvh --style filmstrip --label --trail root --background none "
          "--size 400x240 -o still.png");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = test::read_text(dir + "/still.png");
  EXPECT_EQ(png[25], 6) << "colour type RGBA";
  EXPECT_EQ(run("still gt.bvh --style strobe --poses 4 -o strobe.png").status, 0);
}

TEST_F(SceneCli, RenderStillIsTheStill) {
  for (const char* args :
       {"gt.bvh --style strobe --poses 4 --trail root,LeftForeArm --label",
        "gt.bvh pred1.bvh --style filmstrip --every 0.5 --names a,b --label --size 400x300",
        "gt.bvh --frames 0,20,40 --view front --elevation 20 --no-ground"}) {
    ASSERT_EQ(run(std::string("still ") + args + " -o still.png").status, 0) << args;
    const auto r = run(std::string("render ") + args + " --still -o render.png");
    ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
    EXPECT_EQ(test::read_text(dir + "/render.png"), test::read_text(dir + "/still.png")) << args;
  }
  ASSERT_EQ(run("still gt.bvh --background none -o still.png").status, 0);
  ASSERT_EQ(run("render gt.bvh --still --transparent -o render.png").status, 0);
  EXPECT_EQ(test::read_text(dir + "/render.png"), test::read_text(dir + "/still.png"));
}

TEST_F(SceneCli, RenderStillTakesOnlyWhatStillTakes) {
  expect_refused("render gt.bvh --still --camera fixed -o s.png",
                 "--camera does not go with --still");
  expect_refused("render gt.bvh --still --layout side -o s.png",
                 "--layout does not go with --still");
  expect_refused("render gt.bvh --still --trail-seconds 2 -o s.png",
                 "--trail-seconds does not go with --still");
  expect_refused("render gt.bvh --still", "--still: give the picture's file with -o");
  expect_refused("render gt.bvh --poses 3 -o s.png", "--poses goes with --still");
  EXPECT_FALSE(std::filesystem::exists(dir + "/s.png"));
}

TEST_F(SceneCli, TrailsInRenderAndBatch) {
  ASSERT_EQ(run("render gt.bvh --frames 30 -o plain.png -q").status, 0);
  auto r = run("render gt.bvh --frames 30 --trail root,LeftForeArm -o trail.png -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(test::read_text(dir + "/trail.png"), test::read_text(dir + "/plain.png"));
  r = run("render gt.bvh pred1.bvh --frames 30 --trail LeftForeArm -o scene.png -q");
  ASSERT_EQ(r.status, 0) << r.err;
  test::write_text(dir + "/jobs.csv",
                   "skeleton,output,trail,trail_seconds,frames\n"
                   "gt.bvh,batch.png,\"root,LeftForeArm\",1,30\n");
  r = run("batch -q jobs.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::read_text(dir + "/batch.png"), test::read_text(dir + "/trail.png"));
}

TEST_F(SceneCli, ATrailOfAJointNotThereIsOneLineAndStatusTwo) {
  expect_refused("render gt.bvh --trail LeftHandd --frames 30 -o t.png",
                 "--trail: no joint named 'LeftHandd'; the nearest names: ");
  expect_refused("render gt.bvh pred1.bvh --trail root,Lefthandd --frames 30 -o t.png",
                 "--trail: gt: no joint named 'Lefthandd'");
  expect_refused("render gt.bvh --trail root --trail-seconds 0 -o t.png", "--trail-seconds");
  EXPECT_FALSE(std::filesystem::exists(dir + "/t.png"));
}

TEST_F(SceneCli, BadStillsAreOneLineAndStatusTwo) {
  test::Walker one;
  one.seconds = 0.0;
  test::write_text(dir + "/one.bvh", test::walker_bvh(one));
  expect_refused("still one.bvh -o s.png",
                 "--poses: a still of a whole motion needs two frames or more, and this motion "
                 "has 1; for one pose: kinema render MOTION --frames 0 -o pose.png");
  expect_refused("still gt.bvh --trail Lefthandd -o s.png", "--trail: no joint named 'Lefthandd'");
  expect_refused("still gt.bvh --poses 3 --every 0.5 -o s.png",
                 "--poses: give one of --poses, --every and --frames");
  expect_refused("still gt.bvh pred1.bvh pred2.bvh --size 400x120 -o s.png",
                 "--size: 3 rows leave each 400x40 pixels");
  expect_refused("still walk.amc -o s.png", "an AMC motion needs its ASF skeleton before it");
  EXPECT_FALSE(std::filesystem::exists(dir + "/s.png"));
}

}  // namespace
}  // namespace kinema
