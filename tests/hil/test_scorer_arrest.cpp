// The scorer's arrest fields of summary.json (arrest_peak_tension_n, arrest_end_s; the window is
// sim::ArrestWindow's, tested in test_sim_unit): measured along the runway the controller flew,
// null without a hook. Fed synthetic truths and controller outputs (no simulator).
#include <gtest/gtest.h>

#include <cmath>

#include "netrec/runner/scorer.h"

using netrec::runner::ScoreConfig;
using netrec::runner::Scorer;

namespace {

// 100 Hz from t = 0.01 to 3 s; the hook at 1 s (when hook); the aircraft flies east at 15 m/s,
// from the hook on slowing by 40 m/s^2 (7.0 m/s, below the formation's 7.02, after 0.2 s), with
// 30 m/s northward on top; the multirotors fly east. Tension 120 N at 1.1 s, a later 300 N snap
// at 2 s, 20 N otherwise. The controller reports the runway turned east (into_wind) from the
// start; the scorer's configured runway points north.
nlohmann::json score(bool hook) {
  Scorer s{ScoreConfig{}};
  for (int k = 1; k <= 300; ++k) {
    netrec::sim::Truth t;
    t.t_s = 0.01 * k;
    const bool hooked = hook && k >= 100;
    t.first_hook_t_s = hooked ? 1.0 : -1.0;
    t.state = hooked ? netrec::sim::CatchState::kCaught : netrec::sim::CatchState::kApproach;
    const double v_mps = hooked ? 15.0 - 40.0 * (t.t_s - 1.0) : 15.0;
    t.aircraft.velocity_ned_mps = {30.0, v_mps, 0.0};
    t.multirotors[0].velocity_ned_mps = {0.0, 6.92, 0.0};
    t.multirotors[1].velocity_ned_mps = {0.0, 7.12, 0.0};
    for (auto& w : t.wires) w.tension_n = k == 110 ? 120.0 : k == 200 ? 300.0 : 20.0;
    s.observe_truth(t);
    netrec::control::ControllerOutputs o;
    o.t_s = t.t_s;
    o.state = netrec::control::SupervisorState::START;
    o.runway_course_rad = M_PI / 2;
    o.runway_ready = true;
    s.observe_controller(o);
  }
  return s.to_json();
}

}  // namespace

TEST(ScorerArrest, MeasuredOnTheRunwayFlown) {
  const nlohmann::json j = score(true);
  ASSERT_TRUE(j["arrest_end_s"].is_number()) << j["arrest_end_s"];
  // The first 100 Hz truth at or below the formation's speed: 1.2 s (7.0 m/s), 0.2 s after the hook
  // (on the north runway the scorer was configured with, the aircraft would never have slowed).
  EXPECT_NEAR(j["arrest_end_s"].get<double>(), 0.2, 1e-9);
  ASSERT_TRUE(j["arrest_peak_tension_n"].is_array());
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(j["arrest_peak_tension_n"][i].get<double>(), 120.0) << "wire " << i;
    EXPECT_DOUBLE_EQ(j["peak_tension_n"][i].get<double>(), 300.0) << "wire " << i;  // the later snap
  }
}

TEST(ScorerArrest, NullWithoutAHook) {
  const nlohmann::json j = score(false);
  EXPECT_TRUE(j["arrest_end_s"].is_null());
  EXPECT_TRUE(j["arrest_peak_tension_n"].is_null());
}
