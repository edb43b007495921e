#pragma once
// Exact area coverage of a pixel square by a convex region given as an
// intersection of half-planes (a straight silhouette edge, the two limbs of a
// cylinder, the four edges of a projected square): the box filter of the
// renderer in closed form, without supersampling.

#include <array>

namespace primservo {

/// a u + b v + c >= 0, pixel coordinates (u along a row, v down the image).
struct HalfPlane {
  double a = 0, b = 0, c = 0;
  double at(double u, double v) const { return a * u + b * v + c; }
};

/// Covered fraction of a pixel square and the centroid (u, v) of its covered part.
struct PixelCover {
  double fraction = 0;
  double u = 0, v = 0;
};

/// Coverage of the pixel square [u - ½, u + ½] × [v - ½, v + ½] by the
/// intersection of `count` half-planes (Sutherland–Hodgman clipping, then the
/// shoelace area and centroid). count ≤ 4.
PixelCover coverPixel(double u, double v, const HalfPlane *planes, int count);

/// Horizontal extent [u_min, u_max] of the rectangle [u0, u1] × [v0, v1]
/// clipped by `count` half-planes (count ≤ 4); false when nothing is left.
bool clippedExtent(double u0, double u1, double v0, double v1, const HalfPlane *planes, int count,
                   double &u_min, double &u_max);

}  // namespace primservo
