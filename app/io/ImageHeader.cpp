#include "ImageHeader.h"

#include <cctype>
#include <fstream>
#include <vector>

namespace primservo {
namespace {

unsigned long bigEndian(const unsigned char *p, int bytes) {
  unsigned long value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

std::optional<ImageSize> pngSize(std::ifstream &file) {
  unsigned char header[24];
  if (!file.read(reinterpret_cast<char *>(header), sizeof header)) return std::nullopt;
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i)
    if (header[i] != signature[i]) return std::nullopt;
  if (header[12] != 'I' || header[13] != 'H' || header[14] != 'D' || header[15] != 'R') return std::nullopt;
  return ImageSize{bigEndian(header + 16, 4), bigEndian(header + 20, 4)};
}

/// P2/P3/P5/P6: magic, then width and height as text, comments allowed.
std::optional<ImageSize> pnmSize(std::ifstream &file) {
  char magic[2];
  if (!file.read(magic, 2) || magic[0] != 'P' || (magic[1] != '2' && magic[1] != '3' && magic[1] != '5' && magic[1] != '6'))
    return std::nullopt;
  unsigned long values[2];
  for (unsigned long &value : values) {
    int c = file.get();
    while (c != EOF && (std::isspace(c) || c == '#')) {
      if (c == '#')
        while (c != EOF && c != '\n') c = file.get();
      c = file.get();
    }
    if (!std::isdigit(c)) return std::nullopt;
    value = 0;
    for (int digits = 0; c != EOF && std::isdigit(c); c = file.get())
      if (++digits > 10) return ImageSize{~0ul, ~0ul};  // absurd either way
      else value = value * 10 + static_cast<unsigned long>(c - '0');
  }
  return ImageSize{values[0], values[1]};
}

/// JPEG: the first start-of-frame marker (SOF0..SOF15 but DHT, JPG, DAC).
std::optional<ImageSize> jpegSize(std::ifstream &file) {
  unsigned char soi[2];
  if (!file.read(reinterpret_cast<char *>(soi), 2) || soi[0] != 0xff || soi[1] != 0xd8) return std::nullopt;
  for (int segments = 0; segments < 1000; ++segments) {
    unsigned char marker[4];
    if (!file.read(reinterpret_cast<char *>(marker), 4) || marker[0] != 0xff) return std::nullopt;
    const unsigned length = static_cast<unsigned>(bigEndian(marker + 2, 2));
    const unsigned char type = marker[1];
    if (type >= 0xc0 && type <= 0xcf && type != 0xc4 && type != 0xc8 && type != 0xcc) {
      unsigned char frame[5];
      if (!file.read(reinterpret_cast<char *>(frame), 5)) return std::nullopt;
      return ImageSize{bigEndian(frame + 3, 2), bigEndian(frame + 1, 2)};
    }
    if (length < 2) return std::nullopt;
    file.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageSize> readImageHeaderSize(const std::string &path) {
  for (auto reader : {pngSize, pnmSize, jpegSize}) {
    std::ifstream file(path, std::ios::binary);
    if (!file) return std::nullopt;
    if (auto size = reader(file)) return size;
  }
  return std::nullopt;
}

}  // namespace primservo
