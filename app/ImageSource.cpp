#include "ImageSource.h"
#include "ImageFiles.h"

#include <visp3/core/vpImageTools.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include <visp3/core/vpException.h>

#include "Task.h"

namespace primservo {
namespace {

namespace fs = std::filesystem;

const char *const kKey = "--images";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// A printf pattern split around its single integer conversion: prefix, suffix.
struct Pattern {
  std::string prefix, suffix;
};

/// Splits "image.%04d.png" into ("image.", ".png"); false when the file name
/// holds no integer conversion (or more than one).
bool splitPattern(const std::string &name, Pattern &pattern) {
  const auto percent = name.find('%');
  if (percent == std::string::npos) return false;
  size_t k = percent + 1;
  while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
  if (k >= name.size() || (name[k] != 'd' && name[k] != 'i' && name[k] != 'u')) return false;
  pattern.prefix = name.substr(0, percent);
  pattern.suffix = name.substr(k + 1);
  return pattern.suffix.find('%') == std::string::npos;
}

/// Holds back what libraries print on stderr (libpng's "Read Error",
/// GStreamer's warnings) while a frame is read: a bad frame becomes one
/// error line that quotes them, a good one prints nothing.
class StderrCapture {
 public:
  StderrCapture() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
  }
  ~StderrCapture() { restore(); }
  /// Restores stderr and returns the first non-empty line printed meanwhile.
  std::string restore() {
    if (saved_ < 0) return text_;
    std::fflush(stderr);
    std::cerr.flush();
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
    std::rewind(file_);
    char line[512];
    while (text_.empty() && std::fgets(line, sizeof line, file_)) {
      text_ = line;
      while (!text_.empty() && std::isspace(static_cast<unsigned char>(text_.back()))) text_.pop_back();
    }
    std::fclose(file_);
    file_ = nullptr;
    return text_;
  }

 private:
  std::FILE *file_ = nullptr;
  int saved_ = -1;
  std::string text_;
};

std::string withDetail(const std::string &message, const std::string &printed) {
  return printed.empty() ? message : message + "; the library said: " + printed;
}

}  // namespace

bool isVideoFile(const std::string &images) {
  static const char *const extensions[] = {".avi", ".mp4", ".mov", ".mkv", ".mpg", ".mpeg", ".ogv",
                                           ".webm", ".wmv", ".m4v", ".flv", ".mts"};
  const std::string ext = lower(fs::path(images).extension().string());
  return std::find(std::begin(extensions), std::end(extensions), ext) != std::end(extensions) &&
         images.find('%') == std::string::npos;
}

struct ImageSource::Video {
  std::unique_ptr<VideoInput> reader{imageFiles().new_video_input()};
  bool first_pending = true;  ///< open() already read the first frame
  vpImage<unsigned char> first_frame;
};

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

std::string ImageSource::fileOf(long index) const {
  std::vector<char> name(options_.images.size() + 32);
  std::snprintf(name.data(), name.size(), options_.images.c_str(), static_cast<int>(index));
  return name.data();
}

std::string ImageSource::frameName() const { return isVideo() ? options_.images : fileOf(index_); }

void ImageSource::openPattern() {
  const fs::path path(options_.images);
  Pattern pattern;
  if (!splitPattern(path.filename().string(), pattern))
    throw ConfigError(options_.images, kKey,
                      "expected a printf pattern with one integer conversion (image.%04d.png) or a video file");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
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
  next_ = first_;
}

void ImageSource::openVideo() {
  if (!fs::is_regular_file(options_.images)) throw ConfigError(options_.images, kKey, "no such video file");
  video_ = std::make_unique<Video>();
  VideoInput &reader = *video_->reader;
  StderrCapture capture;
  try {
    reader.open(options_.images, options_.first, options_.last, step_, video_->first_frame);
    first_ = reader.firstIndex();
    last_ = reader.lastIndex();
  } catch (const vpException &e) {
    capture.restore();
    throw ConfigError(options_.images, kKey, "cannot read the video (" + e.getStringMessage() + ")");
  }
  capture.restore();
  if (video_->first_frame.getSize() == 0) throw ConfigError(options_.images, kKey, "the video has no frame");
  next_ = first_;
}

bool ImageSource::next(vpImage<unsigned char> &I) {
  if (video_) {
    if (video_->first_pending) {
      video_->first_pending = false;
      I = video_->first_frame;
      index_ = first_;
      next_ = first_ + step_;
      return true;
    }
    if (next_ > last_ || video_->reader->end()) return false;
    StderrCapture capture;
    try {
      video_->reader->acquire(I);
    } catch (const vpException &e) {
      const std::string printed = capture.restore();
      throw ConfigError(options_.images, kKey,
                        withDetail("cannot read frame " + std::to_string(next_) + " (" + e.getStringMessage() + ")",
                                   printed));
    }
    capture.restore();
    if (I.getSize() == 0) return false;  // the container announced more frames than it holds
    index_ = next_;
    next_ += step_;
    return true;
  }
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
