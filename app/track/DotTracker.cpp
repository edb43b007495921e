#include "DotTracker.h"

#include <algorithm>
#include <cmath>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>

namespace primservo {
namespace {

constexpr int kSurroundPx = 12;  ///< half side of the window whose border gives the surface's grey

class DotTracker : public PrimitiveTracker {
 public:
  explicit DotTracker(const vpCameraParameters &cam) : cam_(cam) {
    dot_.setGraphics(false);
    dot_.setComputeMoments(false);
  }

  void init(const vpImage<unsigned char> &I, const TrackerSeed &seed) override {
    if (seed.dots.size() != 1) throw TrackingLost("a dot needs one seed point");
    start(I, seed.dots[0]);
  }

  void track(const vpImage<unsigned char> &I, const TrackGuide &guide) override {
    try {
      if (guide.predicted && guide.predicted->points.size() == 1) {
        vpImagePoint p;
        vpMeterPixelConversion::convertPoint(cam_, guide.predicted->points[0].x, guide.predicted->points[0].y, p);
        if (inside(I, p)) dot_.setCog(p);  // start the search where the dot is expected
      }
      dot_.track(I);
    } catch (const vpException &e) {
      throw TrackingLost(std::string("dot lost: ") + e.getStringMessage());
    }
    if (!inside(I, dot_.getCog())) throw TrackingLost("the dot left the image");
  }

  ImageMeasurement measurement() const override {
    double x = 0, y = 0;
    vpPixelMeterConversion::convertPoint(cam_, dot_.getCog(), x, y);
    ImageMeasurement m;
    m.points.push_back({x, y});
    return m;
  }

  void draw(vpImage<vpRGBa> &I, const vpColor &color) const override {
    vpImageDraw::drawCross(I, dot_.getCog(), 11, color, 2);
  }

 private:
  static bool inside(const vpImage<unsigned char> &I, const vpImagePoint &p) {
    return p.get_u() >= 1 && p.get_v() >= 1 && p.get_u() <= I.getWidth() - 2.0 && p.get_v() <= I.getHeight() - 2.0;
  }

  /// Starts vpDot2 at `p` with the grey levels between the dot's (around p)
  /// and the surface's (the border of a window around it): halfway splits them.
  void start(const vpImage<unsigned char> &I, const vpImagePoint &p) {
    if (!inside(I, p)) throw TrackingLost("the dot is not in the image");
    const int W = int(I.getWidth()), H = int(I.getHeight());
    const int u = int(std::lround(p.get_u())), v = int(std::lround(p.get_v()));
    double inner = 255;
    for (int i = v - 1; i <= v + 1; ++i)
      for (int j = u - 1; j <= u + 1; ++j) inner = std::min(inner, double(I[std::clamp(i, 0, H - 1)][std::clamp(j, 0, W - 1)]));
    std::vector<double> ring;
    for (int d = -kSurroundPx; d <= kSurroundPx; ++d)
      for (const auto &[i, j] : {std::pair{v - kSurroundPx, u + d}, std::pair{v + kSurroundPx, u + d},
                                 std::pair{v + d, u - kSurroundPx}, std::pair{v + d, u + kSurroundPx}})
        if (i >= 0 && j >= 0 && i < H && j < W) ring.push_back(I[i][j]);
    if (ring.empty()) throw TrackingLost("the dot is not in the image");
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    const double surface = ring[ring.size() / 2];
    if (surface - inner < 20) throw TrackingLost("no dark dot at the seed (contrast below 20 grey levels)");
    const unsigned threshold = unsigned(std::lround((inner + surface) / 2));
    try {
      dot_.initTracking(I, p, 0, threshold);
    } catch (const vpException &e) {
      throw TrackingLost(std::string("no dot at the seed: ") + e.getStringMessage());
    }
  }

  vpCameraParameters cam_;
  vpDot2 dot_;
};

}  // namespace

std::unique_ptr<PrimitiveTracker> makeDotTracker(const TrackerSpec &, const vpCameraParameters &cam) {
  return std::make_unique<DotTracker>(cam);
}

}  // namespace primservo
