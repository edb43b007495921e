// primservo.TaskFunction: the paper's task function (eq. 9–13) with the
// trajectory-tracking cost (eq. 19–21) over features given as numpy arrays,
// for people who write their own loop.

#include <deque>
#include <stdexcept>

#include <pybind11/stl.h>

#include "Bindings.h"
#include "GivenFeature.h"
#include "visp_ext/TaskFunction.h"
#include "visp_ext/TrajectoryTracking.h"

namespace primservo::bindings {
namespace {

InteractionMode modeFromName(const std::string &name) {
  if (name == "desired") return InteractionMode::Desired;
  if (name == "current") return InteractionMode::Current;
  if (name == "mean") return InteractionMode::Mean;
  throw py::value_error("interaction: expected desired, current or mean, got '" + name + "'");
}

std::string modeName(InteractionMode mode) {
  switch (mode) {
    case InteractionMode::Current: return "current";
    case InteractionMode::Mean: return "mean";
    case InteractionMode::Desired: break;
  }
  return "desired";
}

/// A TaskFunction over GivenFeature pairs, with its secondary schedule: what
/// primservo.TaskFunction is.
class GivenFeaturesTask {
 public:
  GivenFeaturesTask(double lambda, const std::string &interaction) : mode_(modeFromName(interaction)) {
    setLambda(lambda);
    function_.setInteractionMode(mode_);
  }

  size_t addFeature(const Array &s_d_array, const Array &L_d_array, const std::vector<size_t> &angles) {
    const vpColVector s_d = toColVector(s_d_array, "s_d");
    if (s_d.size() == 0) throw py::value_error("s_d: expected at least one value");
    const vpMatrix L_d = toMatrix(L_d_array, "L_d", s_d.size(), 6);
    std::vector<bool> angular(s_d.size(), false);
    for (size_t i : angles) {
      if (i >= s_d.size())
        throw py::value_error("angles: index " + std::to_string(i) + " out of range for " +
                              std::to_string(s_d.size()) + " features");
      angular[i] = true;
    }
    const size_t first = size_;
    size_ += s_d.size();
    desired_.emplace_back(s_d.size(), angular);
    current_.emplace_back(s_d.size(), angular);
    desired_.back().set(s_d, L_d);
    current_.back().set(s_d, L_d);
    function_.addFeature(current_.back(), desired_.back());
    weights_set_ = false;
    return first;
  }

  void setLambda(double lambda) {
    if (!(lambda > 0)) throw py::value_error("lambda: expected a positive gain, got " + std::to_string(lambda));
    lambda_ = lambda;
    function_.setLambda(lambda);
  }

  /// λ(‖e‖∞) = (λ0 − λ∞) exp(−λ'0 ‖e‖∞ / (λ0 − λ∞)) + λ∞ (ViSP's vpAdaptiveGain), as control.lambda {zero, infinity, slope}.
  void setAdaptiveGain(double zero, double infinity, double slope) {
    if (!(zero > 0) || !(infinity > 0) || !(slope > 0))
      throw py::value_error("lambda: zero, infinity and slope must be positive");
    if (!(zero > infinity)) throw py::value_error("lambda: zero must be greater than infinity");
    function_.setAdaptiveGain(vpAdaptiveGain(zero, infinity, slope));
  }

  void setW(const Array &W) {
    function_.setW(toMatrix(W, "W", -1, 6));
    weights_set_ = false;
  }

  void setSecondary(const std::vector<py::dict> &segments, double dt) {
    if (!(dt > 0)) throw py::value_error("dt: expected a positive sampling time");
    std::vector<TrajectorySegment> parsed;
    for (size_t k = 0; k < segments.size(); ++k) {
      const py::dict &d = segments[k];
      const std::string where = "secondary[" + std::to_string(k) + "]";
      for (const char *key : {"axis", "velocity", "from", "to"})
        if (!d.contains(key)) throw py::value_error(where + "." + key + ": missing key");
      TrajectorySegment segment;
      segment.axis = cameraAxisIndex(py::cast<std::string>(d["axis"]));
      if (segment.axis < 0) throw py::value_error(where + ".axis: expected vx, vy, vz, wx, wy or wz");
      segment.velocity = py::cast<double>(d["velocity"]);
      segment.from = py::cast<int>(d["from"]);
      segment.to = py::cast<int>(d["to"]);
      if (segment.to <= segment.from) throw py::value_error(where + ".to: must be greater than from");
      parsed.push_back(segment);
    }
    schedule_ = TrajectorySchedule(parsed);
    dt_ = dt;
    weights_set_ = false;
  }

  /// T_c (eq. 12) from the current features s (stacked) and, for interaction
  /// current or mean, their interaction matrix L.
  py::array_t<double> control(const Array &s_array, std::optional<Array> L_array, int iteration,
                              std::optional<Array> de1_dt_array) {
    if (current_.empty()) throw py::value_error("s: no feature added (add_feature first)");
    const vpColVector s = toColVector(s_array, "s", static_cast<long>(size_));
    vpMatrix L;
    if (L_array) L = toMatrix(*L_array, "L", static_cast<long>(size_), 6);
    else if (mode_ != InteractionMode::Desired)
      throw py::value_error("L: interaction '" + modeName(mode_) + "' needs the current interaction matrix");
    unsigned row = 0;
    for (auto &feature : current_) {
      const unsigned n = feature.dimension_s();
      feature.set(vpColVector(s, row, n), L.getRows() ? vpMatrix(L, row, 0, n, 6) : vpMatrix());
      row += n;
    }
    prepare();
    vpColVector de1_dt;
    if (de1_dt_array) de1_dt = toColVector(*de1_dt_array, "de1_dt", static_cast<long>(function_.W().getRows()));
    SecondaryTerms terms;
    if (!schedule_.empty()) terms = schedule_.terms(iteration, dt_);
    const vpColVector v =
        function_.computeControlLaw(schedule_.empty() ? nullptr : &terms, de1_dt_array ? &de1_dt : nullptr);
    if (!schedule_.empty()) schedule_.advance(iteration, v, dt_);
    return toNumpy(v);
  }

  py::array_t<double> desiredInteraction() { return toNumpy(function_.desiredInteractionMatrix()); }
  py::array_t<double> projector() {
    prepare();
    return toNumpy(function_.freeMotionProjector());
  }
  std::vector<double> weights() {
    prepare();
    return schedule_.weights();
  }

  size_t size() const { return size_; }
  double lambda() const { return lambda_; }
  std::string interaction() const { return modeName(mode_); }
  TaskFunction &function() { return function_; }

 private:
  /// W checked (eq. 10) and the schedule's weights β set once per configuration.
  void prepare() {
    if (weights_set_) return;
    function_.validateW();
    if (!schedule_.empty()) {
      try {
        schedule_.setWeights(function_.freeMotionProjector());
      } catch (const ConstrainedAxis &error) {
        throw py::value_error("secondary[" + std::to_string(error.segment) + "].axis: " + error.what());
      }
    }
    weights_set_ = true;
  }

  TaskFunction function_;
  InteractionMode mode_;
  double lambda_ = 0.5;
  std::deque<GivenFeature> current_, desired_;  // deque: stable addresses for the task's pointers
  size_t size_ = 0;                              // stacked features k
  TrajectorySchedule schedule_;
  double dt_ = 0.04;
  bool weights_set_ = false;
};

}  // namespace

void bindTaskFunction(py::module_ &m) {
  py::class_<GivenFeaturesTask>(m, "TaskFunction")
      .def(py::init<double, const std::string &>(), py::arg("lambda_") = 0.5, py::arg("interaction") = "desired")
      .def("add_feature", &GivenFeaturesTask::addFeature, py::arg("s_d"), py::arg("L_d"),
           py::arg("angles") = std::vector<size_t>{})
      .def("set_adaptive_gain", &GivenFeaturesTask::setAdaptiveGain, py::arg("zero"), py::arg("infinity"),
           py::arg("slope"))
      .def("set_W", &GivenFeaturesTask::setW, py::arg("W"))
      .def("set_secondary", &GivenFeaturesTask::setSecondary, py::arg("segments"), py::arg("dt"))
      .def("control", &GivenFeaturesTask::control, py::arg("s"), py::arg("L") = py::none(), py::arg("iteration") = 0,
           py::arg("de1_dt") = py::none())
      .def_property("lambda_", &GivenFeaturesTask::lambda, &GivenFeaturesTask::setLambda)
      .def_property_readonly("interaction", &GivenFeaturesTask::interaction)
      .def_property_readonly("dimension", &GivenFeaturesTask::size)
      .def_property_readonly("desired_interaction_matrix", &GivenFeaturesTask::desiredInteraction)
      .def_property_readonly("free_motion_projector", &GivenFeaturesTask::projector)
      .def_property_readonly("secondary_weights", &GivenFeaturesTask::weights)
      .def_property_readonly("error", [](GivenFeaturesTask &t) { return toNumpy(t.function().error()); })
      .def_property_readonly("e1", [](GivenFeaturesTask &t) { return toNumpy(t.function().e1()); })
      .def_property_readonly("e", [](GivenFeaturesTask &t) { return toNumpy(t.function().e()); })
      .def_property_readonly("L", [](GivenFeaturesTask &t) { return toNumpy(t.function().L()); })
      .def_property_readonly("W", [](GivenFeaturesTask &t) { return toNumpy(t.function().W()); })
      .def_property_readonly("rank", [](GivenFeaturesTask &t) { return t.function().rank(); });
}

}  // namespace primservo::bindings
