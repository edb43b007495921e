#pragma once
// `primservo linkage`: rank, kernel basis and virtual-linkage name of a task
// at its desired features (paper eq. 8, 17, 23).

#include <ostream>
#include <string>

#include "Task.h"
#include "visp_ext/Linkage.h"

namespace primservo {

struct TaskLinkage {
  std::vector<std::string> feature_names;
  std::vector<double> desired_features;
  vpMatrix L;  ///< interaction matrix at s_d
  LinkageAnalysis analysis;
};

/// analyseLinkage() of L at s_d, its errors (a non-finite L) naming the task
/// file and the key that gave s_d (desired_features, else pose.desired).
LinkageAnalysis analyseTaskLinkage(const Task &task, const vpMatrix &L_sd);

/// Builds s_d of the task (from pose.desired or desired_features) and analyses L at s_d.
TaskLinkage computeTaskLinkage(const Task &task);

void printLinkage(const Task &task, const TaskLinkage &linkage, std::ostream &out);
void printLinkageJson(const TaskLinkage &linkage, std::ostream &out);

}  // namespace primservo
