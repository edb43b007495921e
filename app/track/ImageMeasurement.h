#pragma once
// What the trackers measure in one image, in normalised coordinates
// (x = (u − u0)/px, y = (v − v0)/py): the common currency of trackers and features.

#include <optional>
#include <vector>

namespace primservo {

/// x cos θ + y sin θ = ρ (ViSP's convention), normalised coordinates.
struct ImageLine {
  double rho = 0.0;
  double theta = 0.0;
};

/// Centre and ViSP's second-order moments n_ij = μ_ij / area, normalised coordinates.
struct ImageEllipse {
  double xc = 0.0, yc = 0.0;
  double n20 = 0.0, n11 = 0.0, n02 = 0.0;
};

/// An image point (a dot's centre of gravity), normalised coordinates.
struct ImagePoint {
  double x = 0.0, y = 0.0;
};

/// One primitive's measurement: its lines (a line 1, a cylinder 2, a square 4),
/// its ellipse (sphere, ellipse) or its point (point).
struct ImageMeasurement {
  std::vector<ImageLine> lines;
  std::optional<ImageEllipse> ellipse;
  std::vector<ImagePoint> points;
};

}  // namespace primservo
