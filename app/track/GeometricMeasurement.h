#pragma once
// simulate --geometric: the image measurement of each primitive from the
// geometry (what a perfect tracker would report), plus optional Gaussian
// noise of σ = render.feature_noise on every feature of s (ρ and θ of each
// line, xc, yc and μ of a sphere) — no image is rendered or tracked.

#include <random>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

#include "FeatureBlocks.h"
#include "ImageMeasurement.h"

namespace primservo {

class GeometricMeasurement {
 public:
  /// `world` gives the true geometry (with s_d set, for the line conventions);
  /// it must outlive this object. Same seed, same noise.
  GeometricMeasurement(FeatureStack &world, double feature_noise, unsigned seed);

  /// One measurement per primitive at cMo.
  std::vector<ImageMeasurement> measure(const vpHomogeneousMatrix &cMo);

 private:
  FeatureStack &world_;
  double sigma_;
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace primservo
