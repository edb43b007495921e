#pragma once
// The frames of a recorded sequence, in order: numbered image files given by a
// printf pattern (image.%04d.png, PGM, PNG, JPEG) or a video file read through
// cv::VideoCapture (OpenCV). Colour frames are converted to grey.
//
// Bad input is a ConfigError naming the file: a pattern that matches no file,
// an unreadable or truncated image, a missing frame in the middle of the
// requested range (unless `skip_missing`, which warns and goes on), a frame
// whose header gives another size than the camera's, a video frame that
// cannot be decoded (truncated or corrupt file; `skip_missing` skips it).

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpArray2D.h>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

namespace primservo {

struct ImageSourceOptions {
  std::string images;  ///< printf pattern or video file
  long first = -1;     ///< first frame index (-1: the smallest present)
  long last = -1;      ///< last frame index (-1: the largest present)
  long step = 1;
  bool skip_missing = false;  ///< a missing numbered frame: warn and skip instead of failing
  unsigned expected_width = 0, expected_height = 0;  ///< the camera's image size (0: not checked)
  std::string camera_source;  ///< the task file, named when a frame's size differs
};

/// Largest frame side accepted when no camera size is given, pixels.
constexpr unsigned long kMaxFrameSide = 8192;

/// A file name pattern split around its single integer conversion:
/// prefix, the conversion's flags and width ("04"), suffix.
struct FramePattern {
  std::string prefix, flags, suffix;
};

/// Undistorts frames of a camera with radial distortion (ViSP's kud model),
/// so that they follow its pinhole model (CameraSpec::pinhole()).
class Undistortion {
 public:
  Undistortion(const vpCameraParameters &cam, unsigned width, unsigned height);
  void apply(vpImage<unsigned char> &I);

 private:
  vpArray2D<int> map_u_, map_v_;
  vpArray2D<float> map_du_, map_dv_;
  vpImage<unsigned char> scratch_;
};

class ImageSource {
 public:
  /// Opens the sequence; throws ConfigError (key "--images") when it cannot.
  explicit ImageSource(const ImageSourceOptions &options);
  ~ImageSource();
  ImageSource(const ImageSource &) = delete;
  ImageSource &operator=(const ImageSource &) = delete;

  /// Reads the next frame into I; false at the end of the sequence. A frame
  /// that cannot be read throws ConfigError naming its file.
  bool next(vpImage<unsigned char> &I);

  /// Index of the frame last read (file number, or video frame number).
  long frameIndex() const { return index_; }
  /// Position of the frame last read in the requested range: (index − first) / step.
  int position() const { return static_cast<int>((index_ - first_) / step_); }
  /// File name of the frame last read (the video file for a video).
  std::string frameName() const;
  /// Number of frames in the requested range (missing ones included).
  int count() const { return static_cast<int>((last_ - first_) / step_ + 1); }
  bool isVideo() const { return video_ != nullptr; }
  long first() const { return first_; }  ///< first frame index of the range, as resolved
  long last() const { return last_; }    ///< last frame index of the range, as resolved
  /// Indices of numbered frames that were missing and skipped (skip_missing).
  const std::vector<long> &skipped() const { return skipped_; }

 private:
  void openPattern();
  void checkHeaders() const;
  void openVideo();
  bool nextVideoFrame(vpImage<unsigned char> &I);
  std::string fileOf(long index) const;

  ImageSourceOptions options_;
  FramePattern pattern_;
  std::string dir_;  ///< folder of the numbered frames ("" for the current one)
  bool single_ = false;  ///< --images names one image file: a sequence of one frame, number 0
  struct Video;
  std::unique_ptr<Video> video_;
  long first_ = 0, last_ = -1, step_ = 1;
  long index_ = -1;    ///< frame last read
  long next_ = 0;      ///< frame to read next
  std::vector<long> present_;  ///< numbered frames present on disk (sorted)
  std::vector<long> skipped_;
};

/// True when `images` names a video file rather than a printf pattern.
bool isVideoFile(const std::string &images);

}  // namespace primservo
