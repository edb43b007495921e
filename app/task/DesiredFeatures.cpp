#include "DesiredFeatures.h"

#include <cmath>

namespace primservo {
namespace {

/// The feature's name without the "k:" primitive prefix.
std::string baseName(const std::string &name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

/// Documented ranges of s_d given in the image (README): angles in degrees,
/// coordinates normalised (10 is 84 degrees off the optical axis), moments of
/// an ellipse that the camera can see.
void checkDesiredRanges(const Task &task, const std::vector<std::string> &names, const std::vector<double> &values) {
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string name = baseName(names[i]);
    const double x = values[i];
    auto fail = [&](const std::string &range) {
      throw ConfigError(task.source, "desired_features",
                        names[i] + " = " + std::to_string(x) + " must be " + range);
    };
    if (isAngleFeature(name)) {
      if (!(std::fabs(x) <= 360)) fail("in [-360, 360] (degrees)");
    } else if (name == "mu" || name == "n20" || name == "n02") {
      if (!(x > 0 && x <= 1)) fail("in (0, 1] (a visible ellipse)");
    } else if (name == "n11") {
      if (!(i >= 1 && i + 1 < values.size() && x * x < values[i - 1] * values[i + 1]))
        fail("such that n11^2 < n20 n02 (an ellipse)");
    } else if (!(std::fabs(x) <= 10)) {
      fail("in [-10, 10] (normalised image coordinates)");
    }
  }
}

}  // namespace

bool isAngleFeature(const std::string &name) { return baseName(name).rfind("theta", 0) == 0; }

std::string featureUnit(const std::string &name) {
  const std::string base = baseName(name);
  if (isAngleFeature(base)) return "rad";
  if (base == "mu" || base == "n20" || base == "n11" || base == "n02") return "normalised^2";
  return "normalised";
}

std::vector<double> toTaskFileUnits(const std::vector<std::string> &names, const std::vector<double> &values) {
  std::vector<double> out = values;
  for (size_t i = 0; i < names.size() && i < out.size(); ++i)
    if (isAngleFeature(names[i])) out[i] *= 180.0 / M_PI;
  return out;
}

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
    const auto names = stack.names();
    checkDesiredRanges(task, names, values);
    // Angles in the task file are degrees: θ of lines too.
    std::vector<double> radians = values;
    for (size_t i = 0; i < names.size(); ++i)
      if (isAngleFeature(names[i])) radians[i] *= M_PI / 180.0;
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
