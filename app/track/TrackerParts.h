#pragma once
// What the line and the ellipse trackers share: ViSP's vpMe settings, the
// drawing of sites, and the limits that judge a fit. Internal to the trackers.

#include <list>
#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColor.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeSite.h>

#include "Task.h"
#include "Tracking.h"

namespace primservo {

constexpr double kBorderMargin = 8.0;     ///< pixels kept free along the image border for the masks
constexpr double kSegmentShrink = 0.12;   ///< fraction dropped at both ends of a seed segment
constexpr unsigned kMinSites = 6;         ///< below this no fit is trusted, whatever the extent
constexpr double kReplacePx = 5.0;        ///< a prediction this far from the edges moves them first
constexpr double kMinVisibleLinePx = 20;  ///< a shorter visible line is out of view

void configureMe(vpMe &me, const TrackerSpec &s, double sample_step);
inline std::string what(const vpException &e) { return e.getStringMessage(); }
void drawSites(vpImage<vpRGBa> &I, const std::list<vpMeSite> &sites);
/// Turns a moving-edge site's normal by `turn` (radians). ViSP 3.5.0 picks a
/// site's mask by its tangent's angle taken in [0°, 180°): turned across that
/// wrap, the site takes the mask from the other end of the table, whose sign
/// is the other way, and its contrast would turn over (every site then fails
/// ViSP's contrast test); its mask sign is flipped then, as vpMeLine does when
/// it turns its own sites (vpMeLine::updateDelta).
void turnSiteNormal(vpMeSite &site, double turn);
/// The angle (degrees, 0-179) by which ViSP 3.5.0 picks the mask of a site
/// whose normal is at `alpha`: its tangent's, alpha + 90°, modulo 180°.
int maskAngleDeg(double alpha);
/// Median of the values (0 for none): the typical fit residual, robust to a few stray sites.
double median(std::vector<double> values);
/// median() without the copy: reorders `values`.
double medianInPlace(std::vector<double> &values);

/// How far a search may depart from a site's last contrast: vpMeSite keeps
/// a candidate whose edge strength is within (1 - mu1, 1 + mu2) of the site's
/// last one. ViSP's default (0.5, 0.5) holds while the blur stays the same; a
/// camera that starts or stops moving fast blurs or sharpens an edge two to
/// four times in one frame, so a last search allows that much.
enum class Contrast { steady, blur_changed };
constexpr double kBlurChangedMu1 = 0.8;  ///< down to a fifth of the last strength
constexpr double kBlurChangedMu2 = 3.0;  ///< up to four times it

/// The vpMe range (and contrast continuity) for one search, restored when the search is over.
class RangeFor {
 public:
  RangeFor(vpMe &me, unsigned range, Contrast contrast = Contrast::steady)
      : me_(me), saved_(me.getRange()), mu1_(me.getMu1()), mu2_(me.getMu2()) {
    me_.setRange(range);
    if (contrast == Contrast::blur_changed) {
      me_.setMu1(kBlurChangedMu1);
      me_.setMu2(kBlurChangedMu2);
    }
  }
  ~RangeFor() {
    me_.setRange(saved_);
    me_.setMu1(mu1_);
    me_.setMu2(mu2_);
  }

 private:
  vpMe &me_;
  unsigned saved_;
  double mu1_, mu2_;
};

std::unique_ptr<PrimitiveTracker> makeLinesTracker(size_t count, const TrackerSpec &settings,
                                                   const vpCameraParameters &cam);
/// What an ellipse tracker knows of its contour's shape: any ellipse, or a sphere's image (three parameters).
enum class EllipseModel { general, sphere };
std::unique_ptr<PrimitiveTracker> makeEllipseTracker(const TrackerSpec &settings, const vpCameraParameters &cam,
                                                     EllipseModel model = EllipseModel::general);

}  // namespace primservo
