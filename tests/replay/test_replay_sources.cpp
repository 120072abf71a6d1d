// Replay inputs other than our own logs, through the binaries: an ArduPilot DataFlash flight log
// (the fixed-wing's states) into netrec-controller and netrec-replay; bad inputs exit 2.
#include <gtest/gtest.h>

#include "../hil/hil_test_util.h"

using namespace hiltest;

namespace {
std::string dataflash() {
  const char* root = std::getenv("NETREC_TEST_DATA");
  if (!root) return {};
  const auto p = fs::path(root) / "dataflash/pymavlink_test.BIN";
  return fs::exists(p) ? p.string() : std::string{};
}
}  // namespace

TEST(ReplaySources, DataFlashFlightLogIntoTheController) {
  const auto df = dataflash();
  if (df.empty()) GTEST_SKIP() << "missing $NETREC_TEST_DATA/dataflash/pymavlink_test.BIN";
  const auto d = temp_dir("replay_dataflash");
  ASSERT_EQ(sh(bin("netrec-controller") + " --config " + scenario("paper-nominal.toml") + " --source 'dataflash:" + df +
               "?vehicle=0' --no-publish --log " + (d / "out.lcmlog").string() + " --json -q > " + (d / "ctl.json").string()),
            0);
  const auto j = nlohmann::json::parse(slurp(d / "ctl.json"));
  EXPECT_EQ(j["inputs"].get<int>(), 23);  // one vehicle state per POS message
  EXPECT_GT(j["ticks"].get<int>(), 50);   // ~1 s of log at 100 Hz
  // Multirotor inputs are missing, so the supervisor never leaves INIT (no authority).
  EXPECT_EQ(j["final_state"], "INIT");
  // netrec-replay accepts the same URL; nothing recorded to compare against -> exit 0.
  EXPECT_EQ(sh(bin("netrec-replay") + " 'dataflash:" + df + "?vehicle=0' --config " + scenario("paper-nominal.toml") + " --out " +
               (d / "replay.lcmlog").string() + " 2>/dev/null"),
            0);
}

TEST(ReplaySources, BadInputsAreUsageErrors) {
  const auto d = temp_dir("replay_bad");
  EXPECT_EQ(sh(bin("netrec-replay") + " bogus://x --out " + (d / "x.lcmlog").string() + " 2>/dev/null"), 2);
  EXPECT_EQ(sh(bin("netrec-replay") + " " + d.string() + " 2>/dev/null"), 2);  // no run.lcmlog
  EXPECT_EQ(sh(bin("netrec-controller") + " --source lcmlog:/nonexistent.lcmlog --no-publish 2>/dev/null"), 2);
}
