#include "ConvergenceCriteria.h"

#include <algorithm>
#include <cmath>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>

namespace primservo {
namespace {

std::string baseName(const std::string &name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

bool startsWith(const std::string &s, const char *prefix) { return s.rfind(prefix, 0) == 0; }

nlohmann::json optionalInt(const std::optional<int> &x) { return x ? nlohmann::json(*x) : nlohmann::json(); }

nlohmann::json poseJson(const PoseError &e) {
  return {{"translation_mm", e.translation_mm}, {"rotation_deg", e.rotation_deg},  // for people; SI beside them
          {"translation_m", e.translation_mm / 1000.0}, {"rotation_rad", e.rotation_deg * M_PI / 180.0}};
}

/// Largest |e_i| / (factor × threshold_i) over the features of one iteration.
double errorRatio(const std::vector<double> &error, const std::vector<double> &thresholds, double factor) {
  double worst = 0;
  for (size_t i = 0; i < error.size() && i < thresholds.size(); ++i)
    worst = std::max(worst, std::fabs(error[i]) / (factor * thresholds[i]));
  return worst;
}

double norm(const std::vector<double> &e) {
  double sum = 0;
  for (double x : e) sum += x * x;
  return std::sqrt(sum);
}

}  // namespace

std::vector<double> featureThresholds(const std::vector<std::string> &names, const std::vector<double> &s_d,
                                      double threshold) {
  std::vector<double> out(names.size(), threshold);
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string name = baseName(names[i]);
    if (name == "mu" || name == "n20" || name == "n02") {
      out[i] = kMomentRelativeTolerance * std::fabs(s_d.at(i));
    } else if (name == "n11" && i >= 1 && i + 1 < names.size()) {
      out[i] = kMomentRelativeTolerance * std::sqrt(std::fabs(s_d[i - 1] * s_d[i + 1]));
    }
  }
  return out;
}

std::vector<double> featureError(const std::vector<std::string> &names, const std::vector<double> &raw_error) {
  std::vector<double> e = raw_error;
  for (size_t i = 0; i < e.size() && i < names.size(); ++i)
    if (startsWith(baseName(names[i]), "theta")) e[i] = std::remainder(e[i], 2 * M_PI);
  return e;
}

PoseError poseErrorModuloFreeMotions(const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo,
                                     const vpMatrix &kernel) {
  const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
  vpHomogeneousMatrix residual = cdMc;
  const unsigned m = kernel.getRows() == 6 ? kernel.getCols() : 0;
  if (m > 0) {
    // Rotations weighted by the distance to the object, so that metres and radians compare.
    const double distance = std::max(cdMo.getTranslationVector().frobeniusNorm(), 1e-3);
    vpMatrix WK = kernel;
    for (unsigned r = 3; r < 6; ++r)
      for (unsigned c = 0; c < m; ++c) WK[r][c] *= distance;
    const vpMatrix WK_pinv = WK.pseudoInverse();
    vpColVector a(m, 0.0);
    for (int step = 0; step < 20; ++step) {
      residual = vpExponentialMap::direct(kernel * a).inverse() * cdMc;
      vpColVector r = vpExponentialMap::inverse(residual);
      for (unsigned k = 3; k < 6; ++k) r[k] *= distance;
      const vpColVector delta = WK_pinv * r;
      a += delta;
      if (delta.frobeniusNorm() < 1e-12) break;
    }
    residual = vpExponentialMap::direct(kernel * a).inverse() * cdMc;
  }
  PoseError e;
  e.translation_mm = 1000.0 * residual.getTranslationVector().frobeniusNorm();
  e.rotation_deg = vpMath::deg(vpThetaUVector(residual.getRotationMatrix()).getTheta());
  return e;
}

nlohmann::json judgeRun(const RunHistory &history, const JudgeInput &input) {
  const std::vector<double> thresholds = featureThresholds(input.names, input.s_d, input.threshold);
  int vision_end = input.iterations_done;
  for (const auto &segment : input.segments) vision_end = std::min(vision_end, segment.from);
  const size_t n = history.iteration.size();
  auto lastIndexBefore = [&](int iteration) {  // index of the last history entry with iteration < `iteration`
    long last = -1;
    for (size_t k = 0; k < n && history.iteration[k] < iteration; ++k) last = static_cast<long>(k);
    return last;
  };

  nlohmann::json phases = nlohmann::json::array();
  std::optional<int> convergence_iteration;
  bool all_met = input.ended_cleanly;

  // Vision phase: from the convergence iteration to its end, every feature within its threshold.
  {
    const long last = lastIndexBefore(vision_end);
    const bool complete = last >= 0 && history.iteration[last] == vision_end - 1;
    long first_in = last + 1;
    for (long k = last; k >= 0 && errorRatio(featureError(input.names, history.error[k]), thresholds, 1.0) <= 1.0; --k)
      first_in = k;
    if (first_in <= last) convergence_iteration = history.iteration[first_in];
    const bool met = complete && convergence_iteration.has_value();
    nlohmann::json phase = {{"phase", "vision"},
                            {"from", 0},
                            {"to", vision_end},
                            {"met", met},
                            {"convergence_iteration", optionalInt(convergence_iteration)},
                            {"final_err_norm", last >= 0 ? nlohmann::json(norm(featureError(input.names, history.error[last])))
                                                         : nlohmann::json()},
                            {"pose_error", nullptr}};
    if (last >= 0 && input.cdMo && static_cast<size_t>(last) < history.cMo.size())
      phase["pose_error"] = poseJson(poseErrorModuloFreeMotions(*input.cdMo, history.cMo[last], input.kernel));
    phases.push_back(phase);
    all_met = all_met && met;
  }

  // Each secondary segment reached: errors within kSegmentThresholdFactor × thresholds, speed within 2 %.
  for (size_t j = 0; j < input.segments.size(); ++j) {
    const TrajectorySegment &segment = input.segments[j];
    if (segment.from >= input.iterations_done) continue;
    const int to = std::min(segment.to, input.iterations_done);
    double worst = 0, worst_norm = 0, speed_sum = 0, steady_sum = 0;
    int count = 0, steady_count = 0;
    const int steady_from = segment.from + (to - segment.from) / 2;
    for (size_t k = 0; k < n; ++k) {
      if (history.iteration[k] < segment.from || history.iteration[k] >= to) continue;
      const auto e = featureError(input.names, history.error[k]);
      worst = std::max(worst, errorRatio(e, thresholds, kSegmentThresholdFactor));
      worst_norm = std::max(worst_norm, norm(e));
      speed_sum += history.velocity[k][segment.axis];
      ++count;
      if (history.iteration[k] >= steady_from) steady_sum += norm(e), ++steady_count;
    }
    const double speed_ratio = count > 0 && segment.velocity != 0 ? speed_sum / count / segment.velocity : NAN;
    const bool complete = count == to - segment.from;
    const bool met = complete && worst <= 1.0 && std::fabs(speed_ratio - 1.0) <= kSegmentSpeedTolerance;
    phases.push_back({{"phase", "segment " + std::to_string(j)},
                      {"axis", cameraAxisName(segment.axis)},
                      {"from", segment.from},
                      {"to", to},
                      {"met", met},
                      {"max_error_ratio", worst},
                      {"max_err_norm", worst_norm},
                      {"steady_err_norm", steady_count > 0 ? nlohmann::json(steady_sum / steady_count) : nlohmann::json()},
                      {"speed_ratio", std::isfinite(speed_ratio) ? nlohmann::json(speed_ratio) : nlohmann::json()}});
    all_met = all_met && met;
  }

  nlohmann::json named_thresholds = nlohmann::json::object();
  for (size_t i = 0; i < input.names.size(); ++i) named_thresholds[input.names[i]] = thresholds[i];
  nlohmann::json pose = nullptr;
  if (n > 0 && input.cdMo && history.cMo.size() == n)
    pose = poseJson(poseErrorModuloFreeMotions(*input.cdMo, history.cMo.back(), input.kernel));
  return {{"converged", all_met},
          {"convergence_iteration", optionalInt(convergence_iteration)},
          {"feature_thresholds", named_thresholds},
          {"phases", phases},
          {"pose_error", pose}};
}

}  // namespace primservo
