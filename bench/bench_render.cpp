// primservo's renderer against a plain OpenCV program that draws the same
// 640x480 frame: the cylinder's silhouette filled anti-aliased (fillConvexPoly,
// LINE_AA, sub-pixel vertices), shaded across its width like the renderer's
// (n.l)^2 headlight, and σ = 2 Gaussian noise (cv::randn), converted to 8 bits.
// Interleaved runs, median thread CPU time of each.
//
//   bench_render [--frames N]   → one JSON object on stdout

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpMath.h>

#include "BenchClock.h"
#include "Renderer.h"

using namespace primservo;
using primservo::bench::cpuMicroseconds;
using primservo::bench::median;

namespace {

constexpr int kWidth = 640, kHeight = 480;

/// The OpenCV reference: everything precomputable (coordinate grids) is
/// computed once, as a fair program would.
class OpenCvReference {
 public:
  OpenCvReference(const vpCylinder &cylinder, const vpCameraParameters &cam, double sigma) : sigma_(sigma), rng_(1) {
    // The two limbs in pixels, u = a v + b, and the axis between them.
    auto limb = [&](double rho, double theta) {
      // x cos θ + y sin θ = ρ with x = (u - u0)/px, y = (v - v0)/py
      const double c = std::cos(theta), s = std::sin(theta);
      const double a = -s * cam.get_px() / (c * cam.get_py());
      const double b = cam.get_u0() + cam.get_px() * rho / c - a * cam.get_v0();
      return std::pair<double, double>{a, b};
    };
    const auto [a1, b1] = limb(cylinder.getRho1(), cylinder.getTheta1());
    const auto [a2, b2] = limb(cylinder.getRho2(), cylinder.getTheta2());
    constexpr int kShift = 4;
    auto fixed = [](double u, double v) { return cv::Point(int(std::lround(u * 16)), int(std::lround(v * 16))); };
    polygon_ = {fixed(b1 - a1, -1), fixed(a1 * kHeight + b1, kHeight), fixed(a2 * kHeight + b2, kHeight), fixed(b2 - a2, -1)};
    shift_ = kShift;
    const double ul = std::min({b1 - a1, a1 * kHeight + b1, b2 - a2, a2 * kHeight + b2});
    const double ur = std::max({b1 - a1, a1 * kHeight + b1, b2 - a2, a2 * kHeight + b2});
    roi_ = cv::Rect(std::max(0, int(ul) - 1), 0, std::min(kWidth, int(ur) + 2) - std::max(0, int(ul) - 1), kHeight);
    // Shading: (n.l)^2 = 1 - t^2, t the offset from the axis over the half width, row by row.
    cv::Mat u(1, roi_.width, CV_32F), v(roi_.height, 1, CV_32F);
    for (int j = 0; j < roi_.width; ++j) u.at<float>(j) = float(roi_.x + j);
    for (int i = 0; i < roi_.height; ++i) v.at<float>(i) = float(roi_.y + i);
    cv::repeat(u, roi_.height, 1, u_grid_);
    cv::repeat(v, 1, roi_.width, v_grid_);
    axis_a_ = 0.5 * (a1 + a2), axis_b_ = 0.5 * (b1 + b2), half_a_ = 0.5 * (a2 - a1), half_b_ = 0.5 * (b2 - b1);
  }

  void render(cv::Mat &out) {
    frame_.create(kHeight, kWidth, CV_32F);
    frame_.setTo(60.0);
    mask_.create(kHeight, kWidth, CV_8U);
    mask_.setTo(0);
    cv::fillConvexPoly(mask_, polygon_, cv::Scalar(255), cv::LINE_AA, shift_);
    // t = (u - axis(v)) / half(v); shade = 140 + 80 (1 - t^2)
    cv::Mat axis = v_grid_ * axis_a_ + axis_b_, half = v_grid_ * half_a_ + half_b_;
    cv::Mat t;
    cv::divide(u_grid_ - axis, half, t);
    cv::Mat shade = 220.0 - 80.0 * t.mul(t);
    cv::Mat coverage;
    mask_(roi_).convertTo(coverage, CV_32F, 1.0 / 255);
    cv::Mat roi = frame_(roi_);
    roi += coverage.mul(shade - 60.0);
    noise_.create(kHeight, kWidth, CV_32F);
    rng_.fill(noise_, cv::RNG::NORMAL, 0.0, sigma_);
    frame_ += noise_;
    frame_.convertTo(out, CV_8U);
  }

 private:
  double sigma_;
  cv::RNG rng_;
  std::vector<cv::Point> polygon_;
  int shift_ = 0;
  cv::Rect roi_;
  cv::Mat u_grid_, v_grid_, frame_, mask_, noise_;
  double axis_a_ = 0, axis_b_ = 0, half_a_ = 0, half_b_ = 0;
};

struct Case {
  std::string name;
  vpHomogeneousMatrix cMo;
};

}  // namespace

int main(int argc, char **argv) {
  int frames = 100;
  std::string dump;  // --dump DIR: writes both frames of each case as PNG, to look at them
  for (int k = 1; k + 1 < argc; ++k) {
    if (!std::strcmp(argv[k], "--frames")) frames = std::stoi(argv[k + 1]);
    if (!std::strcmp(argv[k], "--dump")) dump = argv[k + 1];
  }
  const vpCameraParameters cam(800, 800, 320, 240);
  // The shipped cylinder task (data/tasks/cylinder.yaml): r = 4 cm, 2 m long, at its desired and initial poses.
  CylinderPrimitive primitive;
  primitive.radius = 0.04;
  primitive.length = 2.0;
  const Case cases[] = {{"cylinder_desired", vpHomogeneousMatrix(0, 0, 1, 0, 0, 0)},
                        {"cylinder_initial", vpHomogeneousMatrix(0.06, 0.02, 1.25, vpMath::rad(6), vpMath::rad(12), vpMath::rad(10))}};
  std::printf("{\"frames\": %d, \"width\": %d, \"height\": %d, \"noise_sigma\": 2.0, \"cases\": [", frames, kWidth, kHeight);
  bool first = true;
  for (const Case &c : cases) {
    RenderSettings settings;
    settings.noise_sigma = 2.0;
    Renderer renderer({primitive}, cam, kWidth, kHeight, settings);
    RenderSettings clean;
    Renderer noiseless({primitive}, cam, kWidth, kHeight, clean);
    vpCylinder cylinder(0, 1, 0, 0, 0, 0, primitive.radius);
    cylinder.track(c.cMo);
    OpenCvReference reference(cylinder, cam, 2.0);
    vpImage<unsigned char> I;
    cv::Mat out;
    std::vector<double> ours, theirs, ours_clean;
    for (int k = 0; k < frames; ++k) {  // interleaved
      double t0 = cpuMicroseconds();
      renderer.render(c.cMo, I);
      ours.push_back(cpuMicroseconds() - t0);
      t0 = cpuMicroseconds();
      reference.render(out);
      theirs.push_back(cpuMicroseconds() - t0);
      t0 = cpuMicroseconds();
      noiseless.render(c.cMo, I);
      ours_clean.push_back(cpuMicroseconds() - t0);
    }
    if (!dump.empty()) {
      renderer.render(c.cMo, I);
      cv::imwrite(dump + "/" + c.name + "_primservo.png", cv::Mat(kHeight, kWidth, CV_8U, I.bitmap));
      cv::imwrite(dump + "/" + c.name + "_opencv.png", out);
    }
    const double m_ours = median(ours), m_theirs = median(theirs);
    std::printf("%s{\"name\": \"%s\", \"primservo_us\": %.1f, \"opencv_us\": %.1f, \"ratio\": %.3f, "
                "\"primservo_noiseless_us\": %.1f, \"supersampled_pixels\": %zu}",
                first ? "" : ", ", c.name.c_str(), m_ours, m_theirs, m_ours / m_theirs, median(ours_clean),
                renderer.supersampledPixels());
    first = false;
  }
  std::printf("]}\n");
  return 0;
}
