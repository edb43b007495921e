// libprimservo_image_files.so: ViSP's io module and OpenCV's video I/O,
// loaded by ImageFiles.cpp only when a run reads or writes image files.
#include <filesystem>

#include <opencv2/videoio.hpp>
#include <visp3/core/vpImageConvert.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/io/vpVideoReader.h>

#include "ImageFiles.h"

namespace primservo {
namespace {

class VispVideoInput : public VideoInput {
 public:
  void open(const std::string &file, long first, long last, long step, vpImage<unsigned char> &first_frame) override {
    reader_.setFileName(file);
    if (first >= 0) reader_.setFirstFrameIndex(first);
    if (last >= 0) reader_.setLastFrameIndex(last);
    reader_.setFrameStep(step);
    reader_.open(first_frame);
  }
  long firstIndex() override { return reader_.getFirstFrameIndex(); }
  long lastIndex() override { return reader_.getLastFrameIndex(); }
  bool end() override { return reader_.end(); }
  void acquire(vpImage<unsigned char> &I) override { reader_.acquire(I); }

 private:
  vpVideoReader reader_;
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
VideoInput *newVideoInput() { return new VispVideoInput; }
VideoOutput *newVideoOutput() { return new OpenCvVideoOutput; }

const ImageFilesApi kApi{readImage, writeImage, newVideoInput, newVideoOutput};

}  // namespace
}  // namespace primservo

extern "C" const primservo::ImageFilesApi *primservo_image_files_api() { return &primservo::kApi; }
