// A run stopped by SIGTERM (or killed by SIGKILL) leaves logs that replay up to the last whole
// record. The test waits for the run's own output (the LCM log growing), never for wall time.
#include <gtest/gtest.h>

#include <csignal>
#include <sys/wait.h>
#include <thread>

#include "hil_test_util.h"
#include "netrec/lcmlog/lcm_log_parser.h"

using namespace hiltest;

namespace {
void kill_midway(const fs::path& out, int sig) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string b = bin("netrec-hil"), s = scenario("paper-nominal.toml"), o = out.string();
    ::execl(b.c_str(), b.c_str(), "run", s.c_str(), "--out", o.c_str(), "--no-snapshots", "-q", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Until a few MB of log exist (a third of the run), then the signal.
  const auto log = out / "run.lcmlog";
  int status = 0;
  for (;;) {
    std::error_code ec;
    if (fs::exists(log, ec) && fs::file_size(log, ec) > 3'000'000) break;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "run ended before the signal";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, sig);
  ::waitpid(pid, &status, 0);
}
}  // namespace

TEST(HilSignal, SigtermLeavesReplayableLogsAndASummary) {
  const auto d = temp_dir("hil_sigterm");
  kill_midway(d, SIGTERM);
  const auto f = netrec::lcmlog::read_lcm_log((d / "run.lcmlog").string());
  EXPECT_FALSE(f.stats.truncated);
  EXPECT_GT(f.events.size(), 1000u);
  const auto j = nlohmann::json::parse(slurp(d / "summary.json"));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_LT(j["sim_time_s"].get<double>(), 26.0);
  EXPECT_EQ(sh(bin("netrec-replay") + " " + d.string() + " --tolerance 0 2>/dev/null"), 0);
}

TEST(HilSignal, SigkillLeavesLogsThatReplayUpToTheLastWholeRecord) {
  const auto d = temp_dir("hil_sigkill");
  kill_midway(d, SIGKILL);
  const auto f = netrec::lcmlog::read_lcm_log((d / "run.lcmlog").string());
  EXPECT_GT(f.events.size(), 1000u);
  EXPECT_EQ(f.stats.skipped_bytes, 0u);
  // Whatever the kill cut, the whole records replay exactly.
  EXPECT_EQ(sh(bin("netrec-replay") + " " + d.string() + " --config " + scenario("paper-nominal.toml") +
               " --tolerance 0 2>/dev/null"),
            0);
}
