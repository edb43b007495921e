#pragma once
// s_d of a task: from the geometry at pose.desired, or given in the image.

#include "FeatureBlocks.h"
#include "Task.h"

namespace primservo {

/// Sets every block's s_d. Throws ConfigError (naming desired_features or
/// pose.desired) when the task does not say enough to do so.
void setDesiredFeatures(const Task &task, FeatureStack &stack);

}  // namespace primservo
