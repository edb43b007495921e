// The start-up floor: a process linked against the ViSP modules the loop
// itself needs (core, me, visual_features, vs) and yaml-cpp, and not
// visp_io / visp_robot / OpenCV's video and codecs. `make bench` times it
// beside `primservo --version` to show what the image-file libraries cost.
#include <cstdio>

#include <visp3/core/vpImage.h>
#include <visp3/me/vpMeLine.h>
#include <visp3/vs/vpServo.h>
#include <yaml-cpp/yaml.h>

int main() {
  vpImage<unsigned char> I(2, 2, 0);
  vpServo servo;
  vpMeLine line;
  YAML::Node node = YAML::Load("{a: 1}");
  std::printf("{\"ok\": %d}\n", node["a"].as<int>() + I[0][0]);
  return 0;
}
