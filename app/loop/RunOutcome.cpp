#include "RunOutcome.h"

#include <cmath>
#include <filesystem>
#include <iostream>

#include "Cli.h"
#include "DesiredFeatures.h"
#include "RunLog.h"

namespace primservo {

void RunOutcome::tracked(int iteration, double err_norm, double convergence_threshold) {
  if (!convergence_iteration && err_norm < convergence_threshold) convergence_iteration = iteration;
  final_err = err_norm;
  iterations_done = iteration + 1;
}

void RunOutcome::record(int iteration, const std::vector<double> &s, const std::vector<double> &s_d,
                        const vpColVector &v, const vpHomogeneousMatrix *cMo) {
  std::vector<double> error(s.size());
  for (size_t i = 0; i < s.size(); ++i) error[i] = s[i] - s_d.at(i);
  history.iteration.push_back(iteration);
  history.error.push_back(error);
  history.velocity.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  if (cMo) history.cMo.push_back(*cMo);
}

nlohmann::json commonSummary(const Task &task, const ServoSession &session, const RunOutcome &outcome,
                             const std::string &mode, const std::string &task_path, const std::string &failure) {
  auto optional = [](const std::optional<int> &x) { return x ? nlohmann::json(*x) : nlohmann::json(); };
  nlohmann::json secondary = nlohmann::json::array();
  for (const auto &s : task.secondary)
    secondary.push_back({{"axis", cameraAxisName(s.axis)}, {"velocity", s.velocity},
                         {"unit", cameraAxisName(s.axis)[0] == 'v' ? "m/s" : "rad/s"}, {"from", s.from}, {"to", s.to}});
  // Units: SI here (θ in radians, names or `*_units` say so); `for_task_file`
  // holds s_d as a task file's desired_features takes it (θ in degrees).
  const std::vector<std::string> names = session.featureNames();
  std::vector<std::string> feature_units;
  for (const auto &name : names) feature_units.push_back(featureUnit(name));
  nlohmann::json log_units = nlohmann::json::object();
  for (const auto &[column, unit] : logColumnUnits(feature_units, mode == "simulate")) log_units[column] = unit;
  nlohmann::json for_task_file = {{"desired_features", toTaskFileUnits(names, session.s_d())}};
  if (task.desired_depth) for_task_file["desired_depth"] = *task.desired_depth;
  JudgeInput judge;
  judge.names = session.featureNames();
  judge.s_d = session.s_d();
  judge.threshold = task.control.convergence_threshold;
  judge.segments = task.secondary;
  judge.iterations_done = outcome.iterations_done;
  judge.ended_cleanly = !outcome.stoppedEarly() && failure.empty();
  if (!task.desired_features) judge.cdMo = task.cdMo;
  judge.kernel = session.linkage().kernel();
  const nlohmann::json criteria = judgeRun(outcome.history, judge);
  nlohmann::json summary = {{"name", task.name},
          {"mode", mode},
          {"task_file", task_path},
          {"iterations", outcome.iterations_done},
          {"feature_names", names},
          {"feature_units", feature_units},
          {"desired_features_rad", session.s_d()},
          {"for_task_file", for_task_file},
          {"log_units", log_units},
          // Converged, convergence_iteration, phases, pose_error: see ConvergenceCriteria.h.
          {"convergence_threshold", task.control.convergence_threshold},
          {"final_err_norm", std::isfinite(outcome.final_err) ? nlohmann::json(outcome.final_err) : nlohmann::json()},
          {"tracking_lost", outcome.lost_at.has_value()},
          {"lost_at", optional(outcome.lost_at)},
          {"reason", failure.empty() ? outcome.reason : failure},
          {"interrupted", !outcome.interrupted_by.empty()},
          {"non_finite_command_at", optional(outcome.command_stopped_at)},
          {"saturated_iterations", outcome.saturated_count},
          {"rank", session.linkage().rank},
          {"linkage", session.linkage().name},
          {"linkage_paper", session.linkage().paper_name.empty() ? nlohmann::json() : nlohmann::json(session.linkage().paper_name)},
          {"control", {{"lambda", task.control.adaptive_lambda
                                      ? nlohmann::json{{"zero", (*task.control.adaptive_lambda)[0]},
                                                       {"infinity", (*task.control.adaptive_lambda)[1]},
                                                       {"slope", (*task.control.adaptive_lambda)[2]}}
                                      : nlohmann::json(task.control.lambda)},
                       // run: the sequence sets the loop's length, not control.iterations
                       {"dt", task.control.dt},
                       {"iterations", mode == "simulate" ? nlohmann::json(task.control.iterations)
                                                         : nlohmann::json(outcome.iterations_done)},
                       {"target_motion_estimation", task.control.target_motion.has_value()},
                       {"max_velocity_m_s", task.control.max_velocity.translation},
                       {"max_velocity_rad_s", task.control.max_velocity.rotation}}},
          {"secondary", secondary}};
  summary.update(criteria);
  return summary;
}

int finishRun(const RunOutcome &outcome, const std::string &out_dir, bool quiet, const std::string &loss_detail) {
  if (!quiet) {
    std::cerr << "log: " << (std::filesystem::path(out_dir) / "log.csv").string() << "\n"
              << "summary: " << (std::filesystem::path(out_dir) / "summary.json").string() << "\n";
  }
  if (!outcome.interrupted_by.empty()) {
    std::cerr << "primservo: " << outcome.reason << " after iteration " << outcome.iterations_done - 1
              << ": zero velocity sent, summary written\n";
    return outcome.interrupt_status;
  }
  if (outcome.command_stopped_at) {
    std::cerr << "primservo: " << outcome.reason << "\n";
    return kExitTrackingLost;
  }
  if (outcome.lost_at) {
    std::cerr << "primservo: tracking lost at iteration " << *outcome.lost_at << loss_detail << ": " << outcome.reason
              << "\n";
    return kExitTrackingLost;
  }
  return kExitOk;
}

}  // namespace primservo
