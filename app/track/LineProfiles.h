#pragma once
// A line's profiles across it, stacked along it: its edge's appearance is
// learnt on sharp frames (an EdgeTemplate) and found again in motion-blurred
// ones. Averaging the profiles of the sites over stretches of the line first
// leaves the texture and the noise of single sites out of the fit (on a
// textured, noisy, blurred edge their edge points scatter by 0.5-2 px).

#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "EdgeTemplate.h"
#include "ImageMeasurement.h"

namespace primservo {

/// The mean profile across `line` (normalised) at `sites` (edge points in
/// pixels, near the line), as an EdgeTemplate centred on the line. Sites
/// whose profile leaves the image, or whose contrast has the other sign than
/// most, are left out; nothing with fewer than 6 left.
std::optional<EdgeTemplate> learnEdgeTemplate(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                              const ImageLine &line, const std::vector<vpImagePoint> &sites);

struct TemplateLine {
  ImageLine line;
  double blur;  ///< median blur length fitted on the stretches (px)
};

/// The line near `line` where `edge` fits its stretches best: the sites in
/// order along the line, split into stretches of about six, each stretch's
/// mean profile matched to the template (shift and blur), the line fitted
/// through the matched points; twice, the second time across the first
/// result. Blurs up to `max_blur` px (EdgeTemplate::match). Nothing when
/// fewer than two stretches match.
std::optional<TemplateLine> matchEdgeTemplate(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                              const ImageLine &line, const std::vector<vpImagePoint> &sites,
                                              const EdgeTemplate &edge, double max_blur = EdgeTemplate::kMaxBlurPx);

/// How `edge` fits the line near `line` across its whole width (±20 px, less
/// where the image border cuts the profiles): the mean profile across the line
/// at `sites` matched to the template. What re-detection asks of a candidate:
/// a parallel bar or another object's edge may fit within the few pixels of a
/// stretch, not over the template's width. Nothing when too little of the
/// profile is in the image to judge; an infinite mismatch when the template
/// fits nowhere within reach (the contrast the other way, another edge).
std::optional<EdgeTemplate::Match> compareWithTemplate(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                                       const ImageLine &line, const std::vector<vpImagePoint> &sites,
                                                       const EdgeTemplate &edge);

/// The grey step across a line: its mean over the profiles and the mean's
/// standard error (grey levels).
struct GreyStep {
  double mean, error;
};

/// The grey step across `line` (normalised) between the feet of `a` and `b`
/// (pixels): one profile a pixel, the mean 1-3 px along the line's normal
/// (cos θ, sin θ) less the mean 1-3 px against it. What a line with no
/// learnt template is known by. Nothing when fewer than 10 profiles lie in
/// the image.
std::optional<GreyStep> greyStepAcross(const vpImage<unsigned char> &I, const vpCameraParameters &cam,
                                       const ImageLine &line, const vpImagePoint &a, const vpImagePoint &b);

}  // namespace primservo
