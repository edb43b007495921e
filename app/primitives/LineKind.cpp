// The line (paper eq. 4's (ρ, θ)): a 3D line, or one known only in the image
// (run), tracked as one straight edge, seeded from its projection (simulate
// knows its geometry), two points on it (run, init) or the longest straight
// edge (auto). Not drawn by the renderer: it has no surface.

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
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeLinesTracker(1, settings, cam);
  }
  TrackerSeed seedFromGeometry(const Primitive &p, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                               unsigned width, unsigned height) const override {
    const LinePrimitive &l = std::get<LinePrimitive>(p);
    if (!l.geometry) throw std::invalid_argument("a line known only in the image needs init points");
    const double reach = 10.0;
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
