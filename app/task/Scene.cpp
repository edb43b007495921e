#include "Scene.h"

#include <cmath>

#include "PrimitiveKind.h"

namespace primservo {
namespace {

Vec3 cross(const Vec3 &a, const Vec3 &b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3 normalized(const Vec3 &a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return {a[0] / n, a[1] / n, a[2] / n};
}

}  // namespace

std::string primitiveTypeName(const Primitive &primitive) { return kindOf(primitive).name(); }

std::array<Vec3, 2> squareEdgeFrame(const SquarePrimitive &square) {
  const Vec3 n = normalized(square.normal);
  // Take the object x axis projected in the plane as the first edge direction;
  // fall back to y when the normal is (nearly) along x.
  const Vec3 seed = std::fabs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e2 = normalized(cross(n, seed));
  const Vec3 e1 = cross(e2, n);
  return {e1, e2};
}

Vec3 defaultHalfPlane(const LinePrimitive &line, const Vec3 &camera_in_object) {
  const Vec3 d = normalized(line.direction);
  Vec3 v{camera_in_object[0] - line.point[0], camera_in_object[1] - line.point[1], camera_in_object[2] - line.point[2]};
  const double along = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
  for (int i = 0; i < 3; ++i) v[i] -= along * d[i];  // from the line's nearest point to the camera
  // s = v̂ × d gives d × s = v̂ (d·d) − d (d·v̂) = v̂.
  return normalized(cross(normalized(v), d));
}

std::array<Vec3, 4> squareCorners(const SquarePrimitive &square) {
  const auto [e1, e2] = squareEdgeFrame(square);
  const double h = square.side / 2;
  std::array<Vec3, 4> corners;
  const double signs[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 3; ++i)
      corners[k][i] = square.center[i] + h * (signs[k][0] * e1[i] + signs[k][1] * e2[i]);
  return corners;
}

}  // namespace primservo
