// The square: its four edges as lines (ρk, θk), tracked as four straight
// edges, seeded from the visible edges (simulate), its four corners (run,
// init) or a convex four-cornered contour (auto).

#include "AutoDetect.h"
#include "LineFeatures.h"
#include "PrimitiveKind.h"
#include "SeedGeometry.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

std::unique_ptr<FeatureBlock> makeSquareBlock(const SquarePrimitive &square) {
  const auto corners = squareCorners(square);
  std::vector<vpLine> edges;
  std::vector<std::string> names;
  for (int k = 0; k < 4; ++k) {
    const Vec3 &a = corners[k], &b = corners[(k + 1) % 4];
    const Vec3 direction{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    edges.push_back(makeLine(a, direction, &square.normal));  // first plane: the square's own
    names.push_back("rho" + std::to_string(k + 1));
    names.push_back("theta" + std::to_string(k + 1));
  }
  return makeLinesBlock(std::move(edges), std::move(names), true);
}


class SquareKind : public PrimitiveKind {
 public:
  std::string name() const override { return "square"; }
  std::unique_ptr<FeatureBlock> features(const Primitive &p) const override {
    return makeSquareBlock(std::get<SquarePrimitive>(p));
  }
  bool simulated() const override { return true; }
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeLinesTracker(4, settings, cam);
  }
  TrackerSeed seedFromGeometry(const Primitive &p, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                               unsigned width, unsigned height) const override {
    TrackerSeed seed;
    const auto corners = squareCorners(std::get<SquarePrimitive>(p));
    for (int k = 0; k < 4; ++k)
      seed.lines.push_back(seedSegment(cam, cameraPoint(cMo, corners[k]), cameraPoint(cMo, corners[(k + 1) % 4]), width,
                                       height, "edge " + std::to_string(k + 1)));
    return seed;
  }
  const std::optional<ImageInit> *init(const Primitive &p) const override { return &std::get<SquarePrimitive>(p).init; }
  TrackerSeed seedFromPoints(const std::vector<vpImagePoint> &points) const override {
    return seedFromCorners({points[0], points[1], points[2], points[3]});
  }
  TrackerSeed detect(Detector &detector, const DetectionHint &hint, std::string &description,
                     nlohmann::json &record) const override {
    return detector.findQuadrilateral(hint, description, record);
  }
};

}  // namespace

const PrimitiveKind &squareKind() {
  static const SquareKind kind;
  return kind;
}

}  // namespace primservo
