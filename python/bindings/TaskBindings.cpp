// Task files: the C++ Task (immutable model) behind primservo.Task, loaded and
// validated by app/Task.cpp, so the messages are the executable's.

#include <pybind11/stl.h>

#include "Bindings.h"
#include "FeatureBlocks.h"
#include "Task.h"

namespace primservo::bindings {

void bindTask(py::module_ &m) {
  py::class_<Task>(m, "TaskModel", "A loaded task file (the C++ model); use primservo.Task")
      .def_readonly("name", &Task::name)
      .def_readonly("source", &Task::source)
      .def_property_readonly("iterations", [](const Task &t) { return t.control.iterations; })
      .def_property_readonly("dt", [](const Task &t) { return t.control.dt; })
      .def_property_readonly("lambda_", [](const Task &t) { return t.control.lambda; })
      .def_property_readonly("primitives", [](const Task &t) {
        std::vector<std::string> names;
        for (const auto &p : t.scene) names.push_back(primitiveTypeName(p));
        return names;
      })
      .def_property_readonly("feature_names", [](const Task &t) { return makeFeatureStack(t.scene).names(); });
  m.def("load_task", &loadTask, py::arg("path"));
  m.def("parse_task", &parseTask, py::arg("yaml_text"), py::arg("source"), py::arg("base_dir"));
}

}  // namespace primservo::bindings
