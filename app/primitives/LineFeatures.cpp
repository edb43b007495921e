#include "LineFeatures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <visp3/visual_features/vpFeatureBuilder.h>

#include "visp_ext/LineConvention.h"

namespace primservo {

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
vpLine makeLine(const Vec3 &point, const Vec3 &direction, const Vec3 *preferred_normal) {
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

namespace {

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


}  // namespace

std::unique_ptr<FeatureBlock> makeLinesBlock(std::vector<vpLine> lines, std::vector<std::string> names, bool geometry) {
  return std::make_unique<LinesBlock>(std::move(lines), std::move(names), geometry);
}

}  // namespace primservo
