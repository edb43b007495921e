#include "EdgeTemplate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace primservo {
namespace {

constexpr int kCentre = EdgeTemplate::kHalfWidth * EdgeTemplate::kPerPixel;

/// `samples` at fractional index k, linear between samples, clamped to them.
double interpolate(const std::vector<double> &samples, double k) {
  k = std::clamp(k, 0.0, static_cast<double>(samples.size() - 1));
  const size_t i = std::min(static_cast<size_t>(k), samples.size() - 2);
  const double f = k - i;
  return (1 - f) * samples[i] + f * samples[i + 1];
}

}  // namespace

EdgeTemplate::EdgeTemplate(const std::vector<double> &profile) {
  // The running integral (trapezoids, grey × px) gives every box blur: the
  // mean over [t − L/2, t + L/2] is the integral's difference over L.
  std::vector<double> integral(profile.size(), 0.0);
  for (size_t k = 1; k < profile.size(); ++k)
    integral[k] = integral[k - 1] + 0.5 * (profile[k] + profile[k - 1]) / kPerPixel;
  const size_t blurs = static_cast<size_t>(std::lround(kMaxBlurPx / kBlurStepPx)) + 1;
  blurred_.assign(blurs, profile);
  for (size_t b = 1; b < blurs; ++b) {
    const double length = b * kBlurStepPx, half = length / 2 * kPerPixel;
    for (size_t k = 0; k < profile.size(); ++k)
      blurred_[b][k] = (interpolate(integral, k + half) - interpolate(integral, k - half)) / length;
  }
}

double EdgeTemplate::blurred(size_t blur_index, double t) const {
  return interpolate(blurred_[blur_index], t * kPerPixel + kCentre);
}

std::optional<EdgeTemplate::Match> EdgeTemplate::match(const double *profile, int half, double reach,
                                                       double max_blur) const {
  return match(profile, -half, half, reach, max_blur);
}

std::optional<EdgeTemplate::Match> EdgeTemplate::match(const double *profile, int first_t, int last_t, double reach,
                                                       double max_blur) const {
  const int n = last_t - first_t + 1;
  if (n < 3) return std::nullopt;
  // The blurs tried: indices 0 … blurs − 1 (the caller's bound below the table's).
  const long table_blurs = static_cast<long>(blurred_.size());
  const long blurs = std::clamp(static_cast<long>(std::floor(max_blur / kBlurStepPx + 1e-9)) + 1, 1L, table_blurs);
  double mean_p = 0;
  for (int k = 0; k < n; ++k) mean_p += profile[k];
  mean_p /= n;
  double var_p = 0;
  for (int k = 0; k < n; ++k) var_p += (profile[k] - mean_p) * (profile[k] - mean_p);
  // The residual of the best gain and level for one shift and blur (a linear
  // least-squares fit in closed form); +inf for a negative gain.
  double model[256], gain = 0;
  if (n > 256) return std::nullopt;
  auto residual = [&](size_t blur, double offset) {
    double mean_m = 0;
    const double shifted = offset * kPerPixel;
    const long whole = std::lround(shifted);
    const std::vector<double> &table = blurred_[blur];
    const long first = kCentre + first_t * kPerPixel - whole, last = first + (n - 1) * kPerPixel;
    if (std::fabs(shifted - whole) < 1e-9 && first >= 0 && last < static_cast<long>(table.size())) {
      // On the template's own samples (the coarse stages): no interpolation.
      for (int k = 0; k < n; ++k) mean_m += model[k] = table[first + k * kPerPixel];
    } else {
      for (int k = 0; k < n; ++k) mean_m += model[k] = blurred(blur, (first_t + k) - offset);
    }
    mean_m /= n;
    double cov = 0, var_m = 0;
    for (int k = 0; k < n; ++k) {
      const double dm = model[k] - mean_m;
      cov += dm * (profile[k] - mean_p), var_m += dm * dm;
    }
    if (!(var_m > 0) || cov <= 0) return std::numeric_limits<double>::infinity();
    gain = cov / var_m;
    return var_p - cov * cov / var_m;
  };
  struct Best {
    size_t blur = 0;
    double offset = 0, sse = std::numeric_limits<double>::infinity(), gain = 0;
  } best;
  auto search = [&](long b_lo, long b_hi, long b_step, double o_lo, double o_hi, double o_step) {
    b_lo = std::max(b_lo, 0L), b_hi = std::min(b_hi, blurs - 1);
    for (long blur = b_lo; blur <= b_hi; blur += b_step)
      for (double offset = std::max(-reach, o_lo); offset <= std::min(reach, o_hi) + 1e-9; offset += o_step) {
        const double sse = residual(static_cast<size_t>(blur), offset);
        if (sse < best.sse) best = {static_cast<size_t>(blur), offset, sse, gain};
      }
  };
  // Coarse to fine: blurs 1 px and offsets 0.5 px apart, then 0.5 px and
  // 0.25 px about the best, then offsets 0.05 px apart. The residual is smooth
  // over a pixel or more (an edge is that wide): no minimum falls between.
  const long per_px = static_cast<long>(std::lround(1.0 / kBlurStepPx));
  search(0, blurs - 1, per_px, -reach, reach, 0.5);
  if (blurs > 1 && (blurs - 1) % per_px != 0) search(blurs - 1, blurs - 1, 1, -reach, reach, 0.5);  // the bound itself
  if (!std::isfinite(best.sse)) return std::nullopt;
  Best coarse = best;
  search(static_cast<long>(coarse.blur) - per_px, static_cast<long>(coarse.blur) + per_px, 1, coarse.offset - 0.5,
         coarse.offset + 0.5, 0.25);
  coarse = best;
  search(static_cast<long>(coarse.blur) - 1, static_cast<long>(coarse.blur) + 1, 1, coarse.offset - 0.25,
         coarse.offset + 0.25, 0.05);
  // At a bound of the search (the table's widest blur; the caller's bound is physical: kept).
  if (std::fabs(best.offset) > reach - 0.1 || static_cast<long>(best.blur) + 1 >= table_blurs) return std::nullopt;
  return Match{best.offset, best.blur * kBlurStepPx, std::sqrt(best.sse / n), best.gain,
               var_p > 0 ? std::sqrt(best.sse / var_p) : 0.0};
}

}  // namespace primservo
