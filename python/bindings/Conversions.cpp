#include <sstream>
#include <stdexcept>

#include "Bindings.h"

namespace primservo::bindings {
namespace {

std::string shapeOf(const Array &a) {
  std::ostringstream out;
  out << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) out << (i ? ", " : "") << a.shape(i);
  out << (a.ndim() == 1 ? ",)" : ")");
  return out.str();
}

[[noreturn]] void badShape(const char *name, const std::string &expected, const Array &a) {
  throw py::value_error(std::string(name) + ": expected " + expected + ", got shape " + shapeOf(a));
}

}  // namespace

vpHomogeneousMatrix toHomogeneous(const Array &a, const char *name) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) badShape(name, "a 4x4 homogeneous matrix", a);
  vpHomogeneousMatrix M;
  auto r = a.unchecked<2>();
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j) M[i][j] = r(i, j);
  if (!M.isAnHomogeneousMatrix(1e-6))
    throw py::value_error(std::string(name) +
                          ": not a homogeneous matrix (rotation block not orthonormal, or last row not [0, 0, 0, 1])");
  return M;
}

std::array<double, 3> toVec3(const Array &a, const char *name) {
  if (a.ndim() != 1 || a.shape(0) != 3) badShape(name, "3 values", a);
  auto r = a.unchecked<1>();
  return {r(0), r(1), r(2)};
}

vpColVector toColVector(const Array &a, const char *name, long size) {
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    badShape(name, size >= 0 ? "a vector of " + std::to_string(size) + " values" : std::string("a vector"), a);
  vpColVector v(static_cast<unsigned>(a.shape(0)));
  auto r = a.unchecked<1>();
  for (unsigned i = 0; i < v.size(); ++i) v[i] = r(i);
  return v;
}

vpMatrix toMatrix(const Array &a, const char *name, long rows, long cols) {
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    const std::string r = rows >= 0 ? std::to_string(rows) : "k", c = cols >= 0 ? std::to_string(cols) : "n";
    badShape(name, "a " + r + "x" + c + " matrix", a);
  }
  vpMatrix M(static_cast<unsigned>(a.shape(0)), static_cast<unsigned>(a.shape(1)));
  auto r = a.unchecked<2>();
  for (unsigned i = 0; i < M.getRows(); ++i)
    for (unsigned j = 0; j < M.getCols(); ++j) M[i][j] = r(i, j);
  return M;
}

py::array_t<double> toNumpy(const vpColVector &v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  auto w = out.mutable_unchecked<1>();
  for (unsigned i = 0; i < v.size(); ++i) w(i) = v[i];
  return out;
}

py::array_t<double> toNumpy(const std::vector<double> &v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  auto w = out.mutable_unchecked<1>();
  for (size_t i = 0; i < v.size(); ++i) w(static_cast<py::ssize_t>(i)) = v[i];
  return out;
}

py::array_t<double> toNumpy(const vpMatrix &M) {
  py::array_t<double> out({static_cast<py::ssize_t>(M.getRows()), static_cast<py::ssize_t>(M.getCols())});
  auto w = out.mutable_unchecked<2>();
  for (unsigned i = 0; i < M.getRows(); ++i)
    for (unsigned j = 0; j < M.getCols(); ++j) w(i, j) = M[i][j];
  return out;
}

}  // namespace primservo::bindings
