#include "RenderFilters.h"

#include <algorithm>
#include <cmath>

namespace primservo {
namespace {

std::vector<float> gaussianKernel(double sigma) {
  const int radius = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<float> kernel(2 * radius + 1);
  double sum = 0;
  for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] = float(std::exp(-0.5 * k * k / (sigma * sigma)));
  for (float &w : kernel) w = float(w / sum);
  return kernel;
}

}  // namespace

std::vector<float> valueNoise(unsigned width, unsigned height, unsigned cell, std::mt19937 &engine) {
  const unsigned nx = width / cell + 2, ny = height / cell + 2;
  std::uniform_real_distribution<float> uniform(-1.f, 1.f);
  std::vector<float> lattice(nx * ny);
  for (float &value : lattice) value = uniform(engine);
  auto smooth = [](float t) { return t * t * (3.f - 2.f * t); };
  std::vector<float> noise(width * height);
  for (unsigned i = 0; i < height; ++i) {
    const unsigned gi = i / cell;
    const float ti = smooth(float(i % cell) / cell);
    for (unsigned j = 0; j < width; ++j) {
      const unsigned gj = j / cell;
      const float tj = smooth(float(j % cell) / cell);
      const float top = lattice[gi * nx + gj] * (1 - tj) + lattice[gi * nx + gj + 1] * tj;
      const float bottom = lattice[(gi + 1) * nx + gj] * (1 - tj) + lattice[(gi + 1) * nx + gj + 1] * tj;
      noise[i * width + j] = top * (1 - ti) + bottom * ti;
    }
  }
  return noise;
}

void gaussianBlur(std::vector<float> &image, std::vector<float> &scratch, int W, int H, double sigma) {
  const std::vector<float> kernel = gaussianKernel(sigma);
  const int radius = int(kernel.size() / 2);
  scratch.resize(image.size());
  std::vector<float> line(std::size_t(W + 2 * radius));  // one row with replicated borders
  for (int i = 0; i < H; ++i) {
    const float *in = &image[std::size_t(i) * W];
    std::fill(line.begin(), line.begin() + radius, in[0]);
    std::copy(in, in + W, line.begin() + radius);
    std::fill(line.begin() + radius + W, line.end(), in[W - 1]);
    float *out = &scratch[std::size_t(i) * W];
    for (int j = 0; j < W; ++j) out[j] = 0;
    for (int k = 0; k <= 2 * radius; ++k) {
      const float w = kernel[k];
      const float *shifted = &line[k];
      for (int j = 0; j < W; ++j) out[j] += w * shifted[j];
    }
  }
  for (int i = 0; i < H; ++i) {
    float *out = &image[std::size_t(i) * W];
    for (int j = 0; j < W; ++j) out[j] = 0;
    for (int k = -radius; k <= radius; ++k) {
      const float w = kernel[k + radius];
      const float *in = &scratch[std::size_t(std::clamp(i + k, 0, H - 1)) * W];
      for (int j = 0; j < W; ++j) out[j] += w * in[j];
    }
  }
}

}  // namespace primservo
