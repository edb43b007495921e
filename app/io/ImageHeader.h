#pragma once
// The width and height an image file announces in its header (PNG, PGM/PPM,
// JPEG), read without decoding it: a frame of the wrong size, or one whose
// header announces 100000 x 100000 pixels, is refused before any allocation.

#include <optional>
#include <string>

namespace primservo {

struct ImageSize {
  unsigned long width = 0, height = 0;
};

/// The size in the header of `path`; nullopt when the format is not one of
/// these or the header cannot be read (the decoder then says what is wrong).
std::optional<ImageSize> readImageHeaderSize(const std::string &path);

}  // namespace primservo
