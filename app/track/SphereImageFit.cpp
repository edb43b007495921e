#include "SphereImageFit.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpSphere.h>

#include "TrackerParts.h"

namespace primservo {
namespace {

constexpr int kIterations = 20;
constexpr int kTrimPasses = 3;
constexpr double kConvergedRad = 1e-9;  // parameter step below which the fit has converged

using Ray = std::array<double, 3>;

Ray unitRay(double x, double y) {
  const double n = std::sqrt(x * x + y * y + 1);
  return {x / n, y / n, 1 / n};
}

/// Angle between a ray and the cone's surface (positive outside).
double angleOff(const Ray &r, const SphereCone &c) {
  const Ray a = unitRay(c.x, c.y);
  const double dot = r[0] * a[0] + r[1] * a[1] + r[2] * a[2];
  const double cx = r[1] * a[2] - r[2] * a[1], cy = r[2] * a[0] - r[0] * a[2], cz = r[0] * a[1] - r[1] * a[0];
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) - c.half_angle;
}

/// Gauss-Newton (Levenberg-damped, numeric Jacobian) on the kept rays; false when it fails.
bool solve(const std::vector<Ray> &rays, const std::vector<bool> &keep, SphereCone &cone) {
  double lambda = 1e-6;
  auto cost = [&](const SphereCone &c) {
    double s = 0;
    for (size_t i = 0; i < rays.size(); ++i)
      if (keep[i]) s += std::pow(angleOff(rays[i], c), 2);
    return s;
  };
  double current = cost(cone);
  for (int it = 0; it < kIterations; ++it) {
    double JtJ[3][3] = {}, Jtr[3] = {};
    const double h = 1e-7;
    for (size_t i = 0; i < rays.size(); ++i) {
      if (!keep[i]) continue;
      const double r0 = angleOff(rays[i], cone);
      double J[3];
      SphereCone d = cone;
      d.x += h;
      J[0] = (angleOff(rays[i], d) - r0) / h;
      d = cone;
      d.y += h;
      J[1] = (angleOff(rays[i], d) - r0) / h;
      J[2] = -1;
      for (int a = 0; a < 3; ++a) {
        Jtr[a] += J[a] * r0;
        for (int b = 0; b < 3; ++b) JtJ[a][b] += J[a] * J[b];
      }
    }
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      double A[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) A[a][b] = JtJ[a][b] + (a == b ? lambda * (JtJ[a][a] + 1e-12) : 0);
      // Solve A δ = −Jᵀr by Cramer's rule (3×3).
      const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                         A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                         A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
      if (!(std::fabs(det) > 0)) return false;
      double delta[3];
      for (int col = 0; col < 3; ++col) {
        double M[3][3];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) M[a][b] = b == col ? -Jtr[a] : A[a][b];
        delta[col] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                      M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
      }
      SphereCone next{cone.x + delta[0], cone.y + delta[1], cone.half_angle + delta[2]};
      const double c = cost(next);
      if (c <= current) {
        const double step = std::fabs(delta[0]) + std::fabs(delta[1]) + std::fabs(delta[2]);
        cone = next, current = c, improved = true, lambda = std::max(lambda / 10, 1e-9);
        if (step < kConvergedRad) return cone.half_angle > 0 && cone.half_angle < M_PI / 2;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;  // at a minimum to the damping's resolution
  }
  return std::isfinite(current) && cone.half_angle > 0 && cone.half_angle < M_PI / 2;
}

}  // namespace

SphereCone coneFromEllipse(const ImageEllipse &e) {
  // n20 + n02 = (a² + b²) / 4: a circle of radius r has r = sqrt(2 (n20 + n02)).
  const double r = std::sqrt(std::max(0.0, 2 * (e.n20 + e.n02)));
  const double d = std::sqrt(1 + e.xc * e.xc + e.yc * e.yc);
  return {e.xc, e.yc, std::atan(r / d)};
}

ImageEllipse ellipseFromCone(const SphereCone &cone) {
  const Ray a = unitRay(cone.x, cone.y);
  vpSphere sphere(a[0], a[1], a[2], std::sin(cone.half_angle));
  sphere.track(vpHomogeneousMatrix());
  return {sphere.get_x(), sphere.get_y(), sphere.get_n20(), sphere.get_n11(), sphere.get_n02()};
}

std::optional<ImageEllipse> fitSphereImage(const std::vector<vpImagePoint> &points, const vpCameraParameters &cam,
                                           const ImageEllipse &start) {
  if (points.size() < 4) return std::nullopt;
  std::vector<Ray> rays;
  rays.reserve(points.size());
  for (const auto &p : points) {
    double x = 0, y = 0;
    vpPixelMeterConversion::convertPoint(cam, p, x, y);
    rays.push_back(unitRay(x, y));
  }
  SphereCone cone = coneFromEllipse(start);
  std::vector<bool> keep(rays.size(), true);
  for (int pass = 0; pass < kTrimPasses; ++pass) {
    if (!solve(rays, keep, cone)) return std::nullopt;
    std::vector<double> off, kept;
    for (size_t i = 0; i < rays.size(); ++i) {
      off.push_back(std::fabs(angleOff(rays[i], cone)));
      if (keep[i]) kept.push_back(off.back());
    }
    const double limit = std::max(3 * 1.4826 * median(kept), 0.5 / cam.get_px());
    bool changed = false;
    size_t count = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const bool k = off[i] <= limit;
      changed = changed || k != keep[i];
      keep[i] = k;
      count += k;
    }
    if (count < 4) return std::nullopt;
    if (!changed) break;
  }
  return ellipseFromCone(cone);
}

}  // namespace primservo
