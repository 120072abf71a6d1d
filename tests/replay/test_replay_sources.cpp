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

TEST(ReplaySources, RawCandumpAndUbxFilesOfARunGoThroughTheDrivers) {
  // The run's raw traffic (can.log, gnss_*.ubx) replayed through the tension and GNSS drivers
  // gives exactly the samples the run's own pipeline produced.
  const auto d = temp_dir("replay_raw");
  const auto s = run("paper-nominal.toml", d, 1);
  const std::string cal = "?cal1=" + (d / "cal_wire1.json").string() + "&cal2=" + (d / "cal_wire2.json").string();
  std::string cmd = bin("netrec-controller") + " --config " + (d / "scenario.toml").string() + " --source 'candump:" +
                    (d / "can.log").string() + cal + "'";
  const char* veh[3] = {"fw", "mr1", "mr2"};
  for (int v = 0; v < 3; ++v) cmd += " --source 'ubx:" + (d / ("gnss_" + std::string(veh[v]) + ".ubx")).string() + "?vehicle=" + std::to_string(v) + "'";
  cmd += " --no-publish --json -q > " + (d / "ctl.json").string();
  ASSERT_EQ(sh(cmd), 0);
  const auto j = nlohmann::json::parse(slurp(d / "ctl.json"));
  EXPECT_EQ(j["inputs"].get<int>(), s["pipeline"]["tension_samples"].get<int>() + s["pipeline"]["gnss_fixes"].get<int>());
  EXPECT_EQ(j["source_errors"].get<int>(), 0);
}
