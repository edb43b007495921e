#pragma once
// An edge's appearance across it, learnt on a sharp frame, to place the same
// edge in a motion-blurred one. Motion blur spreads an edge over its path
// during the exposure: the profile across it is the sharp profile averaged
// over a window of the blur's length along the edge's normal (a box). Where
// one side is shaded (a cylinder's limb: the inside brightens steeply from
// the limb) the blurred ramp and the shading merge, and no local rule
// (gradient peak, mid-level crossing, area) finds the limb within a pixel:
// on the hand-held cylinder a 13-grey step under 6 px of blur came out
// 1-1.5 px inside. Fitting the sharp profile, shifted and box-blurred, to the
// blurred one finds it within about 0.3 px.

#include <optional>
#include <vector>

namespace primservo {

class EdgeTemplate {
 public:
  /// Samples per pixel of the learnt profile, and its half-width (px).
  static constexpr int kPerPixel = 4, kHalfWidth = 32;
  /// The blurs tried: 0 … kMaxBlurPx px in steps of kBlurStepPx.
  static constexpr double kMaxBlurPx = 12.0, kBlurStepPx = 0.5;

  /// The profile across the edge, sampled at t = (k − kHalfWidth·kPerPixel) /
  /// kPerPixel px, k = 0 … 2·kHalfWidth·kPerPixel, t = 0 on the edge.
  explicit EdgeTemplate(const std::vector<double> &profile);

  struct Match {
    double offset;  ///< px along the normal from the profile's centre to the edge
    double blur;    ///< the box blur's length that fits (px)
    double rms;     ///< residual of the fit (grey levels)
    double gain;    ///< the profile's contrast over the template's
    /// The residual over the profile's own spread, √(1 − R²): 0 for the same
    /// appearance, 1 for nothing in common.
    double mismatch;
  };
  /// The shift and blur that best fit `profile` (samples at t = −half … half,
  /// one per pixel) as gain × (the template shifted and blurred) + level:
  /// offsets within ±reach px, blurs up to `max_blur` px (at most kMaxBlurPx:
  /// motion blur is no longer than the motion in the frame's exposure, so
  /// the caller may know a smaller bound). Nothing when the best fit has the
  /// opposite contrast or lies at a bound of the search (not at `max_blur`:
  /// that bound is the caller's).
  std::optional<Match> match(const double *profile, int half, double reach, double max_blur = kMaxBlurPx) const;
  /// The same on a window that need not be centred: samples at t = first …
  /// last (a profile cut by the image border).
  std::optional<Match> match(const double *profile, int first, int last, double reach,
                             double max_blur = kMaxBlurPx) const;

 private:
  /// The template box-blurred over blur_index × kBlurStepPx px, at t (px).
  double blurred(size_t blur_index, double t) const;

  /// blurred_[b][k]: the template box-blurred over b × kBlurStepPx px, at the
  /// template's own sample positions (made once: matching only reads them).
  std::vector<std::vector<double>> blurred_;
};

}  // namespace primservo
