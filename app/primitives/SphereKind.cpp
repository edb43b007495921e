// The sphere (paper §4.2, eq. 22): its image ellipse's centre and μ as
// features, tracked as one ellipse, seeded from its projection (simulate),
// contour points (run, init) or the contour best fitted by an ellipse (auto).

#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpSphere.h>

#include "AutoDetect.h"
#include "LineFeatures.h"
#include "PrimitiveKind.h"
#include "TrackerParts.h"
#include "visp_ext/SphereFeature.h"
#include "visp_ext/SphereReconstruction.h"

namespace primservo {
namespace {

/// (Xc, Yc, μ) of paper §4.2 with the exact interaction matrix (visp_ext/SphereFeature.h).
class SphereBlock : public FeatureBlock {
 public:
  explicit SphereBlock(const SpherePrimitive &s)
      : radius_(s.radius), sphere_(s.center[0], s.center[1], s.center[2], s.radius) {}

  std::vector<std::string> names() const override { return {"xc", "yc", "mu"}; }

  void setDesiredFromPose(const vpHomogeneousMatrix &cdMo) override {
    sphere_.track(cdMo);
    desired_.buildFrom(sphere_);
  }
  void setDesiredFromImage(const std::vector<double> &v, double depth) override {
    expectSize(v, 3, "a sphere");
    desired_.buildFrom(v[0], v[1], v[2], 0, 0, 1);
    desired_.setSphereDepth(v[0] * depth, v[1] * depth, depth, radius_);
  }
  std::vector<double> fromGeometry(const vpHomogeneousMatrix &cMo) override {
    sphere_.track(cMo);
    SphereFeature s;
    s.buildFrom(sphere_);
    return {s.getXc(), s.getYc(), s.getMu()};
  }
  ImageMeasurement projectGeometry(const vpHomogeneousMatrix &cMo) override {
    sphere_.track(cMo);
    SphereFeature s;
    s.buildFrom(sphere_);
    return {{}, ImageEllipse{s.getXc(), s.getYc(), s.get_n20(), s.get_n11(), s.get_n02()}, {}};
  }
  void setCurrentFromImage(const ImageMeasurement &m) override {
    if (!m.ellipse) throw std::invalid_argument("a sphere needs a tracked ellipse");
    const ImageEllipse &e = *m.ellipse;
    current_.buildFrom(e.xc, e.yc, e.n20, e.n11, e.n02, 0, 0, 1);
    if (current_depth_needed_) setDepthFromRadius(current_, radius_);
  }
  void setCurrentFromPose(const vpHomogeneousMatrix &cMo) override {
    sphere_.track(cMo);
    current_.buildFrom(sphere_);
  }
  std::vector<double> measurementRate(const ImageMeasurement &m, const vpColVector &v) override {
    if (!m.ellipse) return {};
    if (!current_depth_needed_) setDepthFromRadius(current_, radius_);
    const vpColVector rate = current_.interaction() * v;  // (ẋc, ẏc, μ̇)
    // The moments scale with μ (a sphere's image stays a near-circle of the same shape).
    const double scale = current_.getMu() > 0 ? rate[2] / current_.getMu() : 0.0;
    const ImageEllipse &e = *m.ellipse;
    return {rate[0], rate[1], e.n20 * scale, e.n11 * scale, e.n02 * scale};
  }
  std::vector<double> current() const override { return {current_.getXc(), current_.getYc(), current_.getMu()}; }
  std::vector<double> desired() const override { return {desired_.getXc(), desired_.getYc(), desired_.getMu()}; }
  void addTo(TaskFunction &task) override { task.addFeature(current_, desired_); }

 private:
  double radius_;
  vpSphere sphere_;
  SphereFeature current_, desired_;
};


class SphereKind : public PrimitiveKind {
 public:
  std::string name() const override { return "sphere"; }
  std::unique_ptr<FeatureBlock> features(const Primitive &p) const override {
    return std::make_unique<SphereBlock>(std::get<SpherePrimitive>(p));
  }
  bool simulated() const override { return true; }
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeEllipseTracker(settings, cam, EllipseModel::sphere);
  }
  TrackerSeed seedFromGeometry(const Primitive &p, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                               unsigned width, unsigned height) const override {
    const SpherePrimitive &sp = std::get<SpherePrimitive>(p);
    TrackerSeed seed;
    vpSphere sphere(sp.center[0], sp.center[1], sp.center[2], sp.radius);
    sphere.track(cMo);
    if (sphere.cP[2] <= 0) throw TrackingLost("the sphere is behind the camera");
    const double px = cam.get_px(), py = cam.get_py();
    vpMeterPixelConversion::convertPoint(cam, sphere.get_x(), sphere.get_y(), seed.ellipse_center);
    seed.has_ellipse = true;
    seed.n20 = sphere.get_n20() * px * px;
    seed.n11 = sphere.get_n11() * px * py;
    seed.n02 = sphere.get_n02() * py * py;
    const double u = seed.ellipse_center.get_u(), v = seed.ellipse_center.get_v();
    if (u < 0 || v < 0 || u >= width || v >= height) throw TrackingLost("the sphere is not in the image");
    return seed;
  }
  const std::optional<ImageInit> *init(const Primitive &p) const override { return &std::get<SpherePrimitive>(p).init; }
  TrackerSeed detect(Detector &detector, const DetectionHint &hint, std::string &description,
                     nlohmann::json &record) const override {
    return detector.findEllipse(hint, description, record);
  }
};

}  // namespace

const PrimitiveKind &sphereKind() {
  static const SphereKind kind;
  return kind;
}

}  // namespace primservo
