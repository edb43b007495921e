#pragma once
// Annotated frames of a run: every Nth as PNG (frames/frame.%04d.png) and,
// optionally, all of them as a video through cv::VideoWriter. A video that
// OpenCV cannot open is a warning, not an error: the log is what matters.

#include <memory>
#include <ostream>
#include <string>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

namespace primservo {

class FrameWriter {
 public:
  /// `save_every` 0 saves no PNG; an empty `video_path` writes no video.
  FrameWriter(const std::string &out_dir, int save_every, const std::string &video_path, double fps);
  ~FrameWriter();
  FrameWriter(const FrameWriter &) = delete;
  FrameWriter &operator=(const FrameWriter &) = delete;

  /// Whether frame `iteration` is to be drawn at all (PNG or video).
  bool wants(int iteration, bool force = false) const;
  /// Writes the annotated frame of log row `iteration` as frames/frame.<frame>.png
  /// (`frame`: the file's number; -1: the iteration); `force` saves a PNG off
  /// the N-step (losses, detections).
  void write(int iteration, const vpImage<vpRGBa> &I, bool force = false, long frame = -1);
  /// Whether the video writer opened (after the first frame).
  bool videoOpen() const;
  /// Says on `out` where the frames and the video went, one line each
  /// ("video: out/moving.mp4 (300 frames)"); nothing when none was written.
  void printWhere(std::ostream &out) const;

 private:
  std::string frames_dir_;
  int save_every_;
  std::string video_path_;
  double fps_;
  struct Video;
  std::unique_ptr<Video> video_;
  bool video_failed_ = false;
  int pngs_written_ = 0, video_frames_ = 0;
};

}  // namespace primservo
