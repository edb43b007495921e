#pragma once
// Image ellipses (normalised centre and moments n_ij, as vpFeatureEllipse
// holds them) measured against pixels: the ellipse in pixels with its axes,
// the distance of a pixel to it, where a pixel lies along it, and the
// largest stretch of the contour without an edge point.

#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "ImageMeasurement.h"

namespace primservo {

/// An ellipse in pixels: centre, ViSP's moments n_ij (pixels²), and its axes.
struct PixelEllipse {
  double u = 0, v = 0, n20 = 0, n11 = 0, n02 = 0;
  double a = 0, b = 0, ce = 1, se = 0;  ///< semi-axes and the major axis direction

  /// The point at parameter t, the angle from the major axis (the
  /// parametrisation vpMeEllipse uses for its arcs).
  vpImagePoint at(double t) const;
  /// The parameter t of the contour point nearest p in that parametrisation
  /// (p's angle once the ellipse is made a circle), in (−π, π].
  double parameterOf(const vpImagePoint &p) const;
};

PixelEllipse toPixels(const vpCameraParameters &cam, const ImageEllipse &e);

/// Distance in pixels from p to the ellipse, to first order.
double pixelDistance(const PixelEllipse &e, const vpImagePoint &p);

/// The longest stretch of e's parameter (radians, 0 … 2π) with none of
/// `points` in it: 2π with fewer than two.
double largestGap(const PixelEllipse &e, const std::vector<vpImagePoint> &points);

}  // namespace primservo
