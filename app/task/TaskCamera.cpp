// The camera section of a task file: inline intrinsics or a ViSP camera XML
// file, every parameter checked against the ranges of the README.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include <visp3/core/vpException.h>
#include <visp3/core/vpXmlParserCamera.h>

#include "TaskSections.h"

namespace primservo {
namespace {

const Range kFocalRange{1, 1e6};          ///< px, py: pixels
const Range kPrincipalRange = Range::symmetric(1e5);  ///< u0, v0: pixels
const Range kDistortionRange = Range::symmetric(2);   ///< kud, kdu
constexpr long kMaxImageSide = 8192;       ///< width, height: pixels

/// Silences std::cout while alive: ViSP's XML parser prints "Found camera with
/// name" there, and stdout is for results only (linkage --json).
class QuietStdout {
 public:
  QuietStdout() : saved_(std::cout.rdbuf(nullptr)) {}
  ~QuietStdout() {
    std::cout.rdbuf(saved_);
    std::cout.clear();
  }

 private:
  std::streambuf *saved_;
};

/// Checks one parameter read from the XML file, naming the file, camera and parameter.
void checkXmlValue(const Reader &r, const std::string &file, const std::string &name, const char *parameter,
                   double value, const Range &range) {
  if (!range.contains(value)) {
    std::ostringstream text;
    text << file << ": camera '" << name << "': " << parameter << " = " << value << " must be in " << range.text();
    r.fail("xml", text.str());
  }
}

/// ViSP refuses a zero focal length with "px = 0" whichever of px or py it
/// was: the file's own values say which.
std::string culpritInXml(const std::string &file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  std::string found;
  for (const char *tag : {"px", "py"}) {
    const std::regex pattern(std::string("<") + tag + ">\\s*([^<]*)</" + tag + ">");
    for (std::sregex_iterator it(xml.begin(), xml.end(), pattern), end; it != end; ++it) {
      const std::string value = (*it)[1].str();
      char *stop = nullptr;
      const double x = std::strtod(value.c_str(), &stop);
      if (!kFocalRange.contains(x)) found += (found.empty() ? "" : ", ") + std::string(tag) + " = " + value;
    }
  }
  return found;
}

CameraSpec readXmlCamera(const Reader &r, const std::string &base_dir) {
  r.onlyKeys({"xml", "name", "width", "height"});
  CameraSpec spec;
  std::filesystem::path file = r.text("xml");
  if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) r.fail("xml", "no such file: " + file.string());
  spec.width = static_cast<unsigned>(r.whole("width", 640, 1, kMaxImageSide));
  spec.height = static_cast<unsigned>(r.whole("height", 480, 1, kMaxImageSide));
  const std::string name = r.text("name", "Camera");
  vpXmlParserCamera parser;
  // Distortion is used when the file has it; ViSP picks the model we ask for.
  for (auto model : {vpCameraParameters::perspectiveProjWithDistortion,
                     vpCameraParameters::perspectiveProjWithoutDistortion}) {
    int status = vpXmlParserCamera::SEQUENCE_ERROR;
    try {
      QuietStdout quiet;
      status = parser.parse(spec.cam, file.string(), name, model, spec.width, spec.height);
    } catch (const vpException &e) {
      const std::string culprit = culpritInXml(file.string());
      r.fail("xml", file.string() + ": camera '" + name + "': " +
                        (culprit.empty() ? "invalid parameters (" + e.getStringMessage() + ")"
                                         : culprit + " (px and py must be in " + kFocalRange.text() + ")"));
    }
    if (status != vpXmlParserCamera::SEQUENCE_OK) continue;
    checkXmlValue(r, file.string(), name, "px", spec.cam.get_px(), kFocalRange);
    checkXmlValue(r, file.string(), name, "py", spec.cam.get_py(), kFocalRange);
    checkXmlValue(r, file.string(), name, "u0", spec.cam.get_u0(), kPrincipalRange);
    checkXmlValue(r, file.string(), name, "v0", spec.cam.get_v0(), kPrincipalRange);
    checkXmlValue(r, file.string(), name, "kud", spec.cam.get_kud(), kDistortionRange);
    checkXmlValue(r, file.string(), name, "kdu", spec.cam.get_kdu(), kDistortionRange);
    spec.distorted = model == vpCameraParameters::perspectiveProjWithDistortion &&
                     (spec.cam.get_kud() != 0 || spec.cam.get_kdu() != 0);
    return spec;
  }
  r.fail("name", "camera '" + name + "' of size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                     " not found in " + file.string());
}

}  // namespace

CameraSpec readCamera(const Reader &r, const std::string &base_dir) {
  if (!r.node().IsMap()) r.fail("", "expected a map of camera keys (px, py, u0, v0 or xml, name)");
  if (r.has("xml")) return readXmlCamera(r, base_dir);
  r.onlyKeys({"px", "py", "u0", "v0", "kud", "kdu", "width", "height"});
  CameraSpec spec;
  const double px = r.number("px", kFocalRange), py = r.number("py", kFocalRange);
  const double u0 = r.number("u0", kPrincipalRange), v0 = r.number("v0", kPrincipalRange);
  spec.width = static_cast<unsigned>(r.whole("width", 640, 1, kMaxImageSide));
  spec.height = static_cast<unsigned>(r.whole("height", 480, 1, kMaxImageSide));
  if (r.has("kud") || r.has("kdu")) {
    spec.cam.initPersProjWithDistortion(px, py, u0, v0, r.number("kud", 0.0, kDistortionRange),
                                        r.number("kdu", 0.0, kDistortionRange));
    spec.distorted = true;
  } else {
    spec.cam.initPersProjWithoutDistortion(px, py, u0, v0);
  }
  return spec;
}

}  // namespace primservo
