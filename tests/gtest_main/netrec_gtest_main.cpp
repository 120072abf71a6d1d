// main() of every netrec GoogleTest binary. Same as gtest_main, except that a run in which
// nothing passed and something was skipped (GTEST_SKIP, e.g. third-party data absent) exits 77,
// which CTest reports as "Skipped" (SKIP_RETURN_CODE 77). A failure always exits 1: skip is
// decided from the result, never from matching the output, so a failing test is never hidden.
#include <gtest/gtest.h>

#include <cstdio>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  const testing::UnitTest& u = *testing::UnitTest::GetInstance();
  if (rc == 0 && u.successful_test_count() == 0 && u.skipped_test_count() > 0) {
    std::printf("netrec: all %d test case(s) skipped (reasons above) -> exit 77 (CTest: Skipped)\n",
                u.skipped_test_count());
    return 77;
  }
  return rc;
}
