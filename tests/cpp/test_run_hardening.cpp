// `primservo run` and `simulate` inputs that fuzzing broke (issue 9, points
// 2, 3, 4, 6, 11), through the executable: a '%' in a folder, a truncated
// video, a PNG header announcing 100000 x 100000 pixels, a reused --out, and
// commands beyond control.max_velocity.
#include "test_run_support.h"

#include <opencv2/videoio.hpp>
#include <visp3/core/vpImageConvert.h>

#include "Cli.h"

namespace primservo {
namespace {

using namespace primservo::testing;

/// A clean rendered cylinder sequence of `frames` frames in `seq_dir` and its task.
struct Sequence {
  TempDir dir;
  std::string task, seq;
  explicit Sequence(const std::string &folder = "seq", int frames = 8) {
    seq = dir / folder;
    task = writeFile(dir / "task.yaml", cylinderTask("auto"));
    renderSequence(writeFile(dir / "render.yaml", cylinderTask()), cylinderTrajectory(frames), seq);
  }
  Process run(const std::string &images, const std::string &extra = "", const std::string &out = "out") const {
    return runPrimservo("run '" + task + "' --images '" + images + "' --out '" + (dir / out) + "' -q " + extra,
                        dir / "stderr.txt");
  }
};

void expectBadInput(const Process &p, const std::string &what) {
  EXPECT_EQ(p.status, kExitBadInput) << p.err;
  EXPECT_EQ(lineCount(p.err), 1) << p.err;
  EXPECT_NE(p.err.find(what), std::string::npos) << "expected '" << what << "' in: " << p.err;
}

TEST(RunHardening, PercentInTheFolderOfTheImagesAndOfTheTask) {
  // snprintf once got the whole path as its format: %s and %n in a folder crashed.
  Sequence s("frames %s %n 100%");
  const Process p = s.run(s.seq + "/frame.%04d.png");
  EXPECT_EQ(p.status, kExitOk) << p.err;
  EXPECT_EQ(readCsv(s.dir / "out/log.csv").rows.size(), 8u);

  const std::string task = writeFile(s.dir / "task %s%n folder/task.yaml", cylinderTask("auto"));
  const Process q = runPrimservo("run '" + task + "' --images '" + s.seq + "/frame.%04d.png' --out '" +
                                     (s.dir / "out %d") + "' -q",
                                 s.dir / "stderr.txt");
  EXPECT_EQ(q.status, kExitOk) << q.err;
}

/// The sequence's frames written as an MJPG AVI video, cut to `fraction` of its bytes.
std::string writeVideo(const Sequence &s, int frames, double fraction) {
  const std::string path = s.dir / "video.avi";
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(640, 480), true);
  EXPECT_TRUE(writer.isOpened());
  for (int k = 0; k < frames; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/frame.%04d.png", k);
    vpImage<unsigned char> I;
    vpImageIo::read(I, s.seq + name);
    cv::Mat grey, bgr;
    vpImageConvert::convert(I, grey);
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    writer.write(bgr);
  }
  writer.release();
  fs::resize_file(path, static_cast<uintmax_t>(fs::file_size(path) * fraction));
  return path;
}

TEST(RunHardening, AWholeVideoIsReadFrameByFrame) {
  Sequence s;
  const Process p = s.run(writeVideo(s, 8, 1.0));
  ASSERT_EQ(p.status, kExitOk) << p.err;
  EXPECT_EQ(readJson(s.dir / "out/summary.json")["frames"]["read"], 8);
}

TEST(RunHardening, ATruncatedVideoIsAnErrorNamingTheFrame) {
  // It was "tracked" to the end by repeating the last decoded frame, exit 0.
  Sequence s;
  const std::string video = writeVideo(s, 8, 0.5);
  const Process p = s.run(video);
  expectBadInput(p, "video.avi");
  expectBadInput(p, "cannot be decoded");
  const Csv log = readCsv(s.dir / "out/log.csv");
  EXPECT_GT(log.rows.size(), 0u);
  EXPECT_LT(log.rows.size(), 8u);  // the rows of the frames that were decoded, no more

  // With --skip-missing the undecodable frames are skipped and frames.read is honest.
  const Process q = s.run(video, "--skip-missing --force");
  EXPECT_EQ(q.status, kExitOk) << q.err;
  const auto summary = readJson(s.dir / "out/summary.json");
  const int read = summary["frames"]["read"];
  EXPECT_EQ(static_cast<size_t>(read), readCsv(s.dir / "out/log.csv").rows.size());
  EXPECT_EQ(read + static_cast<int>(summary["missing_frames"].size()), 8);
  EXPECT_LT(read, 8);
}

TEST(RunHardening, AFrameWhoseHeaderAnnouncesAHugeImageIsRefusedBeforeTheLoop) {
  // 100000 x 100000 in the IHDR once ended in std::bad_alloc mid-sequence (exit 1).
  Sequence s;
  const std::string frame = s.seq + "/frame.0005.png";
  std::fstream png(frame, std::ios::in | std::ios::out | std::ios::binary);
  const unsigned char size[8] = {0x00, 0x01, 0x86, 0xa0, 0x00, 0x01, 0x86, 0xa0};  // 100000, 100000
  png.seekp(16);
  png.write(reinterpret_cast<const char *>(size), 8);
  png.close();
  const Process p = s.run(s.seq + "/frame.%04d.png");
  expectBadInput(p, "frame.0005.png");
  expectBadInput(p, "100000x100000");
  EXPECT_FALSE(fs::exists(s.dir / "out/log.csv"));  // found before the loop
}

TEST(RunHardening, AnOutputFolderHoldingARunIsRefusedUnlessForced) {
  Sequence s;
  ASSERT_EQ(s.run(s.seq + "/frame.%04d.png", "--save-frames 2").status, kExitOk);
  ASSERT_TRUE(fs::exists(s.dir / "out/frames/frame.0004.png"));
  writeFile(s.dir / "out/notes.txt", "mine\n");

  const Process again = s.run(s.seq + "/frame.%04d.png");
  expectBadInput(again, "--force");
  EXPECT_TRUE(fs::exists(s.dir / "out/frames/frame.0004.png"));  // untouched

  const Process forced = s.run(s.seq + "/frame.%04d.png", "--force --last 3");
  ASSERT_EQ(forced.status, kExitOk) << forced.err;
  EXPECT_FALSE(fs::exists(s.dir / "out/frames"));  // the old run's frames are gone
  EXPECT_EQ(readCsv(s.dir / "out/log.csv").rows.size(), 4u);
  EXPECT_TRUE(fs::exists(s.dir / "out/notes.txt"));  // what is not the run's is kept

  // simulate too
  const std::string out = s.dir / "sim";
  const std::string sim_task = writeFile(s.dir / "sim.yaml", std::string(kCamera) +
                                                                "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n"
                                                                "pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0, 0, 0.55, 0, 0, 0]}\n"
                                                                "control: {iterations: 3}\n");
  EXPECT_EQ(runPrimservo("simulate " + sim_task + " --out " + out + " -q", s.dir / "e").status, kExitOk);
  expectBadInput(runPrimservo("simulate " + sim_task + " --out " + out + " -q", s.dir / "e"), "--force");
  EXPECT_EQ(runPrimservo("simulate " + sim_task + " --out " + out + " -q --force", s.dir / "e").status, kExitOk);
}

TEST(RunHardening, CommandsBeyondMaxVelocityAreSentSaturatedAndLoggedAsSent) {
  // ViSP printed "Excess velocity" on stdout and the log showed the unsaturated command.
  TempDir dir;
  const std::string task = writeFile(dir / "task.yaml", std::string(kCamera) +
                                                            "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.018}\n"
                                                            "pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0.03, 0.02, 0.6, 0, 0, 0]}\n"
                                                            "control: {lambda: 2, iterations: 40, max_velocity: [0.02, 2]}\n");
  const std::string command = std::string(PRIMSERVO_EXECUTABLE) + " simulate " + task + " --out " + (dir / "out") +
                              " -q > " + (dir / "stdout.txt") + " 2> " + (dir / "stderr.txt");
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << raw;
  std::ifstream out_file(dir / "stdout.txt"), err_file(dir / "stderr.txt");
  const std::string out((std::istreambuf_iterator<char>(out_file)), {}), err((std::istreambuf_iterator<char>(err_file)), {});
  EXPECT_TRUE(out.empty()) << out;
  EXPECT_EQ(lineCount(err), 1) << err;  // one warning, however many rows saturate
  EXPECT_NE(err.find("control.max_velocity"), std::string::npos) << err;

  const Csv log = readCsv(dir / "out/log.csv");
  ASSERT_FALSE(log.rows.empty());
  EXPECT_EQ(log.at(0, "saturated"), 1);
  int saturated = 0;
  for (size_t r = 0; r < log.rows.size(); ++r) {
    double scale = 0;
    for (const char *axis : {"x", "y", "z"}) {
      const std::string v = std::string("v_") + axis, w = std::string("w_") + axis;
      EXPECT_LE(std::fabs(log.at(r, v)), 0.02 + 1e-12) << r;
      EXPECT_LE(std::fabs(log.at(r, w)), vpMath::rad(2) + 1e-12) << r;
      if (log.at(r, "saturated") == 1)
        scale = std::max(scale, std::fabs(log.at(r, std::string("vcmd_") + axis)) / 0.02);
    }
    if (log.at(r, "saturated") == 1) {
      ++saturated;
      EXPECT_GT(scale, 1.0) << r;  // the command really was beyond the limit
      // Same direction: v = vcmd / scale' on every axis.
      const double k = log.at(r, "vcmd_z") / log.at(r, "v_z");
      for (const char *c : {"x", "y"}) {
        if (std::fabs(log.at(r, std::string("v_") + c)) > 1e-9) {
          EXPECT_NEAR(log.at(r, std::string("vcmd_") + c) / log.at(r, std::string("v_") + c), k, 1e-6 * k);
        }
      }
    } else {
      EXPECT_DOUBLE_EQ(log.at(r, "v_z"), log.at(r, "vcmd_z"));
    }
  }
  EXPECT_EQ(readJson(dir / "out/summary.json")["saturated_iterations"], saturated);
  EXPECT_GT(saturated, 1);
}

}  // namespace
}  // namespace primservo
