// Output comparison: exact match, a perturbed setpoint (error and first divergence), a missing
// tick, and a log cut after the setpoints of a tick but before its SUPERVISOR_STATE marker.
#include <gtest/gtest.h>

#include "netrec/lcmlog/message_bus.h"
#include "netrec/replay/compare.h"
#include "netrec/setpoint_t.hpp"
#include "netrec/supervisor_state_t.hpp"

using namespace netrec;

namespace {
std::vector<lcmlog::LcmLogEvent> make_log(int ticks, double bump_at = -1, double bump = 0.0) {
  std::vector<lcmlog::LcmLogEvent> log;
  for (int k = 1; k <= ticks; ++k) {
    const int64_t t = k * 10000;
    for (int i = 0; i < 2; ++i) {
      setpoint_t sp{};
      sp.header.t_us = t;
      sp.vehicle_id = static_cast<int8_t>(i + 1);
      sp.force_ned_n[2] = -60.0 + 0.01 * k + ((t * 1e-6 >= bump_at && bump_at >= 0 && i == 0) ? bump : 0.0);
      sp.active = true;
      log.push_back({0, t, i == 0 ? "SETPOINT_MR1" : "SETPOINT_MR2", lcmlog::encode(sp), 0});
    }
    supervisor_state_t s{};
    s.header.t_us = t;
    s.state = k > 50 ? 3 : 2;
    s.state_name = k > 50 ? "START" : "APPROACH";
    log.push_back({0, t, "SUPERVISOR_STATE", lcmlog::encode(s), 0});
  }
  return log;
}
}  // namespace

TEST(ReplayCompare, IdenticalLogsMatchExactly) {
  const auto a = make_log(100), b = make_log(100);
  const auto c = replay::compare_outputs(a, b, 0.0);
  EXPECT_TRUE(c.within_tolerance(0.0));
  EXPECT_EQ(c.channels.at("SETPOINT_MR1").compared, 100u);
  EXPECT_EQ(c.channels.at("SETPOINT_MR1").max_abs_error, 0.0);
  EXPECT_FALSE(c.channels.at("SUPERVISOR_STATE").first_divergence_t_us.has_value());
}

TEST(ReplayCompare, PerturbationIsLocatedAndMeasured) {
  const auto a = make_log(100), b = make_log(100, 0.5, 0.25);
  const auto c = replay::compare_outputs(a, b, 1e-6);
  EXPECT_FALSE(c.within_tolerance(1e-6));
  const auto& mr1 = c.channels.at("SETPOINT_MR1");
  EXPECT_NEAR(mr1.max_abs_error, 0.25, 1e-12);
  ASSERT_TRUE(mr1.first_divergence_t_us.has_value());
  EXPECT_EQ(*mr1.first_divergence_t_us, 500000);
  EXPECT_EQ(mr1.mismatches, 51u);
  EXPECT_EQ(c.channels.at("SETPOINT_MR2").mismatches, 0u);
  // Within a looser tolerance the same logs pass.
  EXPECT_TRUE(replay::compare_outputs(a, b, 0.3).within_tolerance(0.3));
}

TEST(ReplayCompare, MissingTicksDiverge) {
  const auto a = make_log(100), b = make_log(90);
  const auto c = replay::compare_outputs(a, b, 0.0);
  EXPECT_FALSE(c.within_tolerance(0.0));
  EXPECT_EQ(c.channels.at("SETPOINT_MR1").missing, 10u);
  EXPECT_EQ(*c.channels.at("SETPOINT_MR1").first_divergence_t_us, 910000);
}

TEST(ReplayCompare, CutLogComparesUpToTheLastWholeTick) {
  auto rec = make_log(100);
  rec.pop_back();  // tick 100 lost its SUPERVISOR_STATE marker (killed while writing)
  const auto rep = make_log(99);
  const auto c = replay::compare_outputs(rec, rep, 0.0);
  EXPECT_TRUE(c.within_tolerance(0.0));
  EXPECT_EQ(c.channels.at("SETPOINT_MR1").compared, 99u);
}

TEST(ReplayCompare, PrefixedReplayChannels) {
  const auto a = make_log(10);
  auto b = make_log(10);
  for (auto& e : b) e.channel = "REPLAY_" + e.channel;
  EXPECT_TRUE(replay::compare_outputs(a, b, 0.0, "REPLAY_").within_tolerance(0.0));
  EXPECT_FALSE(replay::compare_outputs(a, b, 0.0).within_tolerance(0.0));
}
