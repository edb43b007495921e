#include "FeatureBlocks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <visp3/core/vpCylinder.h>
#include <visp3/core/vpLine.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpSphere.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeatureEllipse.h>
#include <visp3/visual_features/vpFeatureLine.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include "visp_ext/CylinderFeatures.h"
#include "visp_ext/CylinderReconstruction.h"
#include "visp_ext/LineConvention.h"
#include "visp_ext/SphereFeature.h"
#include "visp_ext/SphereReconstruction.h"

namespace primservo {
namespace {

void expectSize(const std::vector<double> &values, size_t n, const char *what) {
  if (values.size() != n)
    throw std::invalid_argument(std::string(what) + " takes " + std::to_string(n) + " desired features, got " +
                                std::to_string(values.size()));
}

void expectLines(const ImageMeasurement &m, size_t n, const char *what) {
  if (m.lines.size() != n)
    throw std::invalid_argument(std::string(what) + " needs " + std::to_string(n) + " tracked lines, got " +
                                std::to_string(m.lines.size()));
}

/// A 3D line as the intersection of two planes, as vpLine wants it: the
/// planes through the line with normals n1, n2 orthogonal to its direction.
vpLine makeLine(const Vec3 &point, const Vec3 &direction, const Vec3 *preferred_normal = nullptr) {
  vpColVector d(3), n1(3);
  for (int i = 0; i < 3; ++i) d[i] = direction[i];
  if (preferred_normal) {
    for (int i = 0; i < 3; ++i) n1[i] = (*preferred_normal)[i];
  } else {
    vpColVector seed(3, 0.0);
    seed[std::fabs(d[0]) < 0.9 ? 0 : 1] = 1.0;
    n1 = vpColVector::crossProd(d, seed);
  }
  n1.normalize();
  vpColVector n2 = vpColVector::crossProd(d, n1);
  n2.normalize();
  double D1 = 0, D2 = 0;
  for (int i = 0; i < 3; ++i) {
    D1 -= n1[i] * point[i];
    D2 -= n2[i] * point[i];
  }
  vpLine line;
  line.setWorldCoordinates(n1[0], n1[1], n1[2], D1, n2[0], n2[1], n2[2], D2);
  return line;
}

/// The rate of each measured line in its own representation (ρ, θ), from the
/// feature line that stands for the same image line — as it is, or as
/// (−ρ, θ ± π) after the alignment with s_d.
std::vector<double> lineMeasurementRates(const ImageMeasurement &m, std::vector<vpFeatureLine *> features,
                                         const vpColVector &v) {
  std::vector<vpColVector> rates;
  for (auto *f : features) rates.push_back(f->interaction() * v);
  std::vector<double> out;
  for (const auto &line : m.lines) {
    double best = INFINITY, sign = 1;
    size_t match = 0;
    for (size_t j = 0; j < features.size(); ++j) {
      const double rho = features[j]->getRho(), theta = features[j]->getTheta();
      const double same = std::fabs(line.rho - rho) + std::fabs(wrapAngle(line.theta - theta));
      const double flipped = std::fabs(line.rho + rho) + std::fabs(wrapAngle(line.theta - theta - M_PI));
      if (same < best) best = same, match = j, sign = 1;
      if (flipped < best) best = flipped, match = j, sign = -1;
    }
    out.push_back(sign * rates[match][0]);
    out.push_back(rates[match][1]);
  }
  return out;
}

// --- cylinder: two limbs (paper eq. 5–7) -----------------------------------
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
    return {{{v[0], v[1]}, {v[2], v[3]}}, std::nullopt};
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

// --- sphere: (Xc, Yc, μ) of paper §4.2 --------------------------------------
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
    return {{}, ImageEllipse{s.getXc(), s.getYc(), s.get_n20(), s.get_n11(), s.get_n02()}};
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

// --- lines: a line, or the four edges of a square ---------------------------
/// A set of 3D lines seen as image lines (ρ, θ), each aligned with its desired line.
class LinesBlock : public FeatureBlock {
 public:
  LinesBlock(std::vector<vpLine> lines, std::vector<std::string> names, bool geometry)
      : lines_(std::move(lines)), names_(std::move(names)), geometry_(geometry),
        current_(names_.size() / 2), desired_(names_.size() / 2), planes_(names_.size() / 2) {
    for (size_t k = 0; k < current_.size(); ++k) order_.push_back(k);
  }

  std::vector<std::string> names() const override { return names_; }

  void setDesiredFromPose(const vpHomogeneousMatrix &cdMo) override {
    requireGeometry();
    for (size_t k = 0; k < lines_.size(); ++k) {
      buildFromLine(k, cdMo, desired_[k]);
      planes_[k] = planeOf(k);
    }
  }
  void setDesiredFromImage(const std::vector<double> &v, double depth) override {
    expectSize(v, names_.size(), "this primitive");
    for (size_t k = 0; k < desired_.size(); ++k) {
      // Unknown geometry: the line is taken in the plane z = depth facing the camera.
      planes_[k] = {0, 0, 1, -depth};
      desired_[k].buildFrom(v[2 * k], v[2 * k + 1], 0, 0, 1, -depth);
    }
  }
  std::vector<double> fromGeometry(const vpHomogeneousMatrix &cMo) override {
    requireGeometry();
    std::vector<double> values;
    for (size_t k = 0; k < lines_.size(); ++k) {
      vpFeatureLine line;
      buildFromLine(k, cMo, line);
      alignLineToReference(line, desired_[k]);
      values.push_back(line.getRho());
      values.push_back(line.getTheta());
    }
    return values;
  }
  ImageMeasurement projectGeometry(const vpHomogeneousMatrix &cMo) override {
    ImageMeasurement m;
    const auto values = fromGeometry(cMo);
    for (size_t k = 0; k < lines_.size(); ++k) m.lines.push_back({values[2 * k], values[2 * k + 1]});
    return m;
  }
  void matchOnNextUpdate() override { rematch_ = true; }

  void setCurrentFromImage(const ImageMeasurement &m) override {
    expectLines(m, current_.size(), "this primitive");
    if (rematch_) {
      order_ = bestMatch(m);
      rematch_ = false;
    }
    for (size_t k = 0; k < current_.size(); ++k) {
      // The depth terms stay those of s_d: a line alone does not give its depth.
      const auto &p = planes_[k];
      const ImageLine &line = m.lines[order_[k]];
      current_[k].buildFrom(line.rho, line.theta, p[0], p[1], p[2], p[3]);
      alignLineToReference(current_[k], desired_[k]);
    }
  }
  void setCurrentFromPose(const vpHomogeneousMatrix &cMo) override {
    requireGeometry();
    for (size_t k = 0; k < lines_.size(); ++k) {
      buildFromLine(k, cMo, current_[k]);
      alignLineToReference(current_[k], desired_[k]);
    }
  }
  std::vector<double> measurementRate(const ImageMeasurement &m, const vpColVector &v) override {
    std::vector<vpFeatureLine *> features;
    for (auto &f : current_) features.push_back(&f);
    return lineMeasurementRates(m, features, v);  // depth terms of s_d: a line alone does not give its depth
  }
  std::vector<double> current() const override { return join(current_); }
  std::vector<double> desired() const override { return join(desired_); }
  void addTo(TaskFunction &task) override {
    for (size_t k = 0; k < current_.size(); ++k) task.addFeature(current_[k], desired_[k]);
  }

 private:
  void requireGeometry() const {
    if (!geometry_) throw std::invalid_argument("a line known only in the image has no geometry (give desired_features)");
  }
  void buildFromLine(size_t k, const vpHomogeneousMatrix &cMo, vpFeatureLine &feature) {
    lines_[k].track(cMo);
    vpFeatureBuilder::create(feature, lines_[k]);
  }
  /// The plane vpFeatureBuilder chose for line k at the last pose: the one of
  /// the two whose distance to the optical centre is larger (as ViSP does).
  std::array<double, 4> planeOf(size_t k) const {
    const vpColVector &c = lines_[k].cP;
    return std::fabs(c[3]) > std::fabs(c[7]) ? std::array<double, 4>{c[0], c[1], c[2], c[3]}
                                             : std::array<double, 4>{c[4], c[5], c[6], c[7]};
  }
  static std::vector<double> join(const std::vector<vpFeatureLine> &lines) {
    std::vector<double> values;
    for (const auto &l : lines) {
      values.push_back(l.getRho());
      values.push_back(l.getTheta());
    }
    return values;
  }

  /// The assignment of measured lines to desired ones with the smallest
  /// Σ (ρ − ρ_d)² + (θ − θ_d)², each line in its representation nearest s_d.
  std::vector<size_t> bestMatch(const ImageMeasurement &m) const {
    std::vector<size_t> order(current_.size()), best;
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    double best_cost = INFINITY;
    do {
      double cost = 0;
      for (size_t k = 0; k < order.size(); ++k) {
        double rho = m.lines[order[k]].rho, theta = m.lines[order[k]].theta;
        alignLineToReference(rho, theta, desired_[k].getRho(), desired_[k].getTheta());
        cost += std::pow(rho - desired_[k].getRho(), 2) + std::pow(theta - desired_[k].getTheta(), 2);
      }
      if (cost < best_cost) best_cost = cost, best = order;
    } while (std::next_permutation(order.begin(), order.end()));
    return best;
  }

  std::vector<vpLine> lines_;
  std::vector<std::string> names_;
  bool geometry_;
  bool rematch_ = false;
  std::vector<size_t> order_;  ///< measured line feeding each feature line
  std::vector<vpFeatureLine> current_, desired_;
  std::vector<std::array<double, 4>> planes_;
};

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
  return std::make_unique<LinesBlock>(std::move(edges), std::move(names), true);
}

// --- point (x, y), eq. (4) ------------------------------------------------------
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

// --- ellipse known only in the image: ViSP's 5 features -----------------------
class EllipseBlock : public FeatureBlock {
 public:
  std::vector<std::string> names() const override { return {"x", "y", "n20", "n11", "n02"}; }
  void setDesiredFromPose(const vpHomogeneousMatrix &) override {
    throw std::invalid_argument("an ellipse known only in the image has no geometry (give desired_features)");
  }
  void setDesiredFromImage(const std::vector<double> &v, double depth) override {
    expectSize(v, 5, "an ellipse");
    // Unknown geometry: the ellipse is taken as a planar contour facing the camera at `depth`.
    depth_ = depth;
    desired_.buildFrom(v[0], v[1], v[2], v[3], v[4], 0, 0, 1 / depth);
  }
  std::vector<double> fromGeometry(const vpHomogeneousMatrix &) override {
    throw std::invalid_argument("an ellipse known only in the image has no ground truth");
  }
  ImageMeasurement projectGeometry(const vpHomogeneousMatrix &) override {
    throw std::invalid_argument("an ellipse known only in the image cannot be projected");
  }
  void setCurrentFromImage(const ImageMeasurement &m) override {
    if (!m.ellipse) throw std::invalid_argument("an ellipse needs a tracked ellipse");
    const ImageEllipse &e = *m.ellipse;
    current_.buildFrom(e.xc, e.yc, e.n20, e.n11, e.n02, 0, 0, 1 / depth_);
  }
  void setCurrentFromPose(const vpHomogeneousMatrix &) override {
    throw std::invalid_argument("an ellipse known only in the image has no geometry");
  }
  std::vector<double> measurementRate(const ImageMeasurement &, const vpColVector &v) override {
    const vpColVector rate = current_.interaction() * v;  // the measurement is the feature
    return {rate[0], rate[1], rate[2], rate[3], rate[4]};
  }
  std::vector<double> current() const override { return values(current_); }
  std::vector<double> desired() const override { return values(desired_); }
  void addTo(TaskFunction &task) override { task.addFeature(current_, desired_); }

 private:
  static std::vector<double> values(const vpFeatureEllipse &e) {
    return {e.get_x(), e.get_y(), e.get_n20(), e.get_n11(), e.get_n02()};
  }
  double depth_ = 1.0;
  vpFeatureEllipse current_, desired_;
};

}  // namespace

std::unique_ptr<FeatureBlock> makeFeatureBlock(const Primitive &primitive) {
  struct Maker {
    std::unique_ptr<FeatureBlock> operator()(const CylinderPrimitive &c) const { return std::make_unique<CylinderBlock>(c); }
    std::unique_ptr<FeatureBlock> operator()(const SpherePrimitive &s) const { return std::make_unique<SphereBlock>(s); }
    std::unique_ptr<FeatureBlock> operator()(const SquarePrimitive &s) const { return makeSquareBlock(s); }
    std::unique_ptr<FeatureBlock> operator()(const LinePrimitive &l) const {
      std::vector<vpLine> lines;
      if (l.geometry) lines.push_back(makeLine(l.point, l.direction));
      else lines.emplace_back();
      return std::make_unique<LinesBlock>(std::move(lines), std::vector<std::string>{"rho", "theta"}, l.geometry);
    }
    std::unique_ptr<FeatureBlock> operator()(const PointPrimitive &p) const { return std::make_unique<PointBlock>(p); }
    std::unique_ptr<FeatureBlock> operator()(const EllipsePrimitive &) const { return std::make_unique<EllipseBlock>(); }
  };
  return std::visit(Maker{}, primitive);
}

FeatureStack makeFeatureStack(const std::vector<Primitive> &scene) {
  FeatureStack stack;
  for (const auto &primitive : scene) stack.blocks.push_back(makeFeatureBlock(primitive));
  return stack;
}

std::vector<std::string> FeatureStack::names() const {
  std::vector<std::string> names;
  for (size_t k = 0; k < blocks.size(); ++k)
    for (const auto &name : blocks[k]->names())
      names.push_back(blocks.size() > 1 ? std::to_string(k) + ":" + name : name);
  return names;
}

size_t FeatureStack::size() const {
  size_t n = 0;
  for (const auto &block : blocks) n += block->size();
  return n;
}

std::vector<std::vector<double>> FeatureStack::split(const std::vector<double> &stacked) const {
  if (stacked.size() != size())
    throw std::invalid_argument("expected " + std::to_string(size()) + " feature values, got " +
                                std::to_string(stacked.size()));
  std::vector<std::vector<double>> slices;
  size_t offset = 0;
  for (const auto &block : blocks) {
    slices.emplace_back(stacked.begin() + offset, stacked.begin() + offset + block->size());
    offset += block->size();
  }
  return slices;
}

namespace {
template <class Get> std::vector<double> concat(const std::vector<std::unique_ptr<FeatureBlock>> &blocks, Get get) {
  std::vector<double> values;
  for (const auto &block : blocks) {
    const auto v = get(*block);
    values.insert(values.end(), v.begin(), v.end());
  }
  return values;
}
}  // namespace

std::vector<double> FeatureStack::current() const {
  return concat(blocks, [](const FeatureBlock &b) { return b.current(); });
}
std::vector<double> FeatureStack::desired() const {
  return concat(blocks, [](const FeatureBlock &b) { return b.desired(); });
}
std::vector<double> FeatureStack::fromGeometry(const vpHomogeneousMatrix &cMo) {
  return concat(blocks, [&](FeatureBlock &b) { return b.fromGeometry(cMo); });
}
void FeatureStack::addTo(TaskFunction &task) {
  for (auto &block : blocks) block->addTo(task);
}

}  // namespace primservo
