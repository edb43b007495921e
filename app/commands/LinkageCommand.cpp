#include "LinkageCommand.h"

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
  out << "features at s_d:";
  for (size_t i = 0; i < linkage.feature_names.size(); ++i) {
    char text[64];
    std::snprintf(text, sizeof text, " %s=%.6g", linkage.feature_names[i].c_str(), linkage.desired_features[i]);
    out << text;
  }
  out << "\nrank of L at s_d: " << a.rank << " (" << linkage.L.getRows() << " features, 6 d.o.f.)\n";
  out << "virtual linkage: " << a.name << " (" << a.free_motions.size() << " free motion"
      << (a.free_motions.size() == 1 ? "" : "s") << ")\n";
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
                        {"desired_features", linkage.desired_features}};
  out << doc.dump() << "\n";
}

}  // namespace primservo
