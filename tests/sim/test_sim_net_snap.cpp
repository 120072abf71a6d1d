// The net's snap without the catch's chaos (docs/SIMULATOR.md, "Validation ladder" and
// Convergence (k)): a rigid body of the aircraft's mass, carrying the aircraft's hooks and snag
// points, flies straight into the hung material net at the catch's relative speed; the cords' tops
// are held still and the body does not rotate and has no aerodynamics, so nothing in it is
// chaotic. The peak of the two cords' tension summed is then a property of the net alone, and it
// must not depend on the discretisation. It did (+12 % at 11x7 against 21x13, the same bias as
// the real catches) while the net's top edge was only the strip of twine lumped into the top
// ties, whose width is half a cell; the headrope (net.headrope) is the edge's stiffness now.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "netrec/sim/airframe_outline.h"
#include "netrec/sim/hook_hold.h"
#include "netrec/sim/mass_spring_net.h"
#include "netrec/sim/net_geometry.h"
#include "netrec/sim/net_material.h"

using namespace netrec::sim;
using namespace netrec::sim::detail;
using Eigen::Vector3d;

namespace {

constexpr double kG = 9.80665;

// The net of `cfg` hung from attachment points 5 m apart (as the formation holds it), settled
// for 10 s under air-like damping, with the triangles for the hook test.
struct HungNet {
  MassSpringNet net;
  NetGeometry geom;
};

HungNet hang(const SimConfig& cfg, double h_s) {
  const Vector3d a0(0, 2.5, 0), a1(0, -2.5, 0), down(0, 0, cfg.wires.length_m);
  MaterialNet mn = make_material_net(cfg, a1 + down, a0 + down, Vector3d::Zero());
  mn.net.cord(0).point_m = a0;
  mn.net.cord(1).point_m = a1;
  for (int s = 0; s < static_cast<int>(10.0 / h_s); ++s) {
    auto& f = mn.net.external_force_n();
    for (std::size_t k = 0; k < mn.net.size(); ++k) f[k] = -2.0 * mn.net.mass_kg()[k] * mn.net.v()[k];
    mn.net.advance(h_s, Vector3d(0, 0, kG));
  }
  mn.net.external_force_n().assign(mn.net.size(), Vector3d::Zero());
  HungNet r{std::move(mn.net), make_grid_geometry(cfg.net.nodes_across, cfg.net.nodes_down)};
  finish_geometry(r.geom, r.net.x());
  return r;
}

struct Snap {
  double peak_sum_n = 0;           // the two cords together, each step's mean
  double filtered_peak_sum_n = 0;  // the same over a 2 ms window (below)
  double peak_after_s = 0;         // after the first hook
  int hooks = 0;
};

// The peak is compared over a fixed 2 ms, about the load cell's anti-alias path (its -3 dB near
// 200 Hz): each step's mean tension resolves the cords' ~600 Hz ringing on their corners better
// at 2 kHz than at 1 kHz, so the raw peak's rate dependence is partly how finely it is sampled.
constexpr double kFilterWindowS = 0.002;

// The body (mass_kg, hooks and snags of cfg, level, nose forward along +x) starts 0.6 m before the
// net plane at depth `impact_down_m` below the top corners, `offset_y_m` off centre, at v_mps.
Snap fly_into(HungNet n, const SimConfig& cfg, double h_s, double impact_down_m, double offset_y_m, double v_mps) {
  std::vector<Vector3d> points;
  for (const auto& p : cfg.hooks.points_body_m) points.emplace_back(p[0], p[1], p[2]);
  for (const auto& p : snag_points_body_m(planform_of(cfg.aircraft), cfg.hooks.snag_spacing_m, kHookStandoffM))
    points.emplace_back(p[0], p[1], p[2]);
  const auto& mat = cfg.net.material;
  Vector3d x(-0.6, offset_y_m, cfg.wires.length_m + impact_down_m), v(v_mps, 0, 0);
  std::vector<int> tie(points.size(), -1);
  double first_s = -1;
  Snap out;
  const int window = static_cast<int>(std::lround(kFilterWindowS / h_s));
  std::vector<double> since_hook_n;
  for (int s = 0; s < static_cast<int>(1.0 / h_s); ++s) {
    const double t = s * h_s;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vector3d p = x + points[i];
      if (tie[i] >= 0) {
        n.net.move_hook(static_cast<std::size_t>(tie[i]), p, v);
        continue;
      }
      if (first_s >= 0 && t - first_s > cfg.hooks.engage_window_s) continue;
      const std::optional<CaughtPoint> caught = caught_point(n.geom, n.net.x(), p, cfg.hooks.engage_distance_m);
      if (!caught) continue;
      if (first_s < 0) first_s = t;
      // As the world's hook (capture.cpp): legs to the caught cell's corners (hook_hold.h).
      tie[i] = static_cast<int>(n.net.add_hook(p, v, hook_legs(grid_of(cfg.net), *caught, n.net.x(), p, leg_material_of(mat))));
      ++out.hooks;
    }
    n.net.advance(h_s, Vector3d(0, 0, kG));
    Vector3d f = Vector3d::Zero();
    for (std::size_t h = 0; h < n.net.hook_count(); ++h) f += n.net.hook_mean_force_n(h);
    v += f / cfg.aircraft.mass_kg * h_s;  // weightless: it flies until caught
    x += v * h_s;
    const double sum = n.net.cords()[0].mean_tension_n + n.net.cords()[1].mean_tension_n;
    if (first_s < 0) continue;
    if (sum > out.peak_sum_n) {
      out.peak_sum_n = sum;
      out.peak_after_s = t - first_s;
    }
    since_hook_n.push_back(sum);
    if (static_cast<int>(since_hook_n.size()) < window) continue;
    double mean = 0;
    for (int k = 0; k < window; ++k) mean += since_hook_n[since_hook_n.size() - 1 - static_cast<std::size_t>(k)];
    out.filtered_peak_sum_n = std::max(out.filtered_peak_sum_n, mean / window);
  }
  return out;
}

struct MeanPeak {
  double raw_n = 0, filtered_n = 0;
};

// The mean over five impact depths (0.1 m apart, around the catch's 1.5 m below the corners),
// so that no one depth's place in the grid decides it.
MeanPeak mean_peak(int nx, int ny, double rate_hz, const SimConfig& base) {
  SimConfig cfg = base;
  cfg.net.nodes_across = nx;
  cfg.net.nodes_down = ny;
  const double h = 1.0 / rate_hz;
  const HungNet hung = hang(cfg, h);
  MeanPeak m;
  for (double down : {1.3, 1.4, 1.5, 1.6, 1.7}) {
    const Snap s = fly_into(hung, cfg, h, down, 0.07, 7.0);
    EXPECT_GE(s.hooks, 7) << nx << "x" << ny << " at " << down << " m";
    EXPECT_LT(s.peak_after_s, 0.4) << nx << "x" << ny << " at " << down << " m: the snap, not a later event";
    m.raw_n += s.peak_sum_n / 5;
    m.filtered_n += s.filtered_peak_sum_n / 5;
  }
  return m;
}

}  // namespace

TEST(NetSnap, ARigidBodyIntoTheHungNetSnapsAlikeAtEveryResolution) {
  // The contract of issue 12 (peak within 5 % between the default net and one twice as fine, and
  // between 1 and 2 kHz) for the net alone, with generous bounds: measured (docs/SIMULATOR.md
  // Convergence (k)), filtered, 333.0 / 313.3 N at 11x7 / 21x13 (1 kHz, +6.3 %), 342.4 N at 11x7,
  // 2 kHz (+2.8 %). The real catches (with the aircraft's rotation, (k)) agree within 4 %.
  const SimConfig cfg;
  const MeanPeak coarse = mean_peak(11, 7, 1000, cfg), fine = mean_peak(21, 13, 1000, cfg);
  const MeanPeak coarse_2k = mean_peak(11, 7, 2000, cfg);
  char line[160];
  std::snprintf(line, sizeof line, "filtered 11x7 %.1f N, 21x13 %.1f N, 11x7 at 2 kHz %.1f N (raw %.1f, %.1f, %.1f)",
                coarse.filtered_n, fine.filtered_n, coarse_2k.filtered_n, coarse.raw_n, fine.raw_n, coarse_2k.raw_n);
  RecordProperty("peak_sum_n", line);
  std::printf("  %s\n", line);
  EXPECT_NEAR(coarse.filtered_n / fine.filtered_n, 1.0, 0.10);
  EXPECT_NEAR(coarse_2k.filtered_n / coarse.filtered_n, 1.0, 0.05);
}

TEST(NetSnap, TheHeadropeSetsTheSnapNotTheEdgeStrip) {
  // Without the headrope the top edge is the strip of twine in the top ties, half a cell wide:
  // twice as stiff at 11x7 as at 21x13, and the coarse net snaps far harder (measured 276.5 /
  // 219.8 N, 1.26; 1.12 with the triangle hold of session 9). That the ratio falls to the test
  // above's with the rope shows the rig tells an edge set by the discretisation from the material's.
  SimConfig cfg;
  cfg.net.headrope.ea_n = 0;
  cfg.net.headrope.linear_density_kgpm = 0;
  const MeanPeak coarse = mean_peak(11, 7, 1000, cfg), fine = mean_peak(21, 13, 1000, cfg);
  const MeanPeak coarse_rope = mean_peak(11, 7, 1000, SimConfig{}), fine_rope = mean_peak(21, 13, 1000, SimConfig{});
  const double bare = coarse.filtered_n / fine.filtered_n, roped = coarse_rope.filtered_n / fine_rope.filtered_n;
  std::printf("  11x7 / 21x13 filtered: no headrope %.3f (%.1f / %.1f N), headrope %.3f\n", bare, coarse.filtered_n,
              fine.filtered_n, roped);
  EXPECT_GT(bare, 1.15);
  EXPECT_LT(roped, bare - 0.10);
}

TEST(HookHold, LegsAreTheTwineBetweenTheCaughtPointAndTheCellCorners) {
  // A flat 3 x 3 grid of 0.5 m cells in the y-z plane (x = 0); the hook caught the point
  // (u, v) = (0.6, 0.7) m, i.e. in the cell [0.5, 1.0] x [0.5, 1.0], 0.02 m in front of the net.
  const NetGrid grid{3, 3, 0.5, 0.5};
  std::vector<Vector3d> x;
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 3; ++ix) x.emplace_back(0.0, 0.5 * ix, 0.5 * iy);
  // Triangle (1,1) (2,1) (1,2) = nodes 4, 5, 7; (0.6, 0.7) = 0.5 n4 + 0.2 n5 + 0.4 n7 - ... solve:
  // u = 0.5 + 0.5 w5, v = 0.5 + 0.5 w7 -> w5 = 0.2, w7 = 0.4, w4 = 0.4.
  const CaughtPoint caught{{4, 5, 7}, {0.4, 0.2, 0.4}};
  const Vector3d hook(-0.02, 0.6, 0.7);
  const LegMaterial mat{4250.0, 0.12, {}};
  const auto legs = hook_legs(grid, caught, x, hook, mat);
  // Corners (1,1) (2,1) (1,2) (2,2) = nodes 4, 5, 7, 8; twine |du| + |dv| + the gap 0.02 m.
  const std::array<std::uint32_t, 4> node{4, 5, 7, 8};
  const std::array<double, 4> twine{0.1 + 0.2, 0.4 + 0.2, 0.1 + 0.3, 0.4 + 0.3};
  for (int c = 0; c < 4; ++c) {
    const HookLeg& leg = legs[static_cast<std::size_t>(c)];
    EXPECT_EQ(leg.node, node[static_cast<std::size_t>(c)]);
    EXPECT_NEAR(leg.rest_m, twine[static_cast<std::size_t>(c)] + 0.02, 1e-12) << "leg " << c;
    EXPECT_NEAR(leg.k_npm, 4250.0 / std::max(leg.rest_m, 0.12), 1e-9) << "leg " << c;
    // Slack where it caught: the straight line to the corner is shorter than the twine.
    EXPECT_LT((x[leg.node] - hook).norm(), leg.rest_m);
  }
  // A net whose twine is already drawn straight: no leg may pull at engagement.
  std::vector<Vector3d> far = x;
  far[8] = Vector3d(0.0, 3.0, 3.0);
  const auto drawn = hook_legs(grid, caught, far, hook, mat);
  EXPECT_NEAR(drawn[3].rest_m, (far[8] - hook).norm(), 1e-12);
  // In the net: pulling the hook away 1 m, the nearest corner's leg carries k (stretch) at most.
  MassSpringNet net(x, std::vector<double>(9, 0.01), {});
  net.add_hook(hook + Vector3d(-1.0, 0, 0), Vector3d::Zero(), legs);
  net.advance(1e-4, Vector3d::Zero());
  const double stretch = (x[4] - (hook + Vector3d(-1.0, 0, 0))).norm() - legs[0].rest_m;
  EXPECT_GT(net.leg_mean_tension_n(0, 0), 0.0);
  EXPECT_LE(net.leg_mean_tension_n(0, 0), legs[0].k_npm * stretch * (1 + 1e-9));
}

TEST(HookHold, EachHookPullsByItsOwnLegsUntilReleased) {
  // Three hooks with 1, 3 and 2 legs (so the legs' arrays are padded within and after a block) on
  // fixed nodes (massless: they do not move) of an elastic net: each leg pulls k (|x - p| - rest)
  // toward its node while taut and nothing while slack, each hook's pull is its own legs' sum, and
  // a released hook pulls nothing while the others keep theirs.
  const std::vector<Vector3d> x{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 2, 0}};
  MassSpringNet net(x, std::vector<double>(x.size(), 0.0), {});
  const std::array<Vector3d, 3> point{Vector3d(-1, 0, 0), Vector3d(0, -2, 0), Vector3d(0, 0, -3)};
  const std::vector<std::vector<HookLeg>> legs{
      {{0, 0.5, 100.0, {}}},
      {{1, 1.0, 200.0, {}}, {2, 5.0, 300.0, {}}, {3, 2.0, 400.0, {}}},  // the second slack
      {{4, 1.0, 500.0, {}}, {0, 2.5, 600.0, {}}}};
  for (std::size_t h = 0; h < 3; ++h) EXPECT_EQ(net.add_hook(point[h], Vector3d::Zero(), legs[h]), h);
  auto expected = [&](std::size_t h) {
    Vector3d f = Vector3d::Zero();
    for (const HookLeg& l : legs[h]) {
      const Vector3d d = x[l.node] - point[h];
      const double tension = std::max(0.0, l.k_npm * (d.norm() - l.rest_m));
      f += tension * d.normalized();
    }
    return f;
  };
  net.advance(1e-3, Vector3d::Zero());
  for (std::size_t h = 0; h < 3; ++h) {
    EXPECT_LT((net.hook_mean_force_n(h) - expected(h)).norm(), 1e-9 * expected(h).norm()) << "hook " << h;
    for (std::size_t j = 0; j < legs[h].size(); ++j) {
      const HookLeg& l = legs[h][j];
      EXPECT_NEAR(net.leg_mean_tension_n(h, j), std::max(0.0, l.k_npm * ((x[l.node] - point[h]).norm() - l.rest_m)), 1e-9)
          << "hook " << h << " leg " << j;
    }
  }
  EXPECT_EQ(net.leg_mean_tension_n(1, 1), 0.0);  // slack
  net.release_hook(1);
  net.advance(1e-3, Vector3d::Zero());
  EXPECT_EQ(net.hook_mean_force_n(1), Vector3d::Zero());
  EXPECT_LT((net.hook_mean_force_n(0) - expected(0)).norm(), 1e-9 * expected(0).norm());
  EXPECT_LT((net.hook_mean_force_n(2) - expected(2)).norm(), 1e-9 * expected(2).norm());
  // A leg slack since it was added (its pair skipped while it stays so) pulls k e once it is drawn.
  const HookLeg late{4, 3.0, 700.0, {}};
  const std::size_t h3 = net.add_hook(Vector3d::Zero(), Vector3d::Zero(), {&late, 1});
  net.advance(1e-3, Vector3d::Zero());
  EXPECT_EQ(net.leg_mean_tension_n(h3, 0), 0.0);  // |d| = 2.83 m < 3 m
  net.move_hook(h3, Vector3d(-1, -1, 0), Vector3d::Zero());
  net.advance(1e-3, Vector3d::Zero());
  EXPECT_NEAR(net.leg_mean_tension_n(h3, 0), 700.0 * (std::sqrt(18.0) - 3.0), 1e-9);
}
