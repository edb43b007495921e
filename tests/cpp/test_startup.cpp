// Start-up: the executable links only what the loop needs; ViSP's io module
// and OpenCV's codecs and video back-ends (~220 shared libraries) come with
// the image-file plugin, loaded when a run reads or writes image files.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "Subprocess.h"

namespace {

std::string ldd(const std::string &path) {
  std::string text;
  FILE *pipe = popen(("ldd " + path).c_str(), "r");
  char buffer[512];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) text += buffer;
  if (pipe) pclose(pipe);
  return text;
}

TEST(Startup, ExecutableLoadsNoImageFileLibraries) {
  const std::string libraries = ldd(PRIMSERVO_EXECUTABLE);
  ASSERT_NE(libraries.find("libvisp_core"), std::string::npos) << libraries;
  for (const char *heavy : {"libvisp_io", "libvisp_robot", "libvisp_gui", "libopencv_videoio", "libopencv_imgcodecs"})
    EXPECT_EQ(libraries.find(heavy), std::string::npos) << heavy << " is loaded at start-up";
  EXPECT_LT(primservo::testing::lineCount(libraries), 60u) << libraries;
}

TEST(Startup, ThePluginHoldsTheImageFileLibraries) {
  const std::string plugin = std::string(PRIMSERVO_EXECUTABLE).substr(0, std::string(PRIMSERVO_EXECUTABLE).rfind('/')) +
                             "/libprimservo_image_files.so";
  const std::string libraries = ldd(plugin);
  EXPECT_NE(libraries.find("libvisp_io"), std::string::npos) << plugin << ":\n" << libraries;
  EXPECT_NE(libraries.find("libopencv_videoio"), std::string::npos) << plugin;
}

}  // namespace
