#include "FrameWriter.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <opencv2/videoio.hpp>
#include <visp3/core/vpImageConvert.h>
#include <visp3/io/vpImageIo.h>

namespace primservo {

struct FrameWriter::Video {
  cv::VideoWriter writer;
};

FrameWriter::FrameWriter(const std::string &out_dir, int save_every, const std::string &video_path, double fps)
    : frames_dir_((std::filesystem::path(out_dir) / "frames").string()), save_every_(save_every),
      video_path_(video_path), fps_(fps > 0 ? fps : 25) {
  if (save_every_ > 0) std::filesystem::create_directories(frames_dir_);
}

FrameWriter::~FrameWriter() = default;

bool FrameWriter::wants(int iteration, bool force) const {
  const bool png = save_every_ > 0 && (force || iteration % save_every_ == 0);
  return png || (!video_path_.empty() && !video_failed_);
}

bool FrameWriter::videoOpen() const { return video_ && video_->writer.isOpened(); }

void FrameWriter::write(int iteration, const vpImage<vpRGBa> &I, bool force, long frame) {
  if (save_every_ > 0 && (force || iteration % save_every_ == 0)) {
    char name[64];
    std::snprintf(name, sizeof name, "frame.%04ld.png", frame >= 0 ? frame : static_cast<long>(iteration));
    vpImageIo::write(I, (std::filesystem::path(frames_dir_) / name).string());
  }
  if (video_path_.empty() || video_failed_) return;
  cv::Mat bgr;
  vpImageConvert::convert(I, bgr);
  if (!video_) {
    video_ = std::make_unique<Video>();
    // mp4v for .mp4/.mov, MJPG otherwise: the codecs OpenCV's FFmpeg backend has everywhere.
    const std::string ext = std::filesystem::path(video_path_).extension().string();
    const int fourcc = (ext == ".mp4" || ext == ".mov" || ext == ".m4v") ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                                                         : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    try {
      video_->writer.open(video_path_, fourcc, fps_, cv::Size(bgr.cols, bgr.rows), true);
    } catch (const cv::Exception &) {
    }
    if (!video_->writer.isOpened()) {
      std::cerr << "primservo: warning: --video " << video_path_ << ": OpenCV cannot write this video; none written\n";
      video_failed_ = true;
      return;
    }
  }
  video_->writer.write(bgr);
}

}  // namespace primservo
