#include "MotionFilter.h"

#include <cmath>
#include <stdexcept>

namespace primservo {

MotionFilter::MotionFilter(std::vector<MotionNoise> noise, double dt) : noise_(std::move(noise)), dt_(dt) {
  if (noise_.empty()) throw std::invalid_argument("a motion filter needs at least one parameter");
}

void MotionFilter::update(const std::vector<double> &z) {
  const unsigned n = static_cast<unsigned>(noise_.size());
  if (z.size() != n)
    throw std::invalid_argument("motion filter: expected " + std::to_string(n) + " parameters, got " +
                                std::to_string(z.size()));
  vpColVector measured(n);
  for (unsigned i = 0; i < n; ++i) measured[i] = z[i];
  if (!started_) {
    // ViSP takes variances. Its own start (rate from the first two frames)
    // would count the camera's known motion twice: start here with the value
    // measured and an unknown rate of the given spread instead.
    vpColVector sigma_state(2 * n, 0.0), sigma_measure(n);
    for (unsigned i = 0; i < n; ++i) {
      sigma_state[2 * i] = noise_[i].acceleration * noise_[i].acceleration;
      sigma_measure[i] = noise_[i].measurement * noise_[i].measurement;
    }
    kalman_.initStateConstVel_MeasurePos(n, sigma_state, sigma_measure, dt_);
    for (unsigned i = 0; i < n; ++i) {
      kalman_.Xest[2 * i] = measured[i];
      kalman_.Xest[2 * i + 1] = 0.0;
      kalman_.Pest[2 * i][2 * i] = sigma_measure[i];
      kalman_.Pest[2 * i][2 * i + 1] = kalman_.Pest[2 * i + 1][2 * i] = 0.0;
      kalman_.Pest[2 * i + 1][2 * i + 1] = noise_[i].initial_rate * noise_[i].initial_rate;
    }
    kalman_.prediction();
    started_ = true;
    return;
  }
  kalman_.filtering(measured);
  kalman_.prediction();
}

void MotionFilter::coast() {
  if (!started_) return;
  kalman_.Xest = kalman_.Xpre;
  kalman_.Pest = kalman_.Ppre;
  kalman_.prediction();
}

void MotionFilter::addKnownChange(const std::vector<double> &change) {
  if (!started_) return;
  for (size_t i = 0; i < noise_.size() && i < change.size(); ++i)
    if (std::isfinite(change[i])) kalman_.Xpre[2 * static_cast<unsigned>(i)] += change[i];
}

std::vector<double> MotionFilter::predicted() const {
  std::vector<double> p(noise_.size());
  for (size_t i = 0; i < p.size(); ++i) p[i] = kalman_.Xpre[2 * static_cast<unsigned>(i)];
  return p;
}

std::vector<double> MotionFilter::predictionSigma() const {
  std::vector<double> s(noise_.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned k = 2 * static_cast<unsigned>(i);
    s[i] = std::sqrt(kalman_.Ppre[k][k] + noise_[i].measurement * noise_[i].measurement);
  }
  return s;
}

}  // namespace primservo
