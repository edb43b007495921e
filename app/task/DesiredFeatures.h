#pragma once
// s_d of a task: from the geometry at pose.desired, or given in the image;
// and the units of features: SI in files for machines (θ in radians), the
// task file's units where a person reads or types them (θ in degrees).

#include "FeatureBlocks.h"
#include "Task.h"

namespace primservo {

/// Sets every block's s_d. Throws ConfigError (naming desired_features or
/// pose.desired) when the task does not say enough to do so.
void setDesiredFeatures(const Task &task, FeatureStack &stack);

/// Whether a feature ("theta2", "1:theta") is an angle.
bool isAngleFeature(const std::string &name);
/// The unit of a feature's value in log.csv, summary.json and `linkage --json`:
/// "rad" (θ), "normalised" (ρ, x, y, xc, yc: image coordinate over the focal
/// length) or "normalised^2" (the moments μ, n20, n11, n02).
std::string featureUnit(const std::string &name);
/// Features in SI (θ in radians) as a task file's `desired_features` takes them (θ in degrees).
std::vector<double> toTaskFileUnits(const std::vector<std::string> &names, const std::vector<double> &values);

}  // namespace primservo
