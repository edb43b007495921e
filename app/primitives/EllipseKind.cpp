// An ellipse known only in the image (run): a circle or a blob's contour,
// ViSP's five ellipse features, tracked as one ellipse, seeded from contour
// points (init) or the contour best fitted by an ellipse (auto).

#include <visp3/visual_features/vpFeatureEllipse.h>

#include "AutoDetect.h"
#include "LineFeatures.h"
#include "PrimitiveKind.h"
#include "TrackerParts.h"

namespace primservo {
namespace {

/// ViSP's 5 ellipse features (x, y, n20, n11, n02), the geometry unknown.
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


class EllipseKind : public PrimitiveKind {
 public:
  std::string name() const override { return "ellipse"; }
  std::unique_ptr<FeatureBlock> features(const Primitive &) const override { return std::make_unique<EllipseBlock>(); }
  std::unique_ptr<PrimitiveTracker> tracker(const TrackerSpec &settings, const vpCameraParameters &cam) const override {
    return makeEllipseTracker(settings, cam);
  }
  const std::optional<ImageInit> *init(const Primitive &p) const override { return &std::get<EllipsePrimitive>(p).init; }
  TrackerSeed detect(Detector &detector, const DetectionHint &hint, std::string &description,
                     nlohmann::json &record) const override {
    return detector.findEllipse(hint, description, record);
  }
};

}  // namespace

const PrimitiveKind &ellipseKind() {
  static const EllipseKind kind;
  return kind;
}

}  // namespace primservo
