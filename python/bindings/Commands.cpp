// The loops, in process: the loop library's simulateTask / runOnImages
// (app/loop/Runs.h) that the command line calls too, with no messages (the
// base RunMessages says nothing), with the GIL released while they run.

#include <optional>
#include <stdexcept>

#include <pybind11/stl.h>

#include "Bindings.h"
#include "Runs.h"
#include "StopRequest.h"
#include "Task.h"

namespace primservo::bindings {
namespace {

/// The command line maps std::invalid_argument to exit 2 (bad input): here it is a ConfigError.
/// An interrupted run (130 / 143) forgets its signal once reported, so that
/// the next run in this process is not stopped by it.
template <class Fn> int asBadInput(const std::string &source, Fn &&fn) {
  try {
    const int status = fn();
    if (StopRequest::requested()) StopRequest::clear();
    return status;
  } catch (const ConfigError &) {
    throw;
  } catch (const std::invalid_argument &error) {
    throw ConfigError(source, "", error.what());
  }
}

int simulate(const std::string &task_path, const std::string &out_dir, std::optional<int> iterations,
             int save_frames, const std::string &video, bool force, bool geometric) {
  SimulateOptions options;
  options.task_path = task_path;
  options.out_dir = out_dir;
  options.iterations = iterations;
  options.save_frames = save_frames;
  options.video = video;
  options.force = force;
  options.geometric = geometric;
  options.quiet = true;
  return asBadInput(task_path, [&] {
    RunMessages quiet;
    return finishRun(simulateTask(options, quiet), options.out_dir, true);
  });
}

int run(const std::string &task_path, const std::string &images, const std::string &out_dir, int first, int last,
        int step, int save_frames, const std::string &video, bool skip_missing, bool force) {
  RunOptions options;
  options.task_path = task_path;
  options.images = images;
  options.out_dir = out_dir;
  options.first = first;
  options.last = last;
  options.step = step;
  options.save_frames = save_frames;
  options.video = video;
  options.skip_missing = skip_missing;
  options.force = force;
  options.quiet = true;
  return asBadInput(task_path, [&] {
    RunMessages quiet;
    return finishRun(runOnImages(options, quiet), options.out_dir, true, kRecordedLossDetail);
  });
}

}  // namespace

void bindCommands(py::module_ &m) {
  m.def("simulate", &simulate, py::arg("task_path"), py::arg("out_dir"), py::arg("iterations") = py::none(),
        py::arg("save_frames") = 0, py::arg("video") = "", py::arg("force") = false, py::arg("geometric") = false,
        py::call_guard<py::gil_scoped_release>(),
        "primservo simulate, in process; returns the exit status (0 done, 3 stopped, 130/143 interrupted)");
  m.def("run", &run, py::arg("task_path"), py::arg("images"), py::arg("out_dir"), py::arg("first") = -1,
        py::arg("last") = -1, py::arg("step") = 1, py::arg("save_frames") = 0, py::arg("video") = "",
        py::arg("skip_missing") = false, py::arg("force") = false, py::call_guard<py::gil_scoped_release>(),
        "primservo run, in process; returns the exit status (0 done, 3 stopped, 130/143 interrupted)");
  m.attr("HAS_GEOMETRIC_SIMULATE") = true;
}

}  // namespace primservo::bindings
