// The line (paper eq. 4's (ρ, θ)): a 3D line, or one known only in the image
// (run), tracked as one straight edge, seeded from its projection (simulate
// knows its geometry), two points on it (run, init) or the longest straight
// edge (auto). simulate draws it as the straight edge of a half-plane.

#include <algorithm>
#include <cmath>

#include "AutoDetect.h"
#include "LineFeatures.h"
#include "PrimitiveKind.h"
#include "SeedGeometry.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

class LineKind : public PrimitiveKind {
 public:
  std::string name() const override { return "line"; }
  std::unique_ptr<FeatureBlock> features(const Primitive &p) const override {
    const LinePrimitive &l = std::get<LinePrimitive>(p);
    std::vector<vpLine> lines;
    if (l.geometry) lines.push_back(makeLine(l.point, l.direction));
    else lines.emplace_back();
    return makeLinesBlock(std::move(lines), std::vector<std::string>{"rho", "theta"}, l.geometry);
  }
  bool simulated() const override { return true; }  // drawn as the straight edge of a half-plane
  void checkSimulated(const Primitive &p, const std::string &source, const std::string &key) const override {
    if (!std::get<LinePrimitive>(p).geometry)
      throw ConfigError(source, key + ".point", "a line known only in the image cannot be rendered (give point and direction)");
  }
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeLinesTracker(1, settings, cam);
  }
  TrackerSeed seedFromGeometry(const Primitive &p, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                               unsigned width, unsigned height) const override {
    const LinePrimitive &l = std::get<LinePrimitive>(p);
    if (!l.geometry) throw std::invalid_argument("a line known only in the image needs init points");
    // A long segment of the line, both ends in front of the camera (at least half the point's depth).
    const vpColVector q = cameraPoint(cMo, l.point);
    const vpRotationMatrix R = cMo.getRotationMatrix();
    const double dz = R[2][0] * l.direction[0] + R[2][1] * l.direction[1] + R[2][2] * l.direction[2];
    double reach = 10.0;
    if (q[2] > 0 && std::fabs(dz) > 1e-12) reach = std::min(reach, 0.5 * q[2] / std::fabs(dz));
    const Vec3 a{l.point[0] - reach * l.direction[0], l.point[1] - reach * l.direction[1],
                 l.point[2] - reach * l.direction[2]};
    const Vec3 b{l.point[0] + reach * l.direction[0], l.point[1] + reach * l.direction[1],
                 l.point[2] + reach * l.direction[2]};
    TrackerSeed seed;
    seed.lines.push_back(seedSegment(cam, cameraPoint(cMo, a), cameraPoint(cMo, b), width, height, "line"));
    return seed;
  }
  const std::optional<ImageInit> *init(const Primitive &p) const override { return &std::get<LinePrimitive>(p).init; }
  TrackerSeed seedFromPoints(const std::vector<vpImagePoint> &points) const override {
    TrackerSeed seed;
    seed.lines.push_back({points[0], points[1]});
    return seed;
  }
  TrackerSeed detect(Detector &detector, const DetectionHint &hint, std::string &description,
                     nlohmann::json &record) const override {
    return detector.findLine(hint, description, record);
  }
};

}  // namespace

const PrimitiveKind &lineKind() {
  static const LineKind kind;
  return kind;
}

}  // namespace primservo
