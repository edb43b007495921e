#include "FrameWriter.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "ImageFiles.h"

namespace primservo {

struct FrameWriter::Video {
  std::unique_ptr<VideoOutput> writer{imageFiles().new_video_output()};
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

bool FrameWriter::videoOpen() const { return video_ && video_->writer->isOpened(); }

void FrameWriter::write(int iteration, const vpImage<vpRGBa> &I, bool force, long frame) {
  if (save_every_ > 0 && (force || iteration % save_every_ == 0)) {
    char name[64];
    std::snprintf(name, sizeof name, "frame.%04ld.png", frame >= 0 ? frame : static_cast<long>(iteration));
    imageFiles().write(I, (std::filesystem::path(frames_dir_) / name).string());
    ++pngs_written_;
  }
  if (video_path_.empty() || video_failed_) return;
  if (!video_) {
    video_ = std::make_unique<Video>();
    if (!video_->writer->open(video_path_, fps_, I.getWidth(), I.getHeight())) {
      std::cerr << "primservo: warning: --video " << video_path_ << ": OpenCV cannot write this video; none written\n";
      video_failed_ = true;
      return;
    }
  }
  video_->writer->write(I);
  ++video_frames_;
}

void FrameWriter::printWhere(std::ostream &out) const {
  if (pngs_written_ > 0)
    out << "frames: " << (std::filesystem::path(frames_dir_) / "frame.%04d.png").string() << " (" << pngs_written_
        << " saved)\n";
  if (videoOpen() && video_frames_ > 0) out << "video: " << video_path_ << " (" << video_frames_ << " frames)\n";
}

}  // namespace primservo
