#pragma once
// Renders the scene of a task from a camera pose into a grey-level image:
// shaded primitives with anti-aliased silhouettes, optional blur and noise.

#include <random>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include "Scene.h"

namespace primservo {

struct RenderSettings {
  double noise_sigma = 0.0;   ///< Gaussian noise, grey levels
  double blur_sigma = 0.0;    ///< Gaussian blur, pixels (0: none)
  unsigned seed = 1;          ///< noise seed: same seed, same frames
  double background = 60.0;   ///< background grey level
  bool textured_background = false;
  double light_gradient = 0.0;  ///< grey levels added from left to right edge of the image
};

class Renderer {
 public:
  Renderer(std::vector<Primitive> scene, const vpCameraParameters &cam, unsigned width,
           unsigned height, const RenderSettings &settings);

  /// Renders the next frame seen from cMo (object frame to camera frame).
  /// Frames rendered in the same order with the same seed are identical.
  void render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I);

 private:
  // (renderer state: scene, camera, settings, random engine, scratch buffers)
};

}  // namespace primservo
