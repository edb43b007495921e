#pragma once
// The options of one simulate or run: what the command line parses
// (Cli.cpp) and the Python module passes (python/bindings/Commands.cpp).

#include <optional>
#include <string>

namespace primservo {

struct SimulateOptions {
  std::string task_path;
  std::string out_dir;
  int save_frames = 0;  ///< every Nth frame as PNG with the tracked primitives (0: none)
  std::string video;    ///< optional annotated video output
  bool quiet = false;
  std::optional<int> iterations;  ///< overrides control.iterations
  bool force = false;             ///< replace a run already in out_dir (OutputFolder.h)
  bool geometric = false;  ///< features from the geometry (+ render.feature_noise): no rendering, no tracking
};

struct RunOptions {
  std::string task_path;
  std::string images;  ///< printf-style pattern (image.%04d.png) or a video file
  std::string out_dir;
  int first = -1, last = -1, step = 1;  ///< frame indices (-1: all)
  int save_frames = 0;
  std::string video;  ///< optional annotated video output
  bool quiet = false;
  bool skip_missing = false;  ///< a missing numbered frame: warn and skip it instead of failing (exit 2)
  bool force = false;         ///< replace a run already in out_dir (OutputFolder.h)
};

}  // namespace primservo
