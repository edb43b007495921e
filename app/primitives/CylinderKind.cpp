// The cylinder (paper eq. 5–7): its two limbs as features, tracked as two
// straight edges, seeded from the generators the camera sees (simulate), two
// pairs of points (run, init) or the two near-parallel edges with the most
// support (run, init: auto).

#include <cmath>

#include <visp3/core/vpCylinder.h>

#include "AutoDetect.h"
#include "LineFeatures.h"
#include "PrimitiveKind.h"
#include "SeedGeometry.h"
#include "TrackerParts.h"
#include "visp_ext/CylinderFeatures.h"
#include "visp_ext/CylinderReconstruction.h"

namespace primservo {
namespace {

/// The two limbs of a cylinder, (ρ1, θ1, ρ2, θ2) with L of paper eq. (7).
class CylinderBlock : public FeatureBlock {
 public:
  explicit CylinderBlock(const CylinderPrimitive &c)
      : radius_(c.radius), cylinder_(c.axis[0], c.axis[1], c.axis[2], c.point[0], c.point[1], c.point[2], c.radius) {}

  std::vector<std::string> names() const override { return {"rho1", "theta1", "rho2", "theta2"}; }

  void setDesiredFromPose(const vpHomogeneousMatrix &cdMo) override {
    buildCylinderLimbs(cylinder_, cdMo, desired_[0], desired_[1]);
  }
  /// `depth` is the distance from the optical centre to the axis (the paper's z_d): L at s_d is that
  /// of the cylinder with this image scaled to that distance (axis point and radius scaled alike).
  void setDesiredFromImage(const std::vector<double> &v, double depth) override {
    expectSize(v, 4, "a cylinder");
    desired_[0].setRhoTheta(v[0], v[1]);
    desired_[1].setRhoTheta(v[2], v[3]);
    const CylinderAxis axis = reconstructCylinderAxis(v[0], v[1], v[2], v[3], radius_);
    const double scale = depth / axis.point.frobeniusNorm();
    for (auto &limb : desired_)
      setLimbPlane(limb, scale * axis.point[0], scale * axis.point[1], scale * axis.point[2], scale * radius_);
  }
  std::vector<double> fromGeometry(const vpHomogeneousMatrix &cMo) override {
    vpFeatureLine limbs[2];
    buildCylinderLimbs(cylinder_, cMo, limbs[0], limbs[1]);
    alignLimbsToDesired(limbs[0], limbs[1], desired_[0], desired_[1]);
    return {limbs[0].getRho(), limbs[0].getTheta(), limbs[1].getRho(), limbs[1].getTheta()};
  }
  ImageMeasurement projectGeometry(const vpHomogeneousMatrix &cMo) override {
    const auto v = fromGeometry(cMo);
    return {{{v[0], v[1]}, {v[2], v[3]}}, std::nullopt, {}};
  }
  void setCurrentFromImage(const ImageMeasurement &m) override {
    expectLines(m, 2, "a cylinder");
    current_[0].setRhoTheta(m.lines[0].rho, m.lines[0].theta);
    current_[1].setRhoTheta(m.lines[1].rho, m.lines[1].theta);
    alignLimbsToDesired(current_[0], current_[1], desired_[0], desired_[1]);
    if (current_depth_needed_) setPlanesFromLines(current_);
  }
  void setCurrentFromPose(const vpHomogeneousMatrix &cMo) override {
    buildCylinderLimbs(cylinder_, cMo, current_[0], current_[1]);
    alignLimbsToDesired(current_[0], current_[1], desired_[0], desired_[1]);
  }
  std::vector<double> measurementRate(const ImageMeasurement &m, const vpColVector &v) override {
    if (!current_depth_needed_) setPlanesFromLines(current_);  // the depth terms of eq. (7)
    return lineMeasurementRates(m, {&current_[0], &current_[1]}, v);
  }
  std::vector<double> current() const override { return join(current_); }
  std::vector<double> desired() const override { return join(desired_); }
  void addTo(TaskFunction &task) override {
    task.addFeature(current_[0], desired_[0]);
    task.addFeature(current_[1], desired_[1]);
  }

 private:
  static std::vector<double> join(const vpFeatureLine (&l)[2]) {
    return {l[0].getRho(), l[0].getTheta(), l[1].getRho(), l[1].getTheta()};
  }
  /// Depth terms of eq. (7) from the two image lines and the known radius.
  void setPlanesFromLines(vpFeatureLine (&limbs)[2]) {
    const CylinderAxis axis = reconstructCylinderAxis(limbs[0].getRho(), limbs[0].getTheta(), limbs[1].getRho(),
                                                      limbs[1].getTheta(), radius_);
    for (auto &limb : limbs) setLimbPlane(limb, axis.point[0], axis.point[1], axis.point[2], radius_);
  }

  double radius_;
  vpCylinder cylinder_;
  vpFeatureLine current_[2], desired_[2];
};


/// The two generators of a cylinder along which the limbs lie (camera frame):
/// the cross-section circle's points whose tangent plane holds the optical centre.
void cylinderGenerators(const CylinderPrimitive &c, const vpHomogeneousMatrix &cMo, vpColVector ends[2][2]) {
  const vpColVector center = cameraPoint(cMo, c.point);
  vpColVector d(3);
  const vpRotationMatrix R = cMo.getRotationMatrix();
  for (int i = 0; i < 3; ++i) d[i] = R[i][0] * c.axis[0] + R[i][1] * c.axis[1] + R[i][2] * c.axis[2];
  const vpColVector P0 = center - vpColVector::dotProd(center, d) * d;  // axis point nearest the optical centre
  const double D = P0.frobeniusNorm();
  const vpColVector u = -P0 / D, w = vpColVector::crossProd(d, u);
  const double cos_phi = c.radius / D, sin_phi = std::sqrt(std::max(0.0, 1 - cos_phi * cos_phi));
  const double t_center = vpColVector::dotProd(center - P0, d);
  for (int k = 0; k < 2; ++k) {
    const vpColVector g = P0 + c.radius * (cos_phi * u + (k == 0 ? 1.0 : -1.0) * sin_phi * w);
    ends[k][0] = g + (t_center - c.length / 2) * d;
    ends[k][1] = g + (t_center + c.length / 2) * d;
  }
}

class CylinderKind : public PrimitiveKind {
 public:
  std::string name() const override { return "cylinder"; }
  std::unique_ptr<FeatureBlock> features(const Primitive &p) const override {
    return std::make_unique<CylinderBlock>(std::get<CylinderPrimitive>(p));
  }
  bool simulated() const override { return true; }
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeLinesTracker(2, settings, cam);
  }
  TrackerSeed seedFromGeometry(const Primitive &p, const vpHomogeneousMatrix &cMo, const vpCameraParameters &cam,
                               unsigned width, unsigned height) const override {
    TrackerSeed seed;
    vpColVector ends[2][2];
    cylinderGenerators(std::get<CylinderPrimitive>(p), cMo, ends);
    for (int k = 0; k < 2; ++k)
      seed.lines.push_back(seedSegment(cam, ends[k][0], ends[k][1], width, height, "limb " + std::to_string(k + 1)));
    return seed;
  }
  const std::optional<ImageInit> *init(const Primitive &p) const override { return &std::get<CylinderPrimitive>(p).init; }
  TrackerSeed seedFromPoints(const std::vector<vpImagePoint> &points) const override {
    TrackerSeed seed;
    seed.lines.push_back({points[0], points[1]});
    seed.lines.push_back({points[2], points[3]});
    return seed;
  }
  TrackerSeed detect(Detector &detector, const DetectionHint &hint, std::string &description,
                     nlohmann::json &record) const override {
    return detector.findLimbs(hint, description, record);
  }
};

}  // namespace

const PrimitiveKind &cylinderKind() {
  static const CylinderKind kind;
  return kind;
}

}  // namespace primservo
