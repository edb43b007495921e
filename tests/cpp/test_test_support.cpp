// The test support itself: every test process has a temp folder of its own
// (support_unique_tmpdir.cpp), so that checkouts tested at once and ctest -j
// never write each other's files.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace {

TEST(TestSupport, EveryTestProcessHasATempFolderOfItsOwn) {
  const std::string dir = ::testing::TempDir();
  const std::string shared = (std::filesystem::temp_directory_path() / "primservo_test_").string();
  EXPECT_EQ(dir.rfind(shared, 0), 0u) << dir;  // not the shared /tmp/
  EXPECT_TRUE(std::filesystem::is_directory(dir)) << dir;
  EXPECT_EQ(dir.back(), '/');
}

}  // namespace
