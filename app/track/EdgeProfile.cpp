#include "EdgeProfile.h"

#include <algorithm>
#include <cmath>

namespace primservo {
namespace {

// Levels on each side of an edge are fitted on kLevelSpan + 1 samples from
// kLevelNear pixels away, or from just outside a blurred edge's ramp (motion
// blur spreads a moving edge over its path during the exposure), which is
// looked for up to kMaxLevelNear pixels away.
constexpr int kLevelNear = 2, kLevelSpan = 2, kMaxLevelNear = 9;
// A sample belongs to the ramp while its central difference keeps the peak's
// sign and this fraction of its size.
constexpr double kRampFraction = 0.3;

}  // namespace

int profileHalfLength(int reach) { return reach + kMaxLevelNear + kLevelSpan + 1; }
int profileCoreLength(int reach) { return reach + kLevelNear + kLevelSpan + 1; }

std::optional<double> edgeInProfile(double *samples, int reach, bool blurred_levels,
                                    const std::function<bool()> &read_wide) {
  const int M = profileHalfLength(reach), core = profileCoreLength(reach);
  auto gradient = [&](int k) { return 0.5 * (samples[k + 1] - samples[k - 1]); };
  // The strongest central difference within ±reach: the edge's pixel.
  int peak = -1;
  double peak_g = 0;
  for (int k = M - reach; k <= M + reach; ++k) {
    const double g = gradient(k);
    if (std::fabs(g) > std::fabs(peak_g)) peak_g = g, peak = k;
  }
  if (peak <= M - reach || peak >= M + reach || std::fabs(peak_g) < 2.0) return std::nullopt;  // at the border, or no edge

  // The ramp: the samples about the peak whose gradient keeps its sign and a
  // good part of its size. A sharp edge's is two or three samples; a blurred
  // edge's is wider, and so is a sharp limb's whose inside is shaded (the
  // shading's slope continues the step).
  auto onRamp = [&](int k) { return gradient(k) * (peak_g > 0 ? 1 : -1) >= kRampFraction * std::fabs(peak_g); };
  int lo = peak, hi = peak;
  auto extend = [&](int limit) {
    lo = hi = peak;
    while (peak - lo < limit && onRamp(lo - 1)) --lo;
    while (hi - peak < limit && onRamp(hi + 1)) ++hi;
  };
  extend(core - (peak > M ? peak - M : M - peak) - 2);  // within the core samples
  // Near the border (replicated samples) a wide ramp may be the border's: the sharp edge's levels.
  bool wide = hi - lo > 2 && blurred_levels;
  if (wide) {
    wide = read_wide();  // the wide profile may leave the image: then the sharp edge's levels
    if (wide) extend(kMaxLevelNear - 1);
  }

  // The intensity on each side is a line (shading, gradients), fitted on
  // kLevelSpan + 1 samples: the edge is where the profile crosses their mean
  // (unlike the gradient peak, not pulled towards the shaded side), nearest
  // the peak between the two fits.
  struct Level {
    double intercept = 0, slope = 0;
    double at(double t) const { return intercept + slope * t; }
  };
  auto fitLevel = [&](int from, int to) {
    double st = 0, sy = 0, stt = 0, sty = 0, count = 0;
    for (int k = from; k <= to; ++k) st += k, sy += samples[k], stt += double(k) * k, sty += k * samples[k], ++count;
    const double slope = (count * sty - st * sy) / (count * stt - st * st);
    return Level{(sy - slope * st) / count, slope};
  };
  Level left, right;
  // Levels fitted up to left_end and from right_start; returns the crossing.
  auto crossing = [&](int left_end, int right_start) -> std::optional<double> {
    left = fitLevel(left_end - kLevelSpan, left_end);
    right = fitLevel(right_start, right_start + kLevelSpan);
    double edge = peak;
    for (int iteration = 0; iteration < 2; ++iteration) {
      const double mid = 0.5 * (left.at(edge) + right.at(edge));
      bool found = false;
      double best = 0;
      for (int k = left_end + 1; k < right_start - 1; ++k) {
        const double a = samples[k] - mid, b = samples[k + 1] - mid;
        if ((a <= 0 && b > 0) || (a >= 0 && b < 0)) {
          const double c = k + a / (a - b);
          if (!found || std::fabs(c - peak) < std::fabs(best - peak)) best = c;
          found = true;
        }
      }
      if (!found) return std::nullopt;
      edge = best;
    }
    return edge;
  };
  std::optional<double> edge;
  int left_end = peak - kLevelNear, right_start = peak + kLevelNear;  // where the level fits end and start
  bool by_area = false;  // a blurred edge: placed by the area under the profile
  if (wide) {
    // Levels beyond the whole ramp first. No crossing between them: no edge
    // (the sharp edge's levels would lie on the ramp).
    const auto first = crossing(lo - 1, hi + 1);
    if (!first) return std::nullopt;
    // Blur spreads an edge evenly about it: a ramp longer on one side is the
    // shading of a limb's inside, whose curve far from the limb must stay out
    // of the fit. Levels beyond the ramp's shorter half about the first
    // crossing, then the area.
    const double half = std::min(*first - lo, hi - *first);
    if (half >= kLevelNear) {
      left_end = static_cast<int>(std::floor(*first - half)) - 2;
      right_start = static_cast<int>(std::ceil(*first + half)) + 2;
      edge = crossing(left_end, right_start);
      by_area = edge.has_value();
    }
  }
  if (!edge) edge = crossing(left_end = peak - kLevelNear, right_start = peak + kLevelNear);  // sharp: as ever
  if (!edge) return std::nullopt;
  if (by_area) {
    // Where a sloped side meets a blurred step the blur lifts the profile on
    // that side and the mid-level crossing moves off the edge (~ slope × blur
    // / 8 over the step's gradient). A blur (motion or lens, any symmetric
    // kernel) keeps the area under the profile, so the edge e is where the
    // unblurred two-level profile has the samples' area over the window
    // (a, b) of the ramp and both level fits: ∫_a^e left + ∫_e^b right = Σ
    // samples (the fits' residuals sum to zero on their samples: they add
    // nothing). Newton from the crossing. Left over: the area the blur
    // carries across a sloped end of the window, Δslope × σ²/2.
    const int from = left_end - kLevelSpan, to = right_start + kLevelSpan;
    const double a = from - 0.5, b = to + 0.5;
    double area = 0;  // of the samples, one pixel each
    for (int k = from; k <= to; ++k) area += samples[k];
    auto integral = [](const Level &l, double x0, double x1) {
      return l.intercept * (x1 - x0) + 0.5 * l.slope * (x1 * x1 - x0 * x0);
    };
    double e = *edge;
    for (int iteration = 0; iteration < 4; ++iteration) {
      const double residual = integral(left, a, e) + integral(right, e, b) - area;
      const double step = left.at(e) - right.at(e);  // d(residual)/de
      if (!(std::fabs(step) > 1.0)) break;           // no step between the levels: keep the crossing
      e -= residual / step;
    }
    if (e > from + kLevelSpan && e < to - kLevelSpan) edge = e;
  }
  return *edge - M;
}

}  // namespace primservo
