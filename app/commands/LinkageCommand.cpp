#include "LinkageCommand.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "DesiredFeatures.h"
#include "FeatureBlocks.h"

namespace primservo {

LinkageAnalysis analyseTaskLinkage(const Task &task, const vpMatrix &L_sd) {
  try {
    return analyseLinkage(L_sd);
  } catch (const std::invalid_argument &error) {
    throw ConfigError(task.source, task.desired_features ? "desired_features" : "pose.desired", error.what());
  }
}

TaskLinkage computeTaskLinkage(const Task &task) {
  FeatureStack stack = makeFeatureStack(task.scene);
  setDesiredFeatures(task, stack);
  TaskFunction function;
  stack.addTo(function);
  TaskLinkage result;
  result.feature_names = stack.names();
  result.desired_features = stack.desired();
  result.L = function.desiredInteractionMatrix();
  result.analysis = analyseTaskLinkage(task, result.L);
  return result;
}

void printLinkage(const Task &task, const TaskLinkage &linkage, std::ostream &out) {
  const auto &a = linkage.analysis;
  out << "task " << task.name << " (" << task.source << ")\n";
  // What a person reads is in the task file's units: θ in degrees, as desired_features takes it.
  const std::vector<double> shown = toTaskFileUnits(linkage.feature_names, linkage.desired_features);
  out << "features at s_d:";
  for (size_t i = 0; i < linkage.feature_names.size(); ++i) {
    const double value = std::fabs(shown[i]) < 5e-13 ? 0.0 : shown[i];  // no "-0"
    char text[64];
    std::snprintf(text, sizeof text, " %s=%.6g%s", linkage.feature_names[i].c_str(), value,
                  isAngleFeature(linkage.feature_names[i]) ? "°" : "");
    out << text;
  }
  out << "\n  (θ in degrees; ρ, x, y, xc, yc normalised image coordinates, μ, n_ij their squares: as a task file's "
         "desired_features takes them)";
  out << "\nrank of L at s_d: " << a.rank << " (" << linkage.L.getRows() << " features, 6 d.o.f.)\n";
  out << "virtual linkage: " << a.name << " (";
  if (!a.paper_name.empty()) out << "the paper's " << a.paper_name << "; ";
  out << a.free_motions.size() << " free motion" << (a.free_motions.size() == 1 ? "" : "s") << ")\n";
  if (a.free_motions.empty()) return;
  out << "Ker L at s_d, one column per free motion (camera frame):\n     ";
  for (size_t j = 0; j < a.free_motions.size(); ++j) {
    char text[16];
    std::snprintf(text, sizeof text, "%9s", ("T" + std::to_string(j + 1)).c_str());
    out << text;
  }
  out << "\n";
  const char *rows[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (int i = 0; i < 6; ++i) {
    out << "  " << rows[i] << " ";
    for (const auto &m : a.free_motions) {
      char text[16];
      std::snprintf(text, sizeof text, "%9.4f", std::fabs(m.twist[i]) < 5e-13 ? 0.0 : m.twist[i]);
      out << text;
    }
    out << "\n";
  }
  for (size_t j = 0; j < a.free_motions.size(); ++j)
    out << "  T" << j + 1 << ": " << a.free_motions[j].description << "\n";
}

void printLinkageJson(const TaskLinkage &linkage, std::ostream &out) {
  const auto &a = linkage.analysis;
  nlohmann::json kernel = nlohmann::json::array(), motions = nlohmann::json::array();
  std::vector<std::string> units;
  for (const auto &name : linkage.feature_names) units.push_back(featureUnit(name));
  for (const auto &m : a.free_motions) {
    std::vector<double> twist(6);
    for (unsigned i = 0; i < 6; ++i) twist[i] = m.twist[i];
    kernel.push_back(twist);
    motions.push_back(m.description);
  }
  nlohmann::json doc = {{"rank", a.rank},
                        {"kernel", kernel},
                        {"linkage", a.name},
                        {"free_motions", motions},
                        {"feature_names", linkage.feature_names},
                        {"feature_units", units},
                        {"desired_features_rad", linkage.desired_features},
                        {"for_task_file", {{"desired_features", toTaskFileUnits(linkage.feature_names,
                                                                                linkage.desired_features)}}}};
  if (!a.paper_name.empty()) doc["linkage_paper"] = a.paper_name;
  out << doc.dump() << "\n";
}

}  // namespace primservo
