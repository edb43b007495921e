// libprimservo_image_files.so: ViSP's io module and OpenCV's video I/O,
// loaded by ImageFiles.cpp only when a run reads or writes image files.
#include <filesystem>

#include <opencv2/videoio.hpp>
#include <visp3/core/vpImageConvert.h>
#include <visp3/io/vpImageIo.h>

#include "ImageFiles.h"

namespace primservo {
namespace {

class OpenCvVideoInput : public VideoInput {
 public:
  bool open(const std::string &file) override {
    try {
      return capture_.open(file);
    } catch (const cv::Exception &) {
      return false;
    }
  }
  double frameCount() override { return capture_.get(cv::CAP_PROP_FRAME_COUNT); }
  bool grab() override { return capture_.grab(); }
  bool read(vpImage<unsigned char> &I) override {
    if (!capture_.read(frame_) || frame_.empty()) return false;
    vpImageConvert::convert(frame_, I);
    return true;
  }

 private:
  cv::VideoCapture capture_;
  cv::Mat frame_;
};

class OpenCvVideoOutput : public VideoOutput {
 public:
  bool open(const std::string &path, double fps, unsigned width, unsigned height) override {
    const std::string ext = std::filesystem::path(path).extension().string();
    // mp4v for .mp4/.mov, MJPG otherwise: the codecs OpenCV's FFmpeg backend has everywhere.
    const int fourcc = (ext == ".mp4" || ext == ".mov" || ext == ".m4v") ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                                                         : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    try {
      writer_.open(path, fourcc, fps, cv::Size(int(width), int(height)), true);
    } catch (const cv::Exception &) {
    }
    return writer_.isOpened();
  }
  bool isOpened() const override { return writer_.isOpened(); }
  void write(const vpImage<vpRGBa> &I) override {
    vpImageConvert::convert(I, bgr_);
    writer_.write(bgr_);
  }

 private:
  cv::VideoWriter writer_;
  cv::Mat bgr_;
};

void readImage(vpImage<unsigned char> &I, const std::string &file) { vpImageIo::read(I, file); }
void writeImage(const vpImage<vpRGBa> &I, const std::string &file) { vpImageIo::write(I, file); }
VideoInput *newVideoInput() { return new OpenCvVideoInput; }
VideoOutput *newVideoOutput() { return new OpenCvVideoOutput; }

const ImageFilesApi kApi{readImage, writeImage, newVideoInput, newVideoOutput};

}  // namespace
}  // namespace primservo

extern "C" const primservo::ImageFilesApi *primservo_image_files_api() { return &primservo::kApi; }
