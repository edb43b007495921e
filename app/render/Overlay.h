#pragma once
// What a saved frame shows a person: the tracked primitives (2 px, orange,
// with their moving-edge sites), where the motion filter expected them
// (thin cyan), the desired features s_d where they fall in the image (thin
// yellow), and one line of text: frame number, iteration, ‖s − s_d‖ and
// whether the frame was tracked.

#include <string>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include "ServoSession.h"

namespace primservo {

struct OverlayStatus {
  long frame = 0;       ///< the file's number (or the video frame's index); simulate: the iteration
  int iteration = 0;    ///< the log row
  double err_norm = 0;  ///< ‖s − s_d‖ (NaN when lost)
  bool tracked = true;
  std::string note;     ///< e.g. "re-detected", "lost: <reason>"
};

/// The motion filters' predictions for the frame about to be tracked.
std::vector<std::optional<ImageMeasurement>> predictionsOf(const ServoSession &session);

/// Draws the overlay on I: `predictions` are those made for this frame
/// (predictionsOf() before tracking it); `tracked_primitives` off on a lost frame.
void drawOverlay(vpImage<vpRGBa> &I, const ServoSession &session, const vpCameraParameters &cam,
                 const std::vector<std::optional<ImageMeasurement>> &predictions, const OverlayStatus &status,
                 bool tracked_primitives = true);

}  // namespace primservo
