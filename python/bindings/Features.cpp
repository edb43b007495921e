// Features of one primitive seen from cMo, with their interaction matrix:
// s and L (k × 6, ds/dt = L T_c, paper eq. 3), computed by visp_ext and ViSP.

#include <cmath>

#include <pybind11/stl.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpLine.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpSphere.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include "Bindings.h"
#include "visp_ext/CylinderFeatures.h"
#include "visp_ext/LineConvention.h"
#include "visp_ext/SphereFeature.h"

namespace primservo::bindings {
namespace {

using Vec = std::array<double, 3>;

Vec unit(const Vec &v, const char *name) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(n > 0) || !std::isfinite(n)) throw py::value_error(std::string(name) + ": expected a non-zero direction");
  return {v[0] / n, v[1] / n, v[2] / n};
}

void checkPositive(double value, const char *name) {
  if (!(value > 0) || !std::isfinite(value))
    throw py::value_error(std::string(name) + ": expected a positive length, got " + std::to_string(value));
}

Vec cross(const Vec &a, const Vec &b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Camera-frame coordinates of an object-frame point / direction.
Vec pointInCamera(const vpHomogeneousMatrix &cMo, const Vec &p) {
  Vec out;
  for (unsigned i = 0; i < 3; ++i) out[i] = cMo[i][0] * p[0] + cMo[i][1] * p[1] + cMo[i][2] * p[2] + cMo[i][3];
  return out;
}
Vec directionInCamera(const vpHomogeneousMatrix &cMo, const Vec &d) {
  Vec out;
  for (unsigned i = 0; i < 3; ++i) out[i] = cMo[i][0] * d[0] + cMo[i][1] * d[1] + cMo[i][2] * d[2];
  return out;
}

py::tuple result(const std::vector<double> &s, const vpMatrix &L) {
  return py::make_tuple(toNumpy(s), toNumpy(L));
}

/// Cylinder limbs (paper eq. 6–7): ViSP's limbs and vpFeatureLine rows with the
/// polar plane of setLimbPlane(), put in the order and (ρ, θ) branch of eq. (6).
py::tuple cylinderFeatures(const Array &cMo_array, const Array &point_array, const Array &axis_array, double radius) {
  const vpHomogeneousMatrix cMo = toHomogeneous(cMo_array, "cMo");
  const Vec point = toVec3(point_array, "point");
  const Vec axis = unit(toVec3(axis_array, "axis"), "axis");
  checkPositive(radius, "radius");
  vpCylinder cylinder(axis[0], axis[1], axis[2], point[0], point[1], point[2], radius);
  vpFeatureLine limbs[2], paper[2];
  try {
    cylinder.changeFrame(cMo);
    const CylinderLimbs eq6 = cylinderLimbsFromPaper(cylinder);
    paper[0].setRhoTheta(eq6.rho1, eq6.theta1);
    paper[1].setRhoTheta(eq6.rho2, eq6.theta2);
    buildCylinderLimbs(cylinder, cMo, limbs[0], limbs[1]);
  } catch (const vpException &error) {
    throw py::value_error("cMo: no limbs at this pose (" + error.getStringMessage() + ")");
  }
  alignLimbsToDesired(limbs[0], limbs[1], paper[0], paper[1]);
  vpMatrix L = limbs[0].interaction();
  L.stack(limbs[1].interaction());
  return result({limbs[0].getRho(), limbs[0].getTheta(), limbs[1].getRho(), limbs[1].getTheta()}, L);
}

/// Sphere (paper §4.2): s = (Xc, Yc, μ) and its exact interaction matrix.
py::tuple sphereFeatures(const Array &cMo_array, const Array &center_array, double radius) {
  const vpHomogeneousMatrix cMo = toHomogeneous(cMo_array, "cMo");
  const Vec center = toVec3(center_array, "center");
  checkPositive(radius, "radius");
  const Vec c = pointInCamera(cMo, center);
  if (!(c[2] > radius)) throw py::value_error("cMo: the sphere is not entirely in front of the camera");
  vpSphere sphere(center[0], center[1], center[2], radius);
  sphere.track(cMo);
  SphereFeature feature;
  feature.buildFrom(sphere);
  return result({feature.getXc(), feature.getYc(), feature.getMu()}, feature.interaction());
}

/// 3D line: (ρ, θ) of its image, x cos θ + y sin θ = ρ, on the branch whose
/// normal (cos θ, sin θ, −ρ) is along p × d (camera frame); L from vpFeatureLine.
py::tuple lineFeatures(const Array &cMo_array, const Array &point_array, const Array &direction_array) {
  const vpHomogeneousMatrix cMo = toHomogeneous(cMo_array, "cMo");
  const Vec point = toVec3(point_array, "point");
  const Vec d = unit(toVec3(direction_array, "direction"), "direction");
  const Vec n = cross(pointInCamera(cMo, point), directionInCamera(cMo, d));
  const double n_xy = std::hypot(n[0], n[1]);
  const double n_norm = std::sqrt(n_xy * n_xy + n[2] * n[2]);
  if (!(n_xy > 1e-12 * std::max(1.0, n_norm)))
    throw py::value_error("cMo: the line passes through the optical centre or projects to infinity");
  // vpLine wants two planes through the line: normals n1, n2 ⟂ d.
  const Vec seed = std::fabs(d[0]) < 0.9 ? Vec{1, 0, 0} : Vec{0, 1, 0};
  const Vec n1 = unit(cross(d, seed), "direction"), n2 = unit(cross(d, n1), "direction");
  const double D1 = -(n1[0] * point[0] + n1[1] * point[1] + n1[2] * point[2]);
  const double D2 = -(n2[0] * point[0] + n2[1] * point[1] + n2[2] * point[2]);
  vpLine line;
  line.setWorldCoordinates(n1[0], n1[1], n1[2], D1, n2[0], n2[1], n2[2], D2);
  line.track(cMo);
  vpFeatureLine feature, reference;
  vpFeatureBuilder::create(feature, line);
  reference.setRhoTheta(-n[2] / n_xy, std::atan2(n[1], n[0]));
  alignLineToReference(feature, reference);
  return result({feature.getRho(), feature.getTheta()}, feature.interaction());
}

/// Point: normalised coordinates (x, y) and paper eq. (4).
py::tuple pointFeatures(const Array &cMo_array, const Array &position_array) {
  const vpHomogeneousMatrix cMo = toHomogeneous(cMo_array, "cMo");
  const Vec position = toVec3(position_array, "position");
  if (!(pointInCamera(cMo, position)[2] > 0)) throw py::value_error("cMo: the point is not in front of the camera");
  vpPoint P(position[0], position[1], position[2]);
  P.track(cMo);
  vpFeaturePoint feature;
  vpFeatureBuilder::create(feature, P);
  return result({feature.get_x(), feature.get_y()}, feature.interaction());
}

}  // namespace

void bindFeatures(py::module_ &m) {
  m.def("cylinder_features", &cylinderFeatures, py::arg("cMo"), py::arg("point"), py::arg("axis"), py::arg("radius"));
  m.def("sphere_features", &sphereFeatures, py::arg("cMo"), py::arg("center"), py::arg("radius"));
  m.def("line_features", &lineFeatures, py::arg("cMo"), py::arg("point"), py::arg("direction"));
  m.def("point_features", &pointFeatures, py::arg("cMo"), py::arg("position"));
}

}  // namespace primservo::bindings
