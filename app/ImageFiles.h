#pragma once
// Image and video files (PNG/PGM/JPEG through ViSP's io module, videos
// through vpVideoReader and cv::VideoWriter) behind a plugin loaded on first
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

/// A video read frame by frame (vpVideoReader). Errors are vpException.
class VideoInput {
 public:
  virtual ~VideoInput() = default;
  /// Opens `file` (frames first..last by step; -1: all) and reads its first frame.
  virtual void open(const std::string &file, long first, long last, long step, vpImage<unsigned char> &first_frame) = 0;
  virtual long firstIndex() = 0;
  virtual long lastIndex() = 0;
  virtual bool end() = 0;
  virtual void acquire(vpImage<unsigned char> &I) = 0;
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
