// What simulate and run tell a new user (issue 13, point 9): the progress line
// ends at N/N, where the frames and the video went, and a single image is a
// sequence of one frame for --images.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "Subprocess.h"

using namespace primservo::testing;

namespace {

std::string tempPath(const std::string &name) {
  return ::testing::TempDir() + "messages_" + name + "_" + std::to_string(::getpid());
}

const std::string kLineFrames = "/usr/share/visp-images-data/ViSP-images/line/";

}  // namespace

TEST(RunMessages, ProgressEndsAtTheIterationCount) {
  const auto r = runPrimservo("simulate " + shippedTask("sphere") + " --iterations 3 --out " + tempPath("progress") +
                              " --force");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("iteration 3/3 "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("iteration 1/3 "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("iteration 0/3"), std::string::npos) << r.err;
}

TEST(RunMessages, SimulateSaysWhereTheFramesAndTheVideoWent) {
  const std::string out = tempPath("video"), video = tempPath("video") + ".avi";
  const auto r = runPrimservo("simulate " + shippedTask("sphere") + " --iterations 4 --out " + out +
                              " --force --save-frames 2 --video " + video);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(video)) << r.err;
  EXPECT_NE(r.err.find("video: " + video + " (4 frames)\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frames: " + out + "/frames/frame.%04d.png (2 saved)\n"), std::string::npos) << r.err;
  // -q: nothing at all
  const auto quiet = runPrimservo("simulate " + shippedTask("sphere") + " --iterations 2 --out " + out +
                                  " --force -q --video " + video);
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

TEST(RunMessages, ASingleImageIsASequenceOfOneFrame) {
  if (!std::filesystem::exists(kLineFrames + "image.0001.pgm")) GTEST_SKIP() << "visp-images-data is not installed";
  const std::string out = tempPath("single");
  const auto r = runPrimservo("run " + shippedTask("real_line") + " --images " + kLineFrames + "image.0001.pgm --out " +
                              out + " --force -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary["iterations"], 1);
  EXPECT_FALSE(summary["tracking_lost"].get<bool>());
  EXPECT_EQ(lineCount(readFile(out + "/log.csv")), 2u);  // header and the one frame
  // --first / --last beyond frame 0 make no sense for one image: exit 2 naming the option
  const auto bad = runPrimservo("run " + shippedTask("real_line") + " --images " + kLineFrames + "image.0001.pgm --out " +
                                out + " --force -q --first 3");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--first"), std::string::npos) << bad.err;
  EXPECT_EQ(lineCount(bad.err), 1u) << bad.err;
}
