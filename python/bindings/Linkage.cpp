// Virtual linkage (paper eq. 8, 17, 23): rank and Ker L of a matrix, or of a task at s_d.

#include <pybind11/stl.h>

#include "Bindings.h"
#include "LinkageCommand.h"
#include "Task.h"
#include "visp_ext/Linkage.h"

namespace primservo::bindings {
namespace {

py::dict linkageDict(const LinkageAnalysis &analysis) {
  std::vector<std::string> motions;
  for (const auto &m : analysis.free_motions) motions.push_back(m.description);
  py::dict d;
  d["rank"] = analysis.rank;
  d["kernel"] = analysis.free_motions.empty() ? py::array_t<double>(std::vector<py::ssize_t>{6, 0})
                                              : toNumpy(analysis.kernel());
  d["name"] = analysis.name;
  d["free_motions"] = motions;
  return d;
}

py::dict analyse(const Array &L_array) {
  const vpMatrix L = toMatrix(L_array, "L", -1, 6);
  return linkageDict(analyseLinkage(L));
}

py::dict ofTask(const Task &task) {
  const TaskLinkage linkage = computeTaskLinkage(task);
  py::dict d = linkageDict(linkage.analysis);
  d["feature_names"] = linkage.feature_names;
  d["desired_features"] = toNumpy(linkage.desired_features);
  d["L"] = toNumpy(linkage.L);
  return d;
}

}  // namespace

void bindLinkage(py::module_ &m) {
  m.def("analyse_linkage", &analyse, py::arg("L"));
  m.def("task_linkage", &ofTask, py::arg("task"));
}

}  // namespace primservo::bindings
