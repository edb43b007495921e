// A camera with radial distortion: `run` undistorts each frame (ViSP's kud
// model) and tracks in the pinhole model, so the features match the geometry;
// ignoring the distortion does not.
#include <gtest/gtest.h>

#include "test_run_support.h"

using namespace primservo;
using namespace primservo::testing;

namespace {

constexpr double kKud = 0.25;

/// The frame a lens with distortion kud would see: each distorted pixel shows
/// the pinhole image at the undistorted point x with x (1 + kud |x|²) = x_d.
void distort(vpImage<unsigned char> &I, const vpCameraParameters &pinhole) {
  const vpImage<unsigned char> P = I;
  const double px = pinhole.get_px(), py = pinhole.get_py(), u0 = pinhole.get_u0(), v0 = pinhole.get_v0();
  for (unsigned i = 0; i < I.getHeight(); ++i) {
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      const double xd = (j - u0) / px, yd = (i - v0) / py;
      double x = xd, y = yd;
      for (int it = 0; it < 20; ++it) {
        const double f = 1 + kKud * (x * x + y * y);
        x = xd / f;
        y = yd / f;
      }
      const double u = u0 + px * x, v = v0 + py * y;
      const int j0 = static_cast<int>(std::floor(u)), i0 = static_cast<int>(std::floor(v));
      if (i0 < 0 || j0 < 0 || i0 + 1 >= static_cast<int>(P.getHeight()) || j0 + 1 >= static_cast<int>(P.getWidth())) {
        I[i][j] = 60;
        continue;
      }
      const double a = u - j0, b = v - i0;
      I[i][j] = static_cast<unsigned char>(std::lround((1 - a) * (1 - b) * P[i0][j0] + a * (1 - b) * P[i0][j0 + 1] +
                                                       (1 - a) * b * P[i0 + 1][j0] + a * b * P[i0 + 1][j0 + 1]));
    }
  }
}

/// A cylinder off to the side of the image, where distortion bends it most.
std::vector<vpHomogeneousMatrix> sideTrajectory(int frames) {
  std::vector<vpHomogeneousMatrix> poses;
  for (int k = 0; k < frames; ++k) poses.push_back(pose(0.22 - 0.001 * k, 0.01, 1.0, 3, 4 + 0.1 * k, 5));
  return poses;
}

std::string taskWithCamera(const std::string &camera) {
  std::string yaml = cylinderTask();
  const auto at = yaml.find(kCamera);
  yaml.replace(at, std::string(kCamera).size(), camera);
  return yaml;
}

double worstRho(const TempDir &dir, const std::string &task_yaml, const std::vector<std::vector<double>> &truth,
                const std::string &run_name) {
  const std::string task = writeFile(dir / (run_name + ".yaml"), task_yaml);
  RunOptions options;
  options.task_path = task;
  options.images = dir / "frames/frame.%04d.png";
  options.out_dir = dir / run_name;
  options.quiet = true;
  EXPECT_EQ(runRecorded(options), 0);
  const Csv log = readCsv(dir / (run_name + "/log.csv"));
  const auto errors = compareToTruth(log, {"rho1", "theta1", "rho2", "theta2"}, truth, 800);
  return std::max(errors.worst.at("rho1"), errors.worst.at("rho2"));
}

}  // namespace

TEST(RunDistortion, UndistortedFramesGiveTheGeometrysFeatures) {
  TempDir dir;
  const auto poses = sideTrajectory(25);
  const std::string pinhole_task = writeFile(dir / "pinhole.yaml", cylinderTask());
  vpCameraParameters pinhole;
  pinhole.initPersProjWithoutDistortion(800, 800, 320, 240);
  const auto truth = renderSequence(pinhole_task, poses, dir / "frames", {}, [&](int, vpImage<unsigned char> &I) {
    distort(I, pinhole);
  });
  const double with_model = worstRho(
      dir, taskWithCamera("camera: {px: 800, py: 800, u0: 320, v0: 240, kud: 0.25, kdu: -0.25, width: 640, height: 480}\n"),
      truth, "distorted");
  const double ignoring_it = worstRho(dir, cylinderTask(), truth, "ignored");
  std::printf("worst rho error: %.3f px with the distortion model, %.3f px without\n", with_model, ignoring_it);
  EXPECT_LT(with_model, 0.5) << "tracked limbs of the undistorted frames, px";
  EXPECT_GT(ignoring_it, 2.0) << "the same frames read as pinhole images, px";
}
