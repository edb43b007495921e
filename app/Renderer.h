#pragma once
// Renders the scene of a task from a camera pose into a grey-level image:
// shaded primitives with anti-aliased silhouettes, optional blur and noise.
//
// What is drawn: cylinders (side, and end discs when `closed`), spheres and
// squares. Lines, points and ellipses are not solids and are not drawn.
//
// Image model: a pinhole camera without distortion, u = u0 + px x,
// v = v0 + py y with (x, y) = (X/Z, Y/Z); pixel (i, j) is the square
// [j-0.5, j+0.5] x [i-0.5, i+0.5] centred on (u = j, v = i). A pixel's grey
// level is the box-filtered (area-averaged) scene over that square, so across
// a silhouette the grey level is linear in the covered area. Features smaller
// than a pixel that fall between pixel centres may be missed.
//
// Shading: a point light at the camera centre (a headlight), grey =
// kAmbient + kDiffuse (n.l)^2. Squaring the Lambert term makes the grey level
// approach the ambient level linearly (not as a square root) at the limbs,
// where n.l -> 0, so silhouettes are clean steps for the edge trackers.
// Squares are flat and uniform (kSquareGrey).

#include <array>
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
  bool textured_background = false;  ///< adds smooth noise of at most +-15 grey levels
  double light_gradient = 0.0;  ///< grey levels added from left to right edge of the image
};

class Renderer {
 public:
  static constexpr double kAmbient = 140.0;     ///< grey at the limbs of cylinders and spheres
  static constexpr double kDiffuse = 80.0;      ///< added where the surface faces the camera
  static constexpr double kSquareGrey = 200.0;  ///< uniform grey of squares

  Renderer(std::vector<Primitive> scene, const vpCameraParameters &cam, unsigned width,
           unsigned height, const RenderSettings &settings);

  /// Renders the next frame seen from cMo (object frame to camera frame).
  /// Frames rendered in the same order with the same seed are identical.
  void render(const vpHomogeneousMatrix &cMo, vpImage<unsigned char> &I);

  unsigned width() const { return width_; }
  unsigned height() const { return height_; }

 private:
  /// Pixel rectangle (inclusive) outside which a primitive cannot be seen.
  struct PixelBox {
    int jmin = 0, jmax = -1, imin = 0, imax = -1;
    bool contains(int i, int j) const { return i >= imin && i <= imax && j >= jmin && j <= jmax; }
  };
  /// Cylinder in the camera frame, with the ray-independent terms of its quadric.
  struct CylinderInView {
    Vec3 a;      ///< unit axis
    Vec3 p_perp; ///< centre minus its component along the axis
    double pa;   ///< centre . axis
    double C;    ///< |p_perp|^2 - r^2
    double radius, half_length;
    bool closed;
    int id;
    PixelBox box;
  };
  struct SphereInView {
    Vec3 c;
    double C;  ///< |c|^2 - r^2
    double radius;
    int id;
    PixelBox box;
  };
  struct SquareInView {
    Vec3 n, e1, e2;  ///< unit normal and edge directions
    double nc, c1, c2;  ///< n.centre, e1.centre, e2.centre
    double half_side;
    int id;
    PixelBox box;
  };
  /// What the ray through one image point sees: grey level and surface id
  /// (primitive index * 4 + part, or -1 for the background).
  struct Sample {
    double grey = 0.0;
    double depth = 0.0;
    int id = -1;
  };

  void prepareFrame(const vpHomogeneousMatrix &cMo);
  PixelBox projectedBox(const std::vector<Vec3> &corners_in_camera) const;
  Sample castRay(double x, double y, int i, int j) const;
  void castPixelCentres();
  void supersampleSilhouettes();
  bool cornersDisagree(int i, int j, int centre_id) const;
  void applyLightGradient();
  void applyBlur();
  void applyNoise();
  void writeImage(vpImage<unsigned char> &I) const;
  void buildBackground();

  std::vector<Primitive> scene_;
  vpCameraParameters cam_;
  unsigned width_, height_;
  RenderSettings settings_;
  std::mt19937_64 noise_engine_;
  std::vector<float> gaussian_quantiles_;  ///< Φ⁻¹ at 4096 equally likely levels

  // Per-frame data: the scene in the camera frame.
  std::vector<CylinderInView> cylinders_;
  std::vector<SphereInView> spheres_;
  std::vector<SquareInView> squares_;
  PixelBox union_box_;

  // Buffers, allocated once (width * height, row-major).
  std::vector<float> background_;  ///< plain or textured background, without the gradient
  std::vector<float> frame_;       ///< grey levels being built
  std::vector<float> scratch_;     ///< blur's intermediate pass
  std::vector<int> ids_;           ///< surface id at each pixel centre
  std::vector<std::array<double, 2>> subpixel_offsets_;  ///< supersampling pattern, pixels
};

}  // namespace primservo
