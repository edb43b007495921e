#include "ImageSource.h"

#include <visp3/core/vpImageTools.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <visp3/core/vpException.h>

#include "ImageFiles.h"
#include "ImageHeader.h"
#include "StderrCapture.h"
#include "Task.h"

namespace primservo {
namespace {

namespace fs = std::filesystem;

const char *const kKey = "--images";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Splits "image.%04d.png" into ("image.", ".png"); false when the file name
/// holds no integer conversion (or more than one).
bool splitPattern(const std::string &name, FramePattern &pattern) {
  const auto percent = name.find('%');
  if (percent == std::string::npos) return false;
  size_t k = percent + 1;
  while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
  if (k >= name.size() || (name[k] != 'd' && name[k] != 'i' && name[k] != 'u')) return false;
  pattern.prefix = name.substr(0, percent);
  pattern.flags = name.substr(percent + 1, k - percent - 1);
  pattern.suffix = name.substr(k + 1);
  return pattern.suffix.find('%') == std::string::npos;
}

}  // namespace

bool isVideoFile(const std::string &images) {
  static const char *const extensions[] = {".avi", ".mp4", ".mov", ".mkv", ".mpg", ".mpeg", ".ogv",
                                           ".webm", ".wmv", ".m4v", ".flv", ".mts"};
  const std::string ext = lower(fs::path(images).extension().string());
  return std::find(std::begin(extensions), std::end(extensions), ext) != std::end(extensions) &&
         images.find('%') == std::string::npos;
}

std::string ImageSource::fileOf(long index) const {
  if (single_) return options_.images;
  // Only the conversion itself goes through snprintf: the folder and the rest
  // of the name are copied as they are (a '%' in them is not a format).
  char number[32];
  std::snprintf(number, sizeof number, ("%" + pattern_.flags + "d").c_str(), static_cast<int>(index));
  const std::string name = pattern_.prefix + number + pattern_.suffix;
  return dir_.empty() ? name : (fs::path(dir_) / name).string();
}

std::string ImageSource::frameName() const { return isVideo() ? options_.images : fileOf(index_); }

void ImageSource::openPattern() {
  const fs::path path(options_.images);
  FramePattern &pattern = pattern_;
  std::error_code exists_error;
  if (path.filename().string().find('%') == std::string::npos && fs::is_regular_file(path, exists_error)) {
    // One image: a sequence of a single frame, numbered 0.
    if (options_.first > 0 || options_.last > 0)
      throw ConfigError(options_.images, options_.first > 0 ? "--first" : "--last",
                        "a single image is frame 0 (give a pattern such as image.%04d.png for a sequence)");
    single_ = true;
    present_ = {0};
    first_ = last_ = next_ = 0;
    checkHeaders();
    return;
  }
  if (!splitPattern(path.filename().string(), pattern))
    throw ConfigError(options_.images, kKey,
                      "expected an image file, a printf pattern with one integer conversion (image.%04d.png) or a video file");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  dir_ = path.has_parent_path() ? path.parent_path().string() : "";
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw ConfigError(options_.images, kKey, "no such folder: " + dir.string());
  // The frames present: names that the pattern prints for their own index.
  for (const auto &entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= pattern.prefix.size() + pattern.suffix.size()) continue;
    if (name.compare(0, pattern.prefix.size(), pattern.prefix) != 0) continue;
    if (name.compare(name.size() - pattern.suffix.size(), pattern.suffix.size(), pattern.suffix) != 0) continue;
    const std::string digits = name.substr(pattern.prefix.size(), name.size() - pattern.prefix.size() - pattern.suffix.size());
    if (digits.empty() || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
      continue;
    const long index = std::stol(digits);
    if (fs::path(fileOf(index)).filename().string() == name) present_.push_back(index);
  }
  std::sort(present_.begin(), present_.end());
  if (present_.empty()) throw ConfigError(options_.images, kKey, "the pattern matches no file");
  first_ = options_.first >= 0 ? options_.first : present_.front();
  last_ = options_.last >= 0 ? options_.last : present_.back();
  if (last_ < first_) throw ConfigError(options_.images, "--last", "is before the first frame " + std::to_string(first_));
  if (!std::binary_search(present_.begin(), present_.end(), first_))
    throw ConfigError(fileOf(first_), kKey, "the first frame of the sequence does not exist");
  // Missing frames in the middle are found now, before anything is processed.
  for (long index = first_; index <= last_; index += step_) {
    if (std::binary_search(present_.begin(), present_.end(), index)) continue;
    if (!options_.skip_missing)
      throw ConfigError(fileOf(index), kKey,
                        "frame " + std::to_string(index) + " is missing from the sequence " + std::to_string(first_) +
                            ".." + std::to_string(last_) + " (use --last, or --skip-missing to go on without it)");
  }
  checkHeaders();
  next_ = first_;
}

void ImageSource::checkHeaders() const {
  // Every frame's header, before any frame is processed: a frame of another
  // size than the camera's (or an absurd one) is refused now, undecoded.
  for (long index = first_; index <= last_; index += step_) {
    if (!std::binary_search(present_.begin(), present_.end(), index)) continue;
    const std::string file = fileOf(index);
    const auto size = readImageHeaderSize(file);
    if (!size) continue;
    const bool expected = options_.expected_width > 0 && options_.expected_height > 0;
    if (expected ? (size->width != options_.expected_width || size->height != options_.expected_height)
                 : (size->width > kMaxFrameSide || size->height > kMaxFrameSide))
      throw ConfigError(file, "",
                        "the image is " + std::to_string(size->width) + "x" + std::to_string(size->height) +
                            (expected ? " but the camera" + (options_.camera_source.empty() ? "" : " of " + options_.camera_source) +
                                            " is " + std::to_string(options_.expected_width) + "x" +
                                            std::to_string(options_.expected_height)
                                      : ", larger than " + std::to_string(kMaxFrameSide) + " pixels a side"));
  }
}

bool ImageSource::next(vpImage<unsigned char> &I) {
  if (video_) return nextVideoFrame(I);
  while (next_ <= last_ && !std::binary_search(present_.begin(), present_.end(), next_)) {
    std::cerr << "primservo: warning: " << fileOf(next_) << ": missing frame skipped\n";
    skipped_.push_back(next_);
    next_ += step_;
  }
  if (next_ > last_) return false;
  const std::string file = fileOf(next_);
  StderrCapture capture;
  try {
    imageFiles().read(I, file);
  } catch (const vpException &e) {
    const std::string printed = capture.restore();
    throw ConfigError(file, "", withDetail("cannot read the image (" + e.getStringMessage() + ")", printed));
  } catch (const std::bad_alloc &) {
    capture.restore();
    throw ConfigError(file, "", "cannot read the image (too large to decode)");
  }
  capture.restore();
  if (I.getSize() == 0) throw ConfigError(file, "", "cannot read the image (empty)");
  index_ = next_;
  next_ += step_;
  return true;
}

Undistortion::Undistortion(const vpCameraParameters &cam, unsigned width, unsigned height) {
  vpImageTools::initUndistortMap(cam, width, height, map_u_, map_v_, map_du_, map_dv_);
}

void Undistortion::apply(vpImage<unsigned char> &I) {
  vpImageTools::undistort(I, map_u_, map_v_, map_du_, map_dv_, scratch_);
  std::swap(I, scratch_);
}

}  // namespace primservo
