// Every test process writes into a temp folder of its own: ::testing::TempDir()
// is $TEST_TMPDIR when it is set, and the tests name their files (task files,
// camera XML, run folders) after the test, not after the checkout or the
// process. Two checkouts tested at once, or ctest -j running two tests of the
// same file, would otherwise write the same /tmp paths.

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace {

struct UniqueTestTmpdir {
  std::string path;
  UniqueTestTmpdir() {
    std::string templ = (std::filesystem::temp_directory_path() / "primservo_test_XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) return;  // keep gtest's default
    path = templ;
    ::setenv("TEST_TMPDIR", path.c_str(), 1);
  }
  ~UniqueTestTmpdir() {
    std::error_code ignored;
    if (!path.empty()) std::filesystem::remove_all(path, ignored);
  }
};

const UniqueTestTmpdir unique_test_tmpdir;

}  // namespace
