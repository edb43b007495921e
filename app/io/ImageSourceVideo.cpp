// The video side of ImageSource: frames decoded one by one through OpenCV's
// cv::VideoCapture. A frame that cannot be decoded before the end the
// container announces (a truncated or corrupt file) is an error naming it,
// or with --skip-missing a skipped frame; it is never replaced by the last
// good one, and frames.read counts only frames really decoded.

#include <filesystem>
#include <iostream>

#include "ImageFiles.h"
#include "ImageSource.h"
#include "StderrCapture.h"
#include "Task.h"

namespace primservo {
namespace {

const char *const kKey = "--images";
const long kUnboundedLast = 1000000000L;  // no --last: up to where the decoder stops

}  // namespace

struct ImageSource::Video {
  std::unique_ptr<VideoInput> capture{imageFiles().new_video_input()};  ///< cv::VideoCapture, in the plugin
  long announced = -1;        ///< frame count of the container (-1: unknown)
  long position = 0;          ///< index of the next frame the capture would decode
  bool first_pending = true;  ///< openVideo() already decoded the first frame
  vpImage<unsigned char> first_frame;

  /// Decodes frame `index` (skipping frames before it); false when it cannot.
  bool read(long index, vpImage<unsigned char> &I) {
    while (position < index) {
      if (!capture->grab()) return false;
      ++position;
    }
    const bool ok = capture->read(I);
    ++position;
    return ok && I.getSize() > 0;
  }
};

// Here, where Video is complete (its unique_ptr is destroyed if the constructor throws).
ImageSource::ImageSource(const ImageSourceOptions &options) : options_(options) {
  if (options_.images.empty()) throw ConfigError(kKey, "", "no image sequence given");
  if (options_.step < 1) throw ConfigError(kKey, "--step", "must be at least 1");
  step_ = options_.step;
  if (isVideoFile(options_.images)) openVideo();
  else openPattern();
  if (options_.first >= 0 && options_.last >= 0 && options_.last < options_.first)
    throw ConfigError(options_.images, "--last", "is before --first");
}


ImageSource::~ImageSource() = default;

void ImageSource::openVideo() {
  if (!std::filesystem::is_regular_file(options_.images)) throw ConfigError(options_.images, kKey, "no such video file");
  video_ = std::make_unique<Video>();
  StderrCapture capture;
  const bool opened = video_->capture->open(options_.images);
  if (!opened) {
    const std::string printed = capture.restore();
    throw ConfigError(options_.images, kKey, withDetail("cannot read the video", printed));
  }
  // The container's frame count is a hint, not the end: an MPEG-1 stream
  // without an index announces 1 (ViSP-images/video/cube.mpeg, 79 frames).
  // Frames are read until the decoder stops; one that fails before the
  // announced count is a truncated or corrupt video.
  const double count = video_->capture->frameCount();
  video_->announced = count >= 1 && count < 1e9 ? static_cast<long>(count) : -1;
  first_ = options_.first >= 0 ? options_.first : 0;
  last_ = options_.last >= 0 ? options_.last : kUnboundedLast;
  const bool ok = video_->read(first_, video_->first_frame);
  const std::string printed = capture.restore();
  if (!ok && video_->announced > 0 && first_ >= video_->announced)
    throw ConfigError(options_.images, "--first",
                      "the video has " + std::to_string(video_->announced) + " frames (0.." +
                          std::to_string(video_->announced - 1) + ")");
  if (!ok)
    throw ConfigError(options_.images, kKey,
                      withDetail("frame " + std::to_string(first_) + " cannot be decoded (no frame of the video can be read there)",
                                 printed));
  next_ = first_;
}

bool ImageSource::nextVideoFrame(vpImage<unsigned char> &I) {
  if (video_->first_pending) {
    video_->first_pending = false;
    I = video_->first_frame;
    index_ = first_;
    next_ = first_ + step_;
    return true;
  }
  while (next_ <= last_) {
    StderrCapture capture;
    const bool ok = video_->read(next_, I);
    const std::string printed = capture.restore();
    if (ok) {
      index_ = next_;
      next_ += step_;
      return true;
    }
    // Past the announced end (or no count announced): the video simply ended,
    // and the range ends at the last frame read.
    if (video_->announced < 0 || next_ >= video_->announced) {
      if (options_.last < 0) last_ = index_;
      return false;
    }
    const std::string what = "frame " + std::to_string(next_) + " of " + std::to_string(video_->announced) +
                             " cannot be decoded (truncated or corrupt video)";
    if (!options_.skip_missing)
      throw ConfigError(options_.images, kKey, withDetail(what + "; --skip-missing goes on without it", printed));
    std::cerr << "primservo: warning: " << options_.images << ": " << what << ": skipped\n";
    skipped_.push_back(next_);
    next_ += step_;
  }
  return false;
}

}  // namespace primservo
