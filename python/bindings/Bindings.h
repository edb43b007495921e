#pragma once
// Shared pieces of the primservo._core bindings: one bind*() per file, and the
// numpy <-> ViSP conversions with size checks that name the argument.

#include <array>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

namespace primservo::bindings {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

void bindErrors(py::module_ &m);
void bindFeatures(py::module_ &m);
void bindLinkage(py::module_ &m);
void bindTask(py::module_ &m);
void bindTaskFunction(py::module_ &m);
void bindCommands(py::module_ &m);

/// A 4×4 homogeneous matrix (cMo). Throws ValueError "NAME: expected ..., got ..." otherwise.
vpHomogeneousMatrix toHomogeneous(const Array &a, const char *name);
/// A 3-vector.
std::array<double, 3> toVec3(const Array &a, const char *name);
/// A vector of any length (1-D), or of exactly `size` entries when size >= 0.
vpColVector toColVector(const Array &a, const char *name, long size = -1);
/// A 2-D matrix with `cols` columns when cols >= 0 (rows when rows >= 0).
vpMatrix toMatrix(const Array &a, const char *name, long rows = -1, long cols = -1);

py::array_t<double> toNumpy(const vpColVector &v);
py::array_t<double> toNumpy(const std::vector<double> &v);
py::array_t<double> toNumpy(const vpMatrix &M);

}  // namespace primservo::bindings
