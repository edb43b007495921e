#pragma once
// Image and video files (PNG/PGM/JPEG through ViSP's io module, videos
// through cv::VideoCapture and cv::VideoWriter) behind a plugin loaded on first
// use: libprimservo_image_files.so, beside the executable. Those libraries
// bring ~220 shared libraries (OpenCV's codecs and video back-ends: GDAL,
// FFmpeg, GStreamer...) that would cost every process ~0.1 s of CPU at
// start-up; `linkage` and `simulate` without --save-frames / --video never
// load them.
//
// The plugin is found at $PRIMSERVO_IMAGE_FILES, else beside the executable
// (or the shared object) that holds this code, else where the build put it.

#include <memory>
#include <string>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

namespace primservo {

/// A video decoded frame by frame (cv::VideoCapture). No exception escapes:
/// failures are false.
class VideoInput {
 public:
  virtual ~VideoInput() = default;
  virtual bool open(const std::string &file) = 0;
  /// The frame count the container announces (CAP_PROP_FRAME_COUNT; 0 or less: unknown).
  virtual double frameCount() = 0;
  /// Skips one frame without decoding it.
  virtual bool grab() = 0;
  /// Decodes the next frame into I, in grey levels; false when none can be.
  virtual bool read(vpImage<unsigned char> &I) = 0;
};

/// A colour video written frame by frame (cv::VideoWriter; mp4v for
/// .mp4/.mov/.m4v, MJPG otherwise).
class VideoOutput {
 public:
  virtual ~VideoOutput() = default;
  /// False when OpenCV cannot write this file.
  virtual bool open(const std::string &path, double fps, unsigned width, unsigned height) = 0;
  virtual bool isOpened() const = 0;
  virtual void write(const vpImage<vpRGBa> &I) = 0;
};

/// What the plugin provides (its one exported symbol returns it).
struct ImageFilesApi {
  void (*read)(vpImage<unsigned char> &I, const std::string &file);   ///< vpImageIo::read: grey
  void (*write)(const vpImage<vpRGBa> &I, const std::string &file);   ///< vpImageIo::write
  VideoInput *(*new_video_input)();
  VideoOutput *(*new_video_output)();
};

/// The plugin's functions, loading it on the first call. Throws
/// std::runtime_error naming the file when it cannot be loaded.
const ImageFilesApi &imageFiles();

}  // namespace primservo

/// The plugin's entry point.
extern "C" const primservo::ImageFilesApi *primservo_image_files_api();
