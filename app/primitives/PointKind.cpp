// The point (paper eq. 4): its image coordinates (x, y) as features, with
// ViSP's vpFeaturePoint. simulate draws it as a small dark disc and tracks it
// as a dot (vpDot2); run starts the dot from one pixel (init: [[u, v]]).

#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include "DotTracker.h"
#include "LineFeatures.h"
#include "PrimitiveKind.h"

namespace primservo {
namespace {

/// (x, y) with L of paper eq. (4) (ViSP's vpFeaturePoint). The depth Z of L:
/// from the geometry at s_d, and the same for the current point (a dot
/// alone does not give its depth).
class PointBlock : public FeatureBlock {
 public:
  explicit PointBlock(const PointPrimitive &p) : point_(p.position[0], p.position[1], p.position[2]) {}
  std::vector<std::string> names() const override { return {"x", "y"}; }
  void setDesiredFromPose(const vpHomogeneousMatrix &cdMo) override { build(cdMo, desired_); }
  void setDesiredFromImage(const std::vector<double> &v, double depth) override {
    expectSize(v, 2, "a point");
    desired_.buildFrom(v[0], v[1], depth);
  }
  std::vector<double> fromGeometry(const vpHomogeneousMatrix &cMo) override {
    vpFeaturePoint p;
    build(cMo, p);
    return {p.get_x(), p.get_y()};
  }
  ImageMeasurement projectGeometry(const vpHomogeneousMatrix &cMo) override {
    const auto v = fromGeometry(cMo);
    ImageMeasurement m;
    m.points.push_back({v[0], v[1]});
    return m;
  }
  void setCurrentFromImage(const ImageMeasurement &m) override {
    if (m.points.size() != 1)
      throw std::invalid_argument("a point needs one tracked dot, got " + std::to_string(m.points.size()));
    current_.buildFrom(m.points[0].x, m.points[0].y, desired_.get_Z() > 0 ? desired_.get_Z() : 1.0);
  }
  void setCurrentFromPose(const vpHomogeneousMatrix &cMo) override { build(cMo, current_); }
  std::vector<double> measurementRate(const ImageMeasurement &, const vpColVector &v) override {
    const vpColVector rate = current_.interaction() * v;  // eq. (4): the measurement is the feature
    return {rate[0], rate[1]};
  }
  std::vector<double> current() const override { return {current_.get_x(), current_.get_y()}; }
  std::vector<double> desired() const override { return {desired_.get_x(), desired_.get_y()}; }
  void addTo(TaskFunction &task) override { task.addFeature(current_, desired_); }

 private:
  void build(const vpHomogeneousMatrix &cMo, vpFeaturePoint &feature) {
    point_.track(cMo);
    vpFeatureBuilder::create(feature, point_);
    feature.set_Z(point_.get_Z());
  }
  vpPoint point_;
  vpFeaturePoint current_, desired_;
};

class PointKind : public PrimitiveKind {
 public:
  std::string name() const override { return "point"; }
  std::unique_ptr<FeatureBlock> features(const Primitive &p) const override {
    return std::make_unique<PointBlock>(std::get<PointPrimitive>(p));
  }
  bool simulated() const override { return true; }  // a dark disc of `radius` (Renderer)
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeDotTracker(settings, cam);
  }
  TrackerSeed seedFromGeometry(const Primitive &p, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                               unsigned width, unsigned height) const override {
    const PointPrimitive &point = std::get<PointPrimitive>(p);
    vpPoint P(point.position[0], point.position[1], point.position[2]);
    P.track(cMo);
    if (P.get_Z() <= 0) throw TrackingLost("the point is behind the camera");
    vpImagePoint ip;
    vpMeterPixelConversion::convertPoint(cam, P.get_x(), P.get_y(), ip);
    if (ip.get_u() < 0 || ip.get_v() < 0 || ip.get_u() >= width || ip.get_v() >= height)
      throw TrackingLost("the point is not in the image");
    TrackerSeed seed;
    seed.dots.push_back(ip);
    return seed;
  }
  const std::optional<ImageInit> *init(const Primitive &p) const override { return &std::get<PointPrimitive>(p).init; }
  TrackerSeed seedFromPoints(const std::vector<vpImagePoint> &points) const override {
    TrackerSeed seed;
    seed.dots.push_back(points.at(0));
    return seed;
  }
};

}  // namespace

const PrimitiveKind &pointKind() {
  static const PointKind kind;
  return kind;
}

}  // namespace primservo
