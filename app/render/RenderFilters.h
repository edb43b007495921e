#pragma once
// Image-wide filters of the renderer that do not depend on the scene: the
// smooth value-noise texture of a textured background and a separable
// Gaussian blur.

#include <random>
#include <vector>

namespace primservo {

/// Smooth value noise in [-1, 1] on a width × height grid: random lattice
/// values every `cell` pixels, cubic-smoothstep interpolation.
std::vector<float> valueNoise(unsigned width, unsigned height, unsigned cell, std::mt19937 &engine);

/// Separable Gaussian blur of a row-major image in place, borders replicated;
/// `scratch` is resized as needed.
void gaussianBlur(std::vector<float> &image, std::vector<float> &scratch, int width, int height, double sigma);

}  // namespace primservo
