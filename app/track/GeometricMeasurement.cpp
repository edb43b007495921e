#include "GeometricMeasurement.h"

namespace primservo {

GeometricMeasurement::GeometricMeasurement(FeatureStack &world, double feature_noise, unsigned seed)
    : world_(world), sigma_(feature_noise), engine_(seed) {}

std::vector<ImageMeasurement> GeometricMeasurement::measure(const vpHomogeneousMatrix &cMo) {
  std::vector<ImageMeasurement> measurements;
  measurements.reserve(world_.blocks.size());
  for (auto &block : world_.blocks) {
    ImageMeasurement m = block->projectGeometry(cMo);
    if (sigma_ > 0) {
      for (ImageLine &line : m.lines) {
        line.rho += sigma_ * normal_(engine_);
        line.theta += sigma_ * normal_(engine_);
      }
      if (m.ellipse) {
        // μ = 2 (n20 + n02) (visp_ext SphereFeature): the same δ/4 on both moments moves μ by δ.
        m.ellipse->xc += sigma_ * normal_(engine_);
        m.ellipse->yc += sigma_ * normal_(engine_);
        const double d = 0.25 * sigma_ * normal_(engine_);
        m.ellipse->n20 += d;
        m.ellipse->n02 += d;
      }
      for (ImagePoint &p : m.points) {
        p.x += sigma_ * normal_(engine_);
        p.y += sigma_ * normal_(engine_);
      }
    }
    measurements.push_back(std::move(m));
  }
  return measurements;
}

}  // namespace primservo
