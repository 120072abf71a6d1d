// netrec-plan --plot: the PNG is written by scripts/plot_profile.py with the project's Python
// (NETREC_PYTHON, set by CTest). Label integration: it starts matplotlib.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

TEST(PlanPlot, WritesAPng) {
  const char* bin = std::getenv("NETREC_BIN");
  const char* py = std::getenv("NETREC_PYTHON");
  if (bin == nullptr || py == nullptr || !std::filesystem::exists(py)) GTEST_SKIP() << "NETREC_BIN / NETREC_PYTHON missing";
  const std::string png = std::string(NETREC_BINARY_DIR) + "/test_plan_plot.png";
  std::filesystem::remove(png);
  const std::string cmd = std::string(bin) + "/netrec-plan --aircraft-speed 15 --net-speed 7 --duration 12 --catch-point 100 --plot " +
                          png + " > /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  std::ifstream f(png, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  // A failing plot is a usage/input error (exit 2), e.g. an unwritable path.
  const std::string bad = std::string(bin) + "/netrec-plan --duration 12 --end 40,7,0,0 --plot /nonexistent/dir/x.png > /dev/null 2>&1";
  const int s2 = std::system(bad.c_str());
  ASSERT_TRUE(WIFEXITED(s2));
  EXPECT_EQ(WEXITSTATUS(s2), 2);
}
