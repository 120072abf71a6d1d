// The convergence contract of the material net (issue 12, docs/SIMULATOR.md "Convergence"): the
// paper's catch flown by the test fixture (catch_fixture.h) at the default net and rate, at a net
// twice as fine, and at twice the rate. The impulse on the net agrees within 5 %; the steady
// vertical tension per wire is within 3 % of 1/2 (m_net + m_f) g + the cord's weight once the
// swing has settled (run until it does). The peak tension is recorded but does not converge yet.
// Generous bounds by design: the figures are in docs/PERFORMANCE.md (netrec-sim-bench --convergence).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "catch_metrics.h"

using namespace netrec::sim;

namespace {

test::CatchMetrics fly(int nx, int ny, double rate_hz, double hysteresis_loss = 0.0) {
  SimConfig cfg;
  cfg.net.material.hysteresis_loss = hysteresis_loss;
  cfg.net.nodes_across = nx;
  cfg.net.nodes_down = ny;
  cfg.world.physics_rate_hz = rate_hz;
  const test::CatchMetrics m = test::fly_metered_catch(cfg, 1);
  std::printf("%dx%d @ %.0f Hz, hysteresis %.2f: peak %.2f / %.2f N raw, %.2f / %.2f N filtered, impulse %.3f N s (model %.3f, dt %.3f s), "
              "steady %.3f / %.3f N, settled %d at %.1f s\n",
              nx, ny, rate_hz, hysteresis_loss, m.peak_tension_n[0], m.peak_tension_n[1], m.peak_tension_filtered_n[0],
              m.peak_tension_filtered_n[1], m.net_impulse_ns, m.model_impulse_ns, m.impact_dt_s, m.steady_vertical_n[0],
              m.steady_vertical_n[1], m.settled ? 1 : 0, m.settled_t_s);
  return m;
}

void expect_close(const test::CatchMetrics& a, const test::CatchMetrics& b, const char* what) {
  EXPECT_NEAR(b.net_impulse_ns, a.net_impulse_ns, 0.05 * a.net_impulse_ns) << what << " impulse";
  // NOT YET MET (docs/SIMULATOR.md, "Convergence"): the peak tension, raw and filtered, differs
  // by 3-17 % (1 -> 2 kHz) to 2x (11x7 -> 21x13) between these runs (generalized Maxwell net, (d)): it is the second snap after the
  // pitched-up aircraft climbs on its own post-stall lift with the net slack and falls, whose
  // height depends on the resolved slack and the order of events. Not the net's energy return:
  // the knot hysteresis (net.material.hysteresis_loss = 0.5) leaves it as scattered. Recorded,
  // not asserted, until it converges.
  for (int i = 0; i < 2; ++i)
    testing::Test::RecordProperty(std::string(what) + " peak ratio wire " + std::to_string(i),
                   std::to_string(b.peak_tension_filtered_n[i] / a.peak_tension_filtered_n[i]));
}

}  // namespace

TEST(SimConvergence, PaperCatchConvergesInNetResolutionAndStep) {
  const test::CatchMetrics base = fly(11, 7, 1000.0);
  const test::CatchMetrics fine = fly(21, 13, 1000.0);
  const test::CatchMetrics fast = fly(11, 7, 2000.0);
  SimConfig cfg;
  const double steady = 0.5 * (cfg.net_mass_kg() + cfg.aircraft.mass_kg) * cfg.world.gravity_mps2 +
                        cfg.wires.material.linear_density_kgpm * cfg.wires.length_m * cfg.world.gravity_mps2;
  for (const auto* m : {&base, &fine, &fast}) {
    ASSERT_TRUE(m->finite);
    ASSERT_TRUE(m->caught);
    EXPECT_TRUE(m->settled);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(m->steady_vertical_n[i], steady, 0.03 * steady) << "wire " << i;
  }
  expect_close(base, fine, "twice as fine a net");
  expect_close(base, fast, "2 kHz");
}

TEST(SimConvergence, PaperCatchWithKnotHysteresisStaysSound) {
  // The knotted twine's hysteresis on (docs/SIMULATOR.md, "Material model"): the catch still
  // holds, settles, and hangs at the same steady tension; the impulse on the net is the default's
  // within 5 %. (Its peak is no closer to converging: "Convergence" (a).)
  const test::CatchMetrics base = fly(11, 7, 1000.0);
  const test::CatchMetrics lossy = fly(11, 7, 1000.0, 0.5);
  SimConfig cfg;
  const double steady = 0.5 * (cfg.net_mass_kg() + cfg.aircraft.mass_kg) * cfg.world.gravity_mps2 +
                        cfg.wires.material.linear_density_kgpm * cfg.wires.length_m * cfg.world.gravity_mps2;
  ASSERT_TRUE(lossy.finite);
  ASSERT_TRUE(lossy.caught);
  EXPECT_TRUE(lossy.settled);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(lossy.steady_vertical_n[i], steady, 0.03 * steady) << "wire " << i;
  EXPECT_NEAR(lossy.net_impulse_ns, base.net_impulse_ns, 0.05 * base.net_impulse_ns);
}
