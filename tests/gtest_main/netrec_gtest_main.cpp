// main() of every netrec GoogleTest binary. Same as gtest_main, except:
// - a run in which nothing passed and something was skipped (GTEST_SKIP, e.g. third-party data
//   absent) exits 77, which CTest reports as "Skipped" (SKIP_RETURN_CODE 77). A failure always
//   exits 1: skip is decided from the result, never from matching the output, so a failing test
//   is never hidden;
// - the binary's temporary files go to a folder of its own, removed when the run passed: it is
//   made under the system's temporary directory (TMPDIR or /tmp) and exported as TMPDIR, which
//   std::filesystem::temp_directory_path() and the processes a test starts use. A failed run
//   keeps it and prints where (the evidence). Before this every run left its recordings,
//   bundles and campaign folders in /tmp (2.4 GB over one working session).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace {

class ScratchDir {
 public:
  explicit ScratchDir(const char* argv0) {
    const std::string name = std::filesystem::path(argv0 != nullptr ? argv0 : "test").filename().string();
    std::string tmpl = (std::filesystem::temp_directory_path() / ("netrec-" + name + ".XXXXXX")).string();
    if (::mkdtemp(tmpl.data()) == nullptr) return;  // keep the system's: a test can still run
    path_ = tmpl;
    ::setenv("TMPDIR", path_.c_str(), 1);
  }
  void finish(bool passed) {
    if (path_.empty()) return;
    if (passed) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    } else {
      std::printf("netrec: this run's temporary files are kept in %s\n", path_.c_str());
    }
  }

 private:
  std::string path_;
};

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ScratchDir scratch(argc > 0 ? argv[0] : nullptr);
  const int rc = RUN_ALL_TESTS();
  scratch.finish(rc == 0);
  const testing::UnitTest& u = *testing::UnitTest::GetInstance();
  if (rc == 0 && u.successful_test_count() == 0 && u.skipped_test_count() > 0) {
    std::printf("netrec: all %d test case(s) skipped (reasons above) -> exit 77 (CTest: Skipped)\n",
                u.skipped_test_count());
    return 77;
  }
  return rc;
}
