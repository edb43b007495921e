#pragma once
// The image of a sphere fitted to edge points: three parameters, not an
// ellipse's five. A sphere is seen as the cone of the rays tangent to it,
// whose axis points at its centre and whose half-angle α has sin α = R / |C|
// (C the centre in the camera frame); the image contour is that cone cut by
// the plane z = 1. On the arc of a sphere cut by the image border (half of
// the contour or less) a general ellipse fit is ill-conditioned (its width
// along the cut drifts by a factor of two), the cone is not.

#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>

#include "ImageMeasurement.h"

namespace primservo {

/// The cone of a sphere's image: its axis through (x, y, 1) (normalised
/// coordinates of the direction of the sphere's centre) and its half-angle.
struct SphereCone {
  double x = 0, y = 0;
  double half_angle = 0;  ///< radians
};

/// The cone closest to an ellipse (a start for the fit): axis through its centre, same area.
SphereCone coneFromEllipse(const ImageEllipse &e);
/// The ellipse (centre and n_ij, normalised) a cone cuts in the plane z = 1.
ImageEllipse ellipseFromCone(const SphereCone &cone);

/// Gauss-Newton fit of the cone to edge points (pixels), started from
/// `start`, on the angles between each point's ray and the cone's surface;
/// points more than 3 robust sigmas (and 0.5 px) off are dropped and the fit
/// repeated. Nothing with fewer than 4 points or when it does not converge.
std::optional<ImageEllipse> fitSphereImage(const std::vector<vpImagePoint> &points, const vpCameraParameters &cam,
                                           const ImageEllipse &start);

}  // namespace primservo
