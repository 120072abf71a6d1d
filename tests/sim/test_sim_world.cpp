// The Bullet world against the paper's physics (§IV-V): hover tension, steady tension after the
// catch (Fig. 10), impact momentum (eq. 21-26), robustness sweep, lockstep determinism.
// Multirotors are flown by the TEST FIXTURE in catch_fixture.h, not the real controller.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "catch_fixture.h"
#include "catch_metrics.h"
#include "netrec/sim/airframe_outline.h"
#include "netrec/sim/world.h"

#ifdef NETREC_SIM_HAVE_SCENE
#include "netrec/sim/scene_export.h"
#include "netrec/render/scene.h"
#endif

using namespace netrec::sim;

namespace {

constexpr int kControlDivider = 10;  // fixture at 100 Hz on the 1 kHz physics

struct Mean {
  double sum = 0;
  int n = 0;
  void add(double v) { sum += v, ++n; }
  double value() const { return n ? sum / n : 0.0; }
};

double vertical_n(const WireTruth& w) { return w.force_ned_n[2]; }  // the wire pulls down (+z, NED)

void run(World& w, test::TestFormationController& ctl, double until_s, bool hover = false) {
  int k = 0;
  while (w.time_s() < until_s - 1e-9) {
    if (k++ % kControlDivider == 0) ctl.update(w, hover);
    w.step();
  }
}

struct CatchResult {
  bool caught = false;
  int hooks = 0;
  double steady_vertical_n[2] = {0, 0};
  double v_common_pred_mps = 0;   // eq. 23 from the state just before the first hook
  double v_common_sim_mps = 0;    // aircraft + net CoM when their relative speed first < 0.5 m/s
  double impact_duration_s = 0;
  double avg_impact_force_n = 0;  // eq. 26 with the measured duration
  double peak_impact_force_n = 0; // aircraft deceleration force, 10 ms windows
  double peak_tension_n = 0;
  bool finite = true;
};

CatchResult fly_catch(SimConfig cfg, std::uint64_t seed, double t_end_s, double max_impact_s = 1.0) {
  World w(cfg, seed);
  test::TestFormationController ctl(cfg, 1.0, 6.0);
  CatchResult r;
  const double mf = cfg.aircraft.mass_kg, mn = cfg.net_mass_kg();
  Vec3 p_before{};
  double v_before_f = 0, v_before_n = 0;
  bool have_before = false, have_common = false;
  double t_hook = -1;
  std::vector<double> vf_hist;  // aircraft along-track velocity after the hook, every step
  Mean vert[2];
  int k = 0;
  while (w.time_s() < t_end_s - 1e-9) {
    if (k++ % kControlDivider == 0) ctl.update(w);
    const Truth before = w.truth();
    w.step();
    const Truth& t = w.truth();
    r.finite &= t.finite;
    r.peak_tension_n = std::max({r.peak_tension_n, t.wires[0].tension_n, t.wires[1].tension_n});
    if (!have_before && t.first_hook_t_s >= 0) {
      // State of the step before the first hook engaged: the "minus" side of eq. 21.
      have_before = true;
      t_hook = t.first_hook_t_s;
      v_before_f = before.aircraft.velocity_ned_mps[0];
      v_before_n = before.net_velocity_ned_mps[0];
      p_before = w.aircraft_net_momentum();
      r.v_common_pred_mps = (mf * v_before_f + mn * v_before_n) / (mf + mn);
    }
    if (have_before && !have_common) {
      vf_hist.push_back(t.aircraft.velocity_ned_mps[0]);
      const double rel = t.aircraft.velocity_ned_mps[0] - t.net_velocity_ned_mps[0];
      if (std::abs(rel) < 0.5 || t.t_s - t_hook >= max_impact_s - 1e-9) {
        have_common = true;
        r.impact_duration_s = t.t_s - t_hook;
        r.v_common_sim_mps = (mf * t.aircraft.velocity_ned_mps[0] + mn * t.net_velocity_ned_mps[0]) / (mf + mn);
        r.avg_impact_force_n = mf * (v_before_f - r.v_common_sim_mps) / std::max(r.impact_duration_s, 1e-3);
        for (std::size_t i = 10; i < vf_hist.size(); ++i)
          r.peak_impact_force_n = std::max(r.peak_impact_force_n, mf * (vf_hist[i - 10] - vf_hist[i]) / 0.010);
      }
    }
    if (t.t_s > t_end_s - 5.0)
      for (int i = 0; i < 2; ++i) vert[i].add(vertical_n(t.wires[i]));
  }
  (void)p_before;
  r.caught = w.truth().state == CatchState::kCaught;
  r.hooks = w.truth().hooks_engaged;
  for (int i = 0; i < 2; ++i) r.steady_vertical_n[i] = vert[i].value();
  return r;
}

}  // namespace

TEST(SimWorld, HoverTensionIsHalfTheNetWeightPerWire) {
  SimConfig cfg;
  cfg.aircraft.enabled = false;
  World w(cfg, 1);
  test::TestFormationController ctl(cfg);
  run(w, ctl, 12.0, true);
  Mean v[2];
  while (w.time_s() < 15.0) {
    ctl.update(w, true);
    for (int j = 0; j < kControlDivider; ++j) {
      w.step();
      for (int i = 0; i < 2; ++i) v[i].add(vertical_n(w.truth().wires[i]));
    }
  }
  const double expect = 0.5 * cfg.net_mass_kg() * cfg.world.gravity_mps2;  // 3.311 N
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(v[i].value(), expect, 0.01 * expect) << "wire " << i;
    RecordProperty("hover_vertical_tension_n_wire" + std::to_string(i), std::to_string(v[i].value()));
  }
  // Multirotors hold their position with the load (thrust within the limits).
  EXPECT_NEAR(w.truth().multirotors[0].position_ned_m[2], cfg.multirotor.start_ned_m_1[2], 0.05);
}

TEST(SimWorld, SteadyWindDragOnTheHangingNet) {
  // Hover in a steady 3 m/s wind along +x. A flat plate hanging from its top edge tilts by beta
  // with the moment balance about that edge W sin(beta) = N(beta), N = q Cd A cos^2(beta) +
  // c_lin A w cos(beta) (normal force at the centre); the wires then carry N cos(beta)
  // horizontally and W - N sin(beta) vertically. The rigid net must match that; the cloth
  // billows (its lower part trails further, like a curtain), so it only has to stay below the
  // drag of an untilted plate and above zero.
  for (NetModel model : {NetModel::kRigid, NetModel::kSoft}) {
    SimConfig cfg;
    cfg.aircraft.enabled = false;
    cfg.net.model = model;
    cfg.net.drag_coefficient = 0.04;
    cfg.wind.steady_ned_mps = {3.0, 0.0, 0.0};
    World w(cfg, 1);
    test::TestFormationController ctl(cfg);
    run(w, ctl, 20.0, true);
    Mean fx, fz;
    while (w.time_s() < 25.0) {
      ctl.update(w, true);
      for (int j = 0; j < kControlDivider; ++j) {
        w.step();
        fx.add(w.truth().wires[0].force_ned_n[0] + w.truth().wires[1].force_ned_n[0]);
        fz.add(w.truth().wires[0].force_ned_n[2] + w.truth().wires[1].force_ned_n[2]);
      }
    }
    const double wind = 3.0, A = cfg.net.width_m * cfg.net.height_m;
    const double q = 0.5 * cfg.world.air_density_kgpm3 * wind * wind;
    const double W = cfg.net_mass_kg() * cfg.world.gravity_mps2;
    auto normal_force = [&](double b) {
      return q * cfg.net.drag_coefficient * A * std::cos(b) * std::cos(b) + cfg.net.linear_damping_nspm2 * A * wind * std::cos(b);
    };
    double beta = 0;
    for (int i = 0; i < 200; ++i) beta = 0.5 * beta + 0.5 * std::asin(std::min(1.0, normal_force(beta) / W));
    const double fx_pred = normal_force(beta) * std::cos(beta), fz_pred = W - normal_force(beta) * std::sin(beta);
    std::printf("wind 3 m/s, %s net: plate theory tilt %.1f deg, horizontal %.3f N, vertical %.3f N; simulated %.3f / %.3f N\n",
                model == NetModel::kRigid ? "rigid" : "cloth", beta * 180 / M_PI, fx_pred, fz_pred, fx.value(), fz.value());
    if (model == NetModel::kRigid) {
      EXPECT_NEAR(fx.value(), fx_pred, 0.05 * fx_pred);
      EXPECT_NEAR(fz.value(), fz_pred, 0.03 * fz_pred);
    } else {
      EXPECT_GT(fx.value(), 0.2 * fx_pred);
      EXPECT_LT(fx.value(), normal_force(0.0));
      EXPECT_LT(fz.value(), W);  // the tilted net's drag lifts it a little
    }
  }
}

TEST(SimWorld, SoftNetCatchSteadyTensionAndMomentum) {
  SimConfig cfg;  // the paper's scenario
  const CatchResult r = fly_catch(cfg, 1, 40.0);
  ASSERT_TRUE(r.finite);
  ASSERT_TRUE(r.caught) << "hooks " << r.hooks;
  EXPECT_GE(r.hooks, 3);
  // Fig. 10: steady vertical tension = 1/2 (m_net + m_f) g = 18.03 N.
  const double expect = 0.5 * (cfg.net_mass_kg() + cfg.aircraft.mass_kg) * cfg.world.gravity_mps2;
  const double mean = 0.5 * (r.steady_vertical_n[0] + r.steady_vertical_n[1]);
  EXPECT_NEAR(mean, expect, 0.03 * expect);
  // Per wire: the share depends on where across the net the aircraft ends up (lateral CoM).
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r.steady_vertical_n[i], expect, 0.10 * expect) << "wire " << i;
  // Eq. 21-23: perfectly inelastic common velocity.
  EXPECT_NEAR(r.v_common_sim_mps, r.v_common_pred_mps, 0.10 * r.v_common_pred_mps);
  EXPECT_GT(r.avg_impact_force_n, 0.0);
  std::printf("soft net: v+ eq.23 %.2f m/s, sim %.2f m/s, impact %.3f s, avg force (eq. 26) %.1f N, peak %.1f N, "
              "peak wire tension %.1f N, steady vertical %.2f / %.2f N (expect %.2f), hooks %d\n",
              r.v_common_pred_mps, r.v_common_sim_mps, r.impact_duration_s, r.avg_impact_force_n,
              r.peak_impact_force_n, r.peak_tension_n, r.steady_vertical_n[0], r.steady_vertical_n[1], expect, r.hooks);
  RecordProperty("impact_avg_force_n", std::to_string(r.avg_impact_force_n));
  RecordProperty("impact_peak_force_n", std::to_string(r.peak_impact_force_n));
}

TEST(SimWorld, RigidNetCatchIsPerfectlyInelastic) {
  SimConfig cfg;
  cfg.net.model = NetModel::kRigid;
  // Welded at the first contact (the paper's rigid net and inelastic impact): the pair's common
  // velocity 20 ms later (before the wires have taken a noticeable impulse) is eq. 23's.
  const CatchResult r = fly_catch(cfg, 1, 40.0, 0.02);
  ASSERT_TRUE(r.finite);
  ASSERT_TRUE(r.caught);
  EXPECT_NEAR(r.v_common_sim_mps, r.v_common_pred_mps, 0.03 * r.v_common_pred_mps);
  const double expect = 0.5 * (cfg.net_mass_kg() + cfg.aircraft.mass_kg) * cfg.world.gravity_mps2;
  EXPECT_NEAR(0.5 * (r.steady_vertical_n[0] + r.steady_vertical_n[1]), expect, 0.03 * expect);
  std::printf("rigid net: v+ eq.23 %.2f m/s, sim %.2f m/s, impact %.3f s, avg force %.1f N, peak %.1f N, peak wire %.1f N\n",
              r.v_common_pred_mps, r.v_common_sim_mps, r.impact_duration_s, r.avg_impact_force_n, r.peak_impact_force_n,
              r.peak_tension_n);
}

// The impact alone (eq. 21-26): no gravity, no air, slack cords, so the aircraft and the net
// exchange momentum with nothing else. The simulated common velocity at t+ and the net's impulse
// must be the model's (impact_model.h) within 3 %.
TEST(SimWorld, ImpactOnAFreeNetMatchesTheImpactModel) {
  for (NetModel model : {NetModel::kSoft, NetModel::kRigid}) {
    SimConfig cfg;
    cfg.net.model = model;
    cfg.world.gravity_mps2 = 0.0;
    cfg.world.air_density_kgpm3 = 0.0;
    cfg.world.ground_down_m = 1000.0;
    cfg.wires.length_m = 30.0;  // never taut here: the net is free
    const double net_centre_z = cfg.multirotor.start_ned_m_1[2] + cfg.wires.attach_below_cog_m + cfg.wires.length_m +
                                0.5 * cfg.net.height_m;
    cfg.aircraft.start_ned_m = {cfg.multirotor.start_ned_m_1[0] - 3.0, 0.0, net_centre_z};
    World w(cfg, 1);
    while (w.time_s() < 3.0 && !w.truth().impact.ended) w.step();
    const ImpactTruth& im = w.truth().impact;
    ASSERT_TRUE(im.started && im.ended) << (model == NetModel::kSoft ? "soft" : "rigid");
    const auto& vs = im.aircraft_velocity_plus_mps;
    const auto& vm = im.model.common_velocity_mps;
    EXPECT_NEAR(vs[0], vm[0], 0.03 * vm[0]);                                   // eq. 23
    EXPECT_NEAR(im.net_impulse_ns[0], im.model.net_impulse_ns[0], 0.03 * im.model.net_impulse_ns[0]);  // eq. 25
    EXPECT_NEAR(im.average_force_n[0], im.model.average_force_n[0], 0.03 * im.model.average_force_n[0]);  // eq. 26 at dt
    EXPECT_GT(im.dt_s, 0.0);
    std::printf("%s free net: v+ %.3f (eq. 23 %.3f) m/s, J %.3f (eq. 25 %.3f) N s over %.3f s, mean force %.1f N "
                "(eq. 26 %.1f N; as printed %.1f N)\n",
                model == NetModel::kSoft ? "soft" : "rigid", vs[0], vm[0], im.net_impulse_ns[0], im.model.net_impulse_ns[0],
                im.dt_s, im.average_force_n[0], im.model.average_force_n[0], im.model.average_force_as_printed_n[0]);
  }
}

// The angular part of the impact (eq. 22, 24): an off-centre hit on the free net (no gravity, no
// air, slack cords). Only the hook forces act between the aircraft and the net, so the pair's
// angular momentum about its common centre of mass is conserved through the impact (eq. 22 with
// the orbital r x p term, impact_model.h); with the rigid plate (a weld, the paper's inelastic
// impact) the common rate is the complete form of eq. 24 within 3 %. Eq. 24 as printed (spins
// only) gives 0 here: the paper's model leaves the off-centre hit's orbital part out.
TEST(SimWorld, OffCentreImpactConservesAngularMomentum) {
  for (NetModel model : {NetModel::kSoft, NetModel::kRigid}) {
    const char* name = model == NetModel::kSoft ? "soft" : "rigid";
    SimConfig cfg;
    cfg.net.model = model;
    cfg.world.gravity_mps2 = 0.0;
    cfg.world.air_density_kgpm3 = 0.0;
    cfg.world.ground_down_m = 1000.0;
    cfg.wires.length_m = 30.0;
    cfg.wires.material.ea_n = 1e-6;  // a cord at its rest length is taut at the first push: no cords
    cfg.net.linear_damping_nspm2 = 0.0;         // no air at all: the viscous term and the
    cfg.aircraft.rotational_damping_nms = 0.0;  // aircraft's rate damping would take L out
    const double net_centre_z = cfg.multirotor.start_ned_m_1[2] + cfg.wires.attach_below_cog_m + cfg.wires.length_m +
                                0.5 * cfg.net.height_m;
    cfg.aircraft.start_ned_m = {cfg.multirotor.start_ned_m_1[0] - 3.0, 1.2, net_centre_z - 0.6};  // 1.2 m right, 0.6 m up
    World w(cfg, 1);
    while (w.time_s() < 3.0 && !w.truth().impact.started) w.step();
    w.step();  // the plate's weld acts in this step: the pair turns at the common rate from here
    const BodyTruth& ac = w.truth().aircraft;
    const Eigen::Quaterniond q(ac.attitude_q_wxyz[0], ac.attitude_q_wxyz[1], ac.attitude_q_wxyz[2], ac.attitude_q_wxyz[3]);
    const Eigen::Vector3d w_sim = q * Eigen::Vector3d(ac.angular_rate_body_radps.data());  // NED
    while (w.time_s() < 3.0 && !w.truth().impact.ended) w.step();
    const ImpactTruth& im = w.truth().impact;
    ASSERT_TRUE(im.started && im.ended) << name;
    const Eigen::Vector3d Lm(im.angular_momentum_minus_kgm2ps.data()), Lp(im.angular_momentum_plus_kgm2ps.data());
    const Eigen::Vector3d Lmodel(im.model.angular_momentum_about_com_kgm2ps.data());
    ASSERT_GT(Lm.norm(), 1.0) << name << ": an off-centre hit carries angular momentum about the common CoM";
    EXPECT_LT((Lm - Lmodel).norm(), 0.03 * Lm.norm()) << name << ": eq. 22 + r x p at t-";
    EXPECT_LT((Lp - Lm).norm(), 0.03 * Lm.norm()) << name << ": conserved through the impact";
    const Eigen::Vector3d w_model(im.model.common_rate_about_com_radps.data());
    const Eigen::Vector3d w_printed(im.model.common_rate_radps.data());
    if (model == NetModel::kRigid) {  // the cloth has no single rate: its L above is the check
      EXPECT_LT((w_sim - w_model).norm(), 0.03 * w_model.norm()) << "rigid: eq. 24 about the common CoM";
    }
    EXPECT_LT(w_printed.norm(), 0.05 * w_model.norm()) << name << ": eq. 24 as printed has no orbital part";
    std::printf("%s off-centre: L- %.3f %.3f %.3f, L+ %.3f %.3f %.3f (model %.3f %.3f %.3f) kg m2/s; w+ sim %.3f %.3f %.3f, "
                "complete eq. 24 %.3f %.3f %.3f, as printed %.3f rad/s\n",
                name, Lm.x(), Lm.y(), Lm.z(), Lp.x(), Lp.y(), Lp.z(), Lmodel.x(), Lmodel.y(), Lmodel.z(), w_sim.x(), w_sim.y(),
                w_sim.z(), w_model.x(), w_model.y(), w_model.z(), w_printed.norm());
  }
}

TEST(SimWorld, MissIsDetected) {
  SimConfig cfg;
  cfg.aircraft.start_ned_m[2] -= 6.0;  // 6 m above the net centre: passes over the top edge
  World w(cfg, 1);
  test::TestFormationController ctl(cfg);
  run(w, ctl, 16.0);
  EXPECT_EQ(w.truth().state, CatchState::kMissed);
  EXPECT_EQ(w.truth().hooks_engaged, 0);
}

// The controller's wave-off: 2 s before the impact the aircraft is told to climb 15 m at 4 m/s.
// It clears the net (6.5 m above the net centre needs > 1.5 m + half span at the net plane) and
// keeps climbing to the commanded height.
TEST(SimWorld, WaveOffClimbsOverTheNet) {
  SimConfig cfg;
  World w(cfg, 1);
  test::TestFormationController ctl(cfg);
  run(w, ctl, 10.0);
  w.command_aircraft_wave_off(15.0, 4.0, w.time_s());
  // Mid-climb the airspeed hold (thrust along the nose) keeps 15 m/s while the path hold climbs
  // at the commanded 4 m/s: the climb costs thrust, not speed.
  run(w, ctl, 12.5);
  const auto& v = w.truth().aircraft.velocity_ned_mps;
  EXPECT_NEAR(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), cfg.aircraft.speed_mps, 0.5);
  EXPECT_NEAR(-v[2], 4.0, 0.8);
  run(w, ctl, 16.0);
  EXPECT_EQ(w.truth().hooks_engaged, 0);
  EXPECT_NE(w.truth().state, CatchState::kCaught);
  run(w, ctl, 24.0);
  const double climbed = cfg.aircraft.start_ned_m[2] - w.truth().aircraft.position_ned_m[2];
  EXPECT_NEAR(climbed, 15.0, 1.0);
}

// When the catch's peak wire tension comes, from the first hook, and how close the captured
// aircraft climbs to the multirotors afterwards (the kite climb of docs/SIMULATOR.md
// "Convergence" (b)).
struct AfterArrest {
  double peak_after_hook_s = -1;
  double peak_tension_n = 0;
  double min_depth_m = 1e9;  // the aircraft below the multirotors, least from 0.6 s to 3 s
  int hooks_held = 0;        // the most hooks and snag points holding the net at once
};

// The fixture's metered catch (catch_metrics.h), watched step by step.
AfterArrest fly_after_arrest(const SimConfig& cfg) {
  AfterArrest r;
  double t_peak = -1, t_hook = -1;
  test::fly_metered_catch(cfg, 1, 20.0, [&](const World& w) {
    const Truth& t = w.truth();
    for (const auto& wire : t.wires)
      if (wire.tension_n > r.peak_tension_n) r.peak_tension_n = wire.tension_n, t_peak = t.t_s;
    t_hook = t.first_hook_t_s;
    r.hooks_held = std::max(r.hooks_held, t.hooks_engaged);
    const double since_hook = t_hook >= 0 ? t.t_s - t_hook : -1;
    if (since_hook >= 0.6 && since_hook <= 3.0) {
      const double mr_z = 0.5 * (t.multirotors[0].position_ned_m[2] + t.multirotors[1].position_ned_m[2]);
      r.min_depth_m = std::min(r.min_depth_m, t.aircraft.position_ned_m[2] - mr_z);
    }
  });
  if (t_hook >= 0) r.peak_after_hook_s = t_peak - t_hook;
  return r;
}

// The catch meter's reach (catch_metrics.h) on synthetic truths: the formation at 7 m/s, the
// aircraft at 15 m/s with a sideways drift (not along the runway, so not counted); the first hook
// at t = 1 s, the wires together at 50 N until t = 1.4 s, then 120 N: the aircraft advanced
// 8 m/s x 0.4 s = 3.2 m through the formation. A 300 N spike before the hook and the later
// tensions do not move it.
TEST(CatchMeter, ReachIsTheAdvanceThroughTheFormationUntilTheNetIsTaut) {
  const SimConfig cfg;  // course 0: along the runway = north
  ASSERT_EQ(cfg.aircraft.course_deg, 0.0);
  test::CatchMeter meter(cfg);
  for (int k = 0; k <= 2000; ++k) {
    Truth t;
    t.t_s = 0.001 * k;
    t.first_hook_t_s = t.t_s >= 1.0 ? 1.0 : -1.0;
    t.aircraft.position_ned_m = {-10.0 + 15.0 * t.t_s, 0.3 * t.t_s, 0.0};
    t.multirotors[0].position_ned_m = {7.0 * t.t_s, 2.5, -2.6};
    t.multirotors[1].position_ned_m = {7.0 * t.t_s, -2.5, -2.6};
    const double each_n = k == 500 ? 150.0 : (t.t_s >= 1.4 - 1e-9 ? 60.0 : 25.0);
    for (auto& w : t.wires) w.tension_n = each_n;
    meter.observe(t);
  }
  EXPECT_NEAR(meter.metrics().taut_reach_m, 3.2, 1e-9);
}

TEST(SimWorld, SnagsHoldTheTrailingEdgeToo) {
  // The paper's impact is perfectly inelastic: aircraft and net stick together (eq. 21-24). With
  // the nose and leading-edge hooks alone the net holds the front only; the trailing edge and tips
  // snag the net as the wing passes through it (airframe_outline.h), through the hooks' own test.
  // On the 21x13 net all 11 snag points hold beside the 7 hooks. Not asserted: when the peak comes.
  // With the triangle hold (session 8-9) the snags made the arrest the peak of this catch (+0.50 s
  // against +1.57 s hooks only); with the legs (hook_hold.h) the held aircraft still kites and the
  // fixture's catch peaks at +2.16 s, 413.6 N, with snags and +0.53 s, 235.6 N, without: one
  // chaotic catch; over 100 seeds the late snap tops the arrest on 39 % of the wires at 11x7
  // (docs/SIMULATOR.md "Convergence" (k)). Both climb: what is left of the kite ("Known limits").
  SimConfig with_snags;
  with_snags.net.nodes_across = 21;
  with_snags.net.nodes_down = 13;
  SimConfig hooks_only = with_snags;
  hooks_only.hooks.snag_spacing_m = 0.0;
  const AfterArrest held = fly_after_arrest(with_snags);
  const AfterArrest free = fly_after_arrest(hooks_only);
  std::printf("21x13, snags: %d held, peak %.1f N at +%.2f s, climbs to %.2f m below; hooks only: %d held, %.1f N at +%.2f s, %.2f m\n",
              held.hooks_held, held.peak_tension_n, held.peak_after_hook_s, held.min_depth_m, free.hooks_held,
              free.peak_tension_n, free.peak_after_hook_s, free.min_depth_m);
  const std::size_t snags =
      snag_points_body_m(planform_of(with_snags.aircraft), with_snags.hooks.snag_spacing_m, kHookStandoffM).size();
  EXPECT_EQ(held.hooks_held, static_cast<int>(with_snags.hooks.points_body_m.size() + snags));
  EXPECT_EQ(free.hooks_held, static_cast<int>(hooks_only.hooks.points_body_m.size()));
  EXPECT_LT(held.min_depth_m, 1.5);
  EXPECT_LT(free.min_depth_m, 1.5);
}

TEST(SimWorld, WeakHooksTearFree) {
  // Hook strength: weak hooks (20 N) tear out under the catch's ~100 N loads, strong ones hold.
  for (double strength : {20.0, 300.0}) {
    SimConfig cfg;
    cfg.hooks.break_force_n = strength;
    World w(cfg, 1);
    test::TestFormationController ctl(cfg);
    run(w, ctl, 20.0);
    EXPECT_EQ(w.truth().state, strength < 100 ? CatchState::kTornFree : CatchState::kCaught) << strength << " N";
    EXPECT_GE(w.truth().first_hook_t_s, 0.0);
  }
}

TEST(SimWorld, LockstepIsBitIdentical) {
  SimConfig cfg;
  cfg.wind.steady_ned_mps = {-3, 1, 0};
  cfg.wind.turbulence_w20_mps = 8;
  cfg.sensors.gnss.format = GnssOutputFormat::kBoth;
  auto record = [&](std::uint64_t seed, std::vector<double>& truth, std::vector<std::uint8_t>& bytes) {
    World w(cfg, seed);
    test::TestFormationController ctl(cfg);
    int k = 0;
    while (w.time_s() < 14.0) {
      if (k++ % kControlDivider == 0) ctl.update(w);
      w.step(0.001);
      const Truth& t = w.truth();
      for (int i = 0; i < 2; ++i) {
        truth.insert(truth.end(), t.multirotors[i].position_ned_m.begin(), t.multirotors[i].position_ned_m.end());
        truth.push_back(t.wires[i].tension_n);
      }
      truth.insert(truth.end(), t.aircraft.velocity_ned_mps.begin(), t.aircraft.velocity_ned_mps.end());
      truth.insert(truth.end(), t.net_centroid_ned_m.begin(), t.net_centroid_ned_m.end());
      SensorBatch b = w.take_sensor_output();
      for (const auto& a : b.adc) bytes.insert(bytes.end(), a.bytes.begin(), a.bytes.end());
      for (const auto& s : b.spi) bytes.insert(bytes.end(), s.rx.begin(), s.rx.end());
      for (const auto& g : b.gnss) bytes.insert(bytes.end(), g.bytes.begin(), g.bytes.end());
      for (const auto& a : b.attitude) {
        std::uint8_t raw[sizeof(double)];
        std::memcpy(raw, &a.euler_rpy_rad[0], sizeof raw);
        bytes.insert(bytes.end(), raw, raw + sizeof raw);
      }
    }
    return w.truth().state;
  };
  std::vector<double> t1, t2, t3;
  std::vector<std::uint8_t> b1, b2, b3;
  record(7, t1, b1);
  record(7, t2, b2);
  record(8, t3, b3);
  ASSERT_EQ(t1.size(), t2.size());
  EXPECT_EQ(std::memcmp(t1.data(), t2.data(), t1.size() * sizeof(double)), 0) << "truth differs between identical runs";
  ASSERT_EQ(b1.size(), b2.size());
  EXPECT_TRUE(b1 == b2) << "sensor bytes differ between identical runs";
  EXPECT_GT(b1.size(), 100000u);
  EXPECT_FALSE(b1 == b3) << "another seed must change the noise";
}

TEST(SimWorld, NoNanOrExplosionAcrossSeedsWindAndResolutions) {
  struct Wind {
    double steady_mps, w20_mps;
  };
  const Wind winds[] = {{0, 0}, {4, 6}, {8, 12}};
  const int res[][2] = {{7, 5}, {11, 7}, {15, 9}};
  int caught = 0, runs = 0;
  for (std::uint64_t seed : {1u, 2u, 3u})
    for (const auto& wd : winds)
      for (const auto& rs : res) {
        SimConfig cfg;
        cfg.net.nodes_across = rs[0];
        cfg.net.nodes_down = rs[1];
        cfg.wind.steady_ned_mps = {-wd.steady_mps, 0.3 * wd.steady_mps, 0};  // headwind + cross
        cfg.wind.turbulence_w20_mps = wd.w20_mps;
        cfg.aircraft.speed_mps += wd.steady_mps;  // same ground speed: the catch still happens at ~12 s
        World w(cfg, seed);
        test::TestFormationController ctl(cfg);
        double peak = 0;
        bool finite = true;
        int k = 0;
        while (w.time_s() < 16.0) {
          if (k++ % kControlDivider == 0) ctl.update(w);
          w.step();
          const Truth& t = w.truth();
          finite &= t.finite;
          peak = std::max({peak, t.wires[0].tension_n, t.wires[1].tension_n});
        }
        const Truth& t = w.truth();
        const std::string tag = "seed " + std::to_string(seed) + " wind " + std::to_string(wd.steady_mps) + " net " +
                                std::to_string(rs[0]) + "x" + std::to_string(rs[1]);
        EXPECT_TRUE(finite) << tag;
        EXPECT_LT(peak, 1500.0) << tag;  // a 3 kg aircraft at 8 m/s relative cannot pull more
        // Outcomes in strong wind are physics, not failures (15 m/s airspeed: frame and aircraft
        // drag exceed what the tilt-limited multirotors can pull, the trailing net lets the
        // aircraft pass under): only numerical sanity is asserted for them.
        for (int i = 0; i < 2; ++i) {
          EXPECT_TRUE(std::isfinite(t.multirotors[i].attitude_q_wxyz[0])) << tag;
          const auto& q = t.multirotors[i].attitude_q_wxyz;
          EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-4) << tag;
        }
        if (wd.steady_mps == 0) {
          EXPECT_EQ(t.state, CatchState::kCaught) << tag;
        }
        for (const auto& p : w.net_mesh().vertices_ned_m)
          ASSERT_LT(std::hypot(p[0] - t.net_centroid_ned_m[0], p[1] - t.net_centroid_ned_m[1], p[2] - t.net_centroid_ned_m[2]),
                    10.0)
              << tag << ": net node far from the net (explosion)";
        caught += t.state == CatchState::kCaught;
        ++runs;
        std::printf("  %s: %s, hooks %d, peak tension %.1f N\n", tag.c_str(), to_string(t.state), t.hooks_engaged, peak);
      }
  std::printf("sweep: %d of %d runs caught\n", caught, runs);
  EXPECT_GE(caught, runs / 3);
}

TEST(SimWorld, SensorOutputFlowsAtTheConfiguredRates) {
  SimConfig cfg;
  World w(cfg, 3);
  test::TestFormationController ctl(cfg);
  run(w, ctl, 2.0, true);
  const SensorBatch b = w.take_sensor_output();
  // 1 kHz physics caps the 2000 SPS ADC at one conversion per step: 2000 per wire... per 2 s.
  EXPECT_EQ(b.adc.size(), 2u * 2000u);
  EXPECT_EQ(b.spi.size(), 2u * 2u * 500u);          // 250 Hz, 2 encoders, 2 wires
  EXPECT_EQ(b.attitude.size(), 2u * 100u - 2u);     // 50 Hz, minus the 10 ms latency at the end
  for (const auto& a : b.adc) EXPECT_FALSE(a.saturated);
  for (std::size_t i = 1; i < b.gnss.size(); ++i) EXPECT_GE(b.gnss[i].t_s, b.gnss[i - 1].t_s);
}

#ifdef NETREC_SIM_HAVE_SCENE
TEST(SimWorld, SceneExportFillsTheRendererScene) {
  SimConfig cfg;
  World w(cfg, 1);
  w.step(0.1);
  netrec::render::Scene s;
  fill_scene(w, s);
  EXPECT_EQ(s.net.vertices_ned_m.size(), static_cast<std::size_t>(cfg.net.nodes_across * cfg.net.nodes_down));
  EXPECT_EQ(s.net.indices.size(), static_cast<std::size_t>(6 * (cfg.net.nodes_across - 1) * (cfg.net.nodes_down - 1)));
  EXPECT_NEAR(s.multirotors[0].position_ned_m.z, cfg.multirotor.start_ned_m_1[2], 0.05);
  EXPECT_EQ(s.wires[1].points_ned_m.size(), 2u);
  EXPECT_NEAR(s.aircraft.position_ned_m.x, cfg.aircraft.start_ned_m[0] + 0.1 * cfg.aircraft.speed_mps, 0.05);
}
#endif
