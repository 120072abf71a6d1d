// The convergence contract of the material net (issue 12, docs/SIMULATOR.md "Convergence"): the
// paper's catch flown by the test fixture (catch_fixture.h) at the default net and rate, at a net
// twice as fine, and at twice the rate. The impulse on the net agrees within 5 %; the steady
// vertical tension per wire is within 3 % of 1/2 (m_net + m_f) g + the cord's weight once the
// swing has settled (run until it does); the arrest's peak (the first snap: both wires' sum and
// the larger wire, the mean over four offsets of the approach) agrees within 5 % between 1 and
// 2 kHz on the 21x13 net (Convergence (e), (i)).
// The whole run's peak is recorded, not asserted: one catch's is chaotic (a 1 nm offset of the
// approach moved it by up to 18 %, Convergence (e)); its distribution over seeds is what converges
// (Convergence (i), hil/campaigns/peak-distribution*.toml).
// Generous bounds by design: the figures are in docs/PERFORMANCE.md (netrec-sim-bench --convergence).
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <cstdio>
#include <string>

#include "catch_metrics.h"

using namespace netrec::sim;

namespace {

test::CatchMetrics fly(int nx, int ny, double rate_hz, double hysteresis_loss = 0.0, double offset_m = 0.0) {
  SimConfig cfg;
  cfg.aircraft.start_ned_m[1] += offset_m;  // sideways, across the runway
  cfg.net.material.hysteresis_loss = hysteresis_loss;
  cfg.net.nodes_across = nx;
  cfg.net.nodes_down = ny;
  cfg.world.physics_rate_hz = rate_hz;
  const test::CatchMetrics m = test::fly_metered_catch(cfg, 1);
  if (offset_m != 0.0) std::printf("offset %g m: ", offset_m);
  std::printf("%dx%d @ %.0f Hz, hysteresis %.2f: peak %.2f / %.2f N raw, %.2f / %.2f N filtered, arrest %.2f / %.2f N raw, "
              "%.2f / %.2f N filtered, impulse %.3f N s (model %.3f, dt %.3f s), taut after %.3f m, steady %.3f / %.3f N, settled %d at %.1f s\n",
              nx, ny, rate_hz, hysteresis_loss, m.peak_tension_n[0], m.peak_tension_n[1], m.peak_tension_filtered_n[0],
              m.peak_tension_filtered_n[1], m.arrest_peak_tension_n[0], m.arrest_peak_tension_n[1],
              m.arrest_peak_tension_filtered_n[0], m.arrest_peak_tension_filtered_n[1], m.net_impulse_ns, m.model_impulse_ns,
              m.impact_dt_s, m.taut_reach_m, m.steady_vertical_n[0], m.steady_vertical_n[1], m.settled ? 1 : 0, m.settled_t_s);
  std::printf("  rests across the formation (1 = under multirotor 1): aircraft %.3f, net %.3f\n", m.aircraft_share_mr1, m.net_share_mr1);
  return m;
}

void expect_close(const test::CatchMetrics& a, const test::CatchMetrics& b, const char* what) {
  EXPECT_NEAR(b.net_impulse_ns, a.net_impulse_ns, 0.05 * a.net_impulse_ns) << what << " impulse";
  // NOT ASSERTED: the net's reach before it goes taut. A hook holds the caught point of its
  // triangle (barycentric weights), which binds the whole triangle to it, so the coarse net goes
  // taut early: 11x7 after 3.054 m, 21x13 after 3.304 m (-7.6 %; docs/SIMULATOR.md
  // "Convergence" (j), with the hook models tried against it). Nor in the step: one catch's
  // reach is chaotic too (the sanitizer build's bits: 11x7 2.871 m at 1 kHz, 3.251 m at 2 kHz;
  // release 3.054 / 3.114 m). Recorded.
  testing::Test::RecordProperty(std::string(what) + " reach ratio", std::to_string(b.taut_reach_m / a.taut_reach_m));
  // NOT ASSERTED (docs/SIMULATOR.md, "Convergence" (e), (i)): the whole run's peak of one catch.
  // With the snag points it is mostly the arrest's, and its distribution over seeds converges
  // from 21x13 up; one catch's stays chaotic (a later snap can top the arrest: 21x13 at 2 kHz,
  // 244.0 N against the arrest's 225.1 N, wire 1). Recorded.
  for (int i = 0; i < 2; ++i)
    testing::Test::RecordProperty(std::string(what) + " peak ratio wire " + std::to_string(i),
                   std::to_string(b.peak_tension_filtered_n[i] / a.peak_tension_filtered_n[i]));
}

// The arrest's load, raw and filtered: the sum over both wires and the larger wire's, within 5 %.
// Not each wire's: how a symmetric catch splits the load between the wires is where its chaos
// shows (the sanitizer build's bits put 247 / 227 N at 1 kHz and 224 / 251 N at 2 kHz on the
// wires, the same 474 N in sum; docs/SIMULATOR.md "Convergence" (e), the lean of the fine nets).
void expect_same_arrest(const test::CatchMetrics& a, const test::CatchMetrics& b, const char* what) {
  const auto check = [what](const double (&pa)[2], const double (&pb)[2], const char* kind) {
    ASSERT_GT(std::min(pa[0], pa[1]), 0.0) << what;
    EXPECT_NEAR(pb[0] + pb[1], pa[0] + pa[1], 0.05 * (pa[0] + pa[1])) << what << ": arrest peak, " << kind << ", both wires";
    EXPECT_NEAR(std::max(pb[0], pb[1]), std::max(pa[0], pa[1]), 0.05 * std::max(pa[0], pa[1]))
        << what << ": arrest peak, " << kind << ", the larger wire";
    for (int i = 0; i < 2; ++i)
      testing::Test::RecordProperty(std::string(what) + " arrest " + kind + " ratio wire " + std::to_string(i),
                                    std::to_string(pb[i] / pa[i]));
  };
  check(a.arrest_peak_tension_n, b.arrest_peak_tension_n, "raw");
  check(a.arrest_peak_tension_filtered_n, b.arrest_peak_tension_filtered_n, "filtered");
}

// The statics of the hung net: the wires carry the whole weight, and share the aircraft's by the
// lever rule of where it came to rest across the formation (a catch can leave it off centre: the
// sanitizer build's bits, a different chaotic history, left it 0.15 m toward multirotor 2 at 11x7,
// 17.19 / 18.90 N). Centred, both are the paper's 18.03 N (+ the cord).
void expect_hangs_by_the_lever_rule(const test::CatchMetrics& m) {
  const SimConfig cfg;
  const double g = cfg.world.gravity_mps2;
  const double cord_n = cfg.wires.material.linear_density_kgpm * cfg.wires.length_m * g;
  const double steady = 0.5 * (cfg.net_mass_kg() + cfg.aircraft.mass_kg) * g + cord_n;
  EXPECT_NEAR(m.steady_vertical_n[0] + m.steady_vertical_n[1], 2 * steady, 0.02 * steady);
  const double share[2] = {m.aircraft_share_mr1, 1.0 - m.aircraft_share_mr1};
  const double net_share[2] = {m.net_share_mr1, 1.0 - m.net_share_mr1};
  for (int i = 0; i < 2; ++i) {
    const double lever = net_share[i] * cfg.net_mass_kg() * g + share[i] * cfg.aircraft.mass_kg * g + cord_n;
    EXPECT_NEAR(m.steady_vertical_n[i], lever, 0.03 * steady)
        << "wire " << i << ", aircraft share " << share[i] << ", net share " << net_share[i];
  }
}

}  // namespace

TEST(SimConvergence, PaperCatchConvergesInNetResolutionAndStep) {
  const test::CatchMetrics base = fly(11, 7, 1000.0);
  const test::CatchMetrics fine = fly(21, 13, 1000.0);
  const test::CatchMetrics fast = fly(11, 7, 2000.0);
  for (const auto* m : {&base, &fine, &fast}) {
    ASSERT_TRUE(m->finite);
    ASSERT_TRUE(m->caught);
    EXPECT_TRUE(m->settled);
    expect_hangs_by_the_lever_rule(*m);
  }
  expect_close(base, fine, "twice as fine a net");
  expect_close(base, fast, "2 kHz");
}

TEST(SimConvergence, ArrestPeakConvergesInTheStepFrom21x13) {
  // The first snap, from the first hook to the aircraft's first rest relative to the formation
  // (catch_metrics.h), on 21x13, 1 vs 2 kHz within 5 % (both wires' sum and the larger wire,
  // expect_same_arrest), raw and after the load cell's filter. As
  // the mean over four offsets of the approach (0, 1 nm, 1 um, 1 mm): with the snag points one
  // catch's arrest moves by +-3 % over them in the release build (Convergence (i)), and another
  // build's bits (the sanitizer's) are another such offset — one catch there read 248.6 N where
  // the release build reads 222.0 N. The mean is what the step must not move.
  // (At 11x7 it is not converged in the resolution: Convergence (e), (i).)
  const double offsets_m[] = {0.0, 1e-9, 1e-6, 1e-3};
  const double share = 1.0 / static_cast<double>(std::size(offsets_m));
  test::CatchMetrics slow_mean, fast_mean;
  for (double dy : offsets_m) {
    const test::CatchMetrics slow = fly(21, 13, 1000.0, 0.0, dy);
    const test::CatchMetrics fast = fly(21, 13, 2000.0, 0.0, dy);
    ASSERT_TRUE(slow.caught && fast.caught) << dy;
    EXPECT_GT(slow.arrest_end_s, 0.2) << dy;  // the arrest ended (the aircraft came to rest) well after the hook
    expect_close(slow, fast, "21x13, 2 kHz");
    for (int i = 0; i < 2; ++i) {
      slow_mean.arrest_peak_tension_n[i] += share * slow.arrest_peak_tension_n[i];
      slow_mean.arrest_peak_tension_filtered_n[i] += share * slow.arrest_peak_tension_filtered_n[i];
      fast_mean.arrest_peak_tension_n[i] += share * fast.arrest_peak_tension_n[i];
      fast_mean.arrest_peak_tension_filtered_n[i] += share * fast.arrest_peak_tension_filtered_n[i];
    }
  }
  std::printf("21x13 arrest, mean over the offsets: %.2f / %.2f N at 1 kHz, %.2f / %.2f N at 2 kHz\n",
              slow_mean.arrest_peak_tension_n[0], slow_mean.arrest_peak_tension_n[1], fast_mean.arrest_peak_tension_n[0],
              fast_mean.arrest_peak_tension_n[1]);
  expect_same_arrest(slow_mean, fast_mean, "21x13, 1 vs 2 kHz, mean over the offsets");
}

TEST(SimConvergence, PaperCatchWithKnotHysteresisStaysSound) {
  // The knotted twine's hysteresis on (docs/SIMULATOR.md, "Material model"): the catch still
  // holds, settles, and hangs at the same steady tension; the impulse on the net is the default's
  // within 5 %. (Its peak is no closer to converging: "Convergence" (a).) The wires carry the
  // whole weight; how they split it is not asserted: the knots' friction holds the hung net in a
  // state that depends on its history (corners at unequal heights under the top edge's inward
  // pull), which the lever rule of the CoMs does not see. Measured: 18.64 / 17.39 N with the
  // aircraft at 0.503 and the net at 0.521 across (release build), 19.12 / 16.90 N at 0.513 / 0.503
  // (the sanitizer build's history). Recorded.
  const test::CatchMetrics base = fly(11, 7, 1000.0);
  const test::CatchMetrics lossy = fly(11, 7, 1000.0, 0.5);
  ASSERT_TRUE(lossy.finite);
  ASSERT_TRUE(lossy.caught);
  EXPECT_TRUE(lossy.settled);
  const SimConfig cfg;
  const double g = cfg.world.gravity_mps2;
  const double weight_n = (cfg.net_mass_kg() + cfg.aircraft.mass_kg) * g + 2 * cfg.wires.material.linear_density_kgpm * cfg.wires.length_m * g;
  EXPECT_NEAR(lossy.steady_vertical_n[0] + lossy.steady_vertical_n[1], weight_n, 0.01 * weight_n);
  for (int i = 0; i < 2; ++i)
    testing::Test::RecordProperty("lossy steady vertical wire " + std::to_string(i), std::to_string(lossy.steady_vertical_n[i]));
  EXPECT_NEAR(lossy.net_impulse_ns, base.net_impulse_ns, 0.05 * base.net_impulse_ns);
}
