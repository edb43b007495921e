#include "DesiredFeatures.h"

#include <cmath>

namespace primservo {

void setDesiredFeatures(const Task &task, FeatureStack &stack) {
  if (task.desired_features) {
    const auto &values = *task.desired_features;
    if (values.size() != stack.size())
      throw ConfigError(task.source, "desired_features",
                        "expected " + std::to_string(stack.size()) + " values (" + [&] {
                          std::string list;
                          for (const auto &n : stack.names()) list += (list.empty() ? "" : ", ") + n;
                          return list;
                        }() + "), got " + std::to_string(values.size()));
    if (!task.desired_depth)
      throw ConfigError(task.source, "desired_depth", "missing key (needed with desired_features for L at s_d)");
    // Angles in the task file are degrees: θ of lines too.
    std::vector<double> radians = values;
    const auto names = stack.names();
    for (size_t i = 0; i < names.size(); ++i) {
      const auto colon = names[i].find(':');
      if (names[i].compare(colon == std::string::npos ? 0 : colon + 1, 5, "theta") == 0) radians[i] *= M_PI / 180.0;
    }
    const auto slices = stack.split(radians);
    for (size_t k = 0; k < stack.blocks.size(); ++k) {
      try {
        stack.blocks[k]->setDesiredFromImage(slices[k], *task.desired_depth);
      } catch (const std::exception &error) {
        throw ConfigError(task.source, "desired_features", error.what());
      }
    }
    return;
  }
  for (size_t k = 0; k < stack.blocks.size(); ++k) {
    try {
      stack.blocks[k]->setDesiredFromPose(*task.cdMo);
      // desired_depth with pose.desired: the same s_d, with that depth in L at s_d (a depth error).
      if (task.desired_depth) stack.blocks[k]->setDesiredFromImage(stack.blocks[k]->desired(), *task.desired_depth);
    } catch (const std::exception &error) {  // vpException too: a degenerate view of the primitive
      throw ConfigError(task.source, "scene[" + std::to_string(k) + "]", error.what());
    }
  }
}

}  // namespace primservo
