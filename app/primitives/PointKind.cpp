// The point (paper eq. 4): its image coordinates (x, y) as features. It has
// no tracker yet: points serve `linkage` (and the Python API) only.

#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include "LineFeatures.h"
#include "PrimitiveKind.h"

namespace primservo {
namespace {

/// (x, y) with L of paper eq. (4) (ViSP's vpFeaturePoint), the depth from the geometry.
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
  ImageMeasurement projectGeometry(const vpHomogeneousMatrix &) override {
    throw std::invalid_argument("points have no tracker in primservo: use them with 'linkage' only");
  }
  void setCurrentFromImage(const ImageMeasurement &) override {
    throw std::invalid_argument("points have no tracker in primservo: use them with 'linkage' only");
  }
  void setCurrentFromPose(const vpHomogeneousMatrix &cMo) override { build(cMo, current_); }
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
  bool tracked() const override { return false; }
};

}  // namespace

const PrimitiveKind &pointKind() {
  static const PointKind kind;
  return kind;
}

}  // namespace primservo
