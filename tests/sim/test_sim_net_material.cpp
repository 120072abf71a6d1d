// The validation ladder of the material net (docs/SIMULATOR.md, "Validation ladder"), each step
// against a closed form: static hang (tension = weight), cord-mass spring (sqrt(k/m)), the hung
// net + aircraft pendulum (compound pendulum period), refinement of the static shape, and the
// paper's impact model (eq. 21-26) against hand-computed numbers, and the material's
// viscoelastic loss (one element's loss factor vs frequency, a strip's loss at any resolution)
// against the closed form of the generalized Maxwell element.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "netrec/sim/mass_spring_net.h"
#include "netrec/sim/net_material.h"
#include "netrec/sim/impact_model.h"

using namespace netrec::sim;
using namespace netrec::sim::detail;
using Eigen::Vector3d;

namespace {

constexpr double kG = 9.81;
constexpr double kH = 0.001;  // 1 kHz, the default physics step

// The default net hanging from two fixed attachment points 5 m apart (cords 1 m).
MaterialNet hung_net(const SimConfig& cfg) {
  const Vector3d a0(0, 2.5, 0), a1(0, -2.5, 0), down(0, 0, cfg.wires.length_m);
  MaterialNet n = make_material_net(cfg, a1 + down, a0 + down, Vector3d::Zero());
  n.net.cord(0).point_m = a0;
  n.net.cord(1).point_m = a1;
  return n;
}

// Air-like damping (rate per second) so that a static state is reached.
void damp_all(MassSpringNet& net, double rate_per_s) {
  auto& f = net.external_force_n();
  for (std::size_t k = 0; k < net.size(); ++k) f[k] = -rate_per_s * net.mass_kg()[k] * net.v()[k];
}

double total_mass(const MassSpringNet& net) {
  double m = 0;
  for (double mk : net.mass_kg()) m += mk;
  return m;
}

// Mean period of upward zero crossings of s(t) - mean(s) (linear interpolation).
double period_s(const std::vector<double>& s, double dt) {
  double mean = 0;
  for (double v : s) mean += v;
  mean /= static_cast<double>(s.size());
  std::vector<double> up;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i - 1] - mean < 0 && s[i] - mean >= 0) up.push_back((i - 1 + (mean - s[i - 1]) / (s[i] - s[i - 1])) * dt);
  if (up.size() < 2) return 0.0;
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

// The oscillating root s = -sigma + i omega_d of a mass m on a viscoelastic element of backbone k
// and arms `arms`: m s^2 + k E(s) / k = 0 (Newton from the undamped i sqrt(k / m)).
std::complex<double> oscillating_root(double m, double k, const MaxwellArms& arms) {
  std::complex<double> s(0.0, std::sqrt(k / m));
  for (int it = 0; it < 50; ++it) {
    std::complex<double> f = m * s * s + k * relative_modulus(arms, s), df = 2.0 * m * s;
    for (int i = 0; i < arms.count; ++i) {
      const double tau = arms.relaxation_s[i];
      df += k * arms.stiffness_ratio[i] * tau / ((1.0 + s * tau) * (1.0 + s * tau));
    }
    s -= f / df;
  }
  return s;
}

MaxwellArms twine_arms() {
  const auto& m = SimConfig{}.net.material;
  return maxwell_arms_for(m.loss_factor, m.loss_reference_hz, m.loss_band_low_hz, m.loss_band_high_hz);
}

MaxwellArms cord_arms() {
  const auto& m = SimConfig{}.wires.material;
  return maxwell_arms_for(m.loss_factor, m.loss_reference_hz, m.loss_band_low_hz, m.loss_band_high_hz);
}

}  // namespace

TEST(NetMaterial, StiffnessFollowsTheMaterialNotTheResolution) {
  // k = EA_strip / L: an interior tie of a square cell is EA_twine / mesh_bar at any resolution
  // (its loading stiffness: the backbone plus the slipping knot friction, (1 + zeta) k_backbone);
  // a top tie also holds the headrope, (EA_twine (dy / 2) / mesh_bar + EA_rope) / dx.
  for (auto [nx, ny] : {std::pair{11, 7}, {21, 13}, {41, 25}}) {
    SimConfig cfg;
    cfg.net.nodes_across = nx;
    cfg.net.nodes_down = ny;
    const MaterialNet n = hung_net(cfg);
    const auto& mat = cfg.net.material;
    const double k_interior = mat.twine_ea_n / mat.mesh_bar_m;
    const double dx = cfg.net.width_m / (nx - 1), dy = cfg.net.height_m / (ny - 1);
    const double k_top = (mat.twine_ea_n * 0.5 * dy / mat.mesh_bar_m + cfg.net.headrope.ea_n) / dx;
    double k_max = 0, m = 0;
    int top_ties = 0;
    for (std::size_t i = 0; i < n.net.ties().size(); ++i) {
      const Tie& t = n.net.ties()[i];
      const double zeta = n.net.tie_knots().empty() ? 0.0 : n.net.tie_knots()[i].friction_ratio;
      if (t.a < static_cast<std::uint32_t>(nx) && t.b < static_cast<std::uint32_t>(nx)) {  // both on the top row
        EXPECT_NEAR(t.k_npm * (1.0 + zeta), k_top, 1e-9 * k_top) << nx << "x" << ny << " top tie " << t.a;
        ++top_ties;
        continue;
      }
      k_max = std::max(k_max, t.k_npm * (1.0 + zeta));
    }
    EXPECT_EQ(top_ties, nx - 1);
    EXPECT_NEAR(k_max, k_interior, 1e-9 * k_interior) << nx << "x" << ny;
    double top_kg = 0;
    for (int ix = 0; ix < nx; ++ix) top_kg += n.net.mass_kg()[static_cast<std::size_t>(ix)];
    const double netting_kgpm2 = cfg.net.areal_density_kgpm2 - cfg.net.headrope.linear_density_kgpm / cfg.net.height_m;
    const double cords_kg = 2 * cfg.wires.material.linear_density_kgpm * cfg.wires.length_m;
    EXPECT_NEAR(top_kg, netting_kgpm2 * cfg.net.width_m * 0.5 * dy + cfg.net.headrope.linear_density_kgpm * cfg.net.width_m + cords_kg,
                1e-12);
    m = total_mass(n.net);
    EXPECT_NEAR(m, cfg.net_mass_kg() + 2 * cfg.wires.material.linear_density_kgpm * cfg.wires.length_m, 1e-12);
    EXPECT_NEAR(n.net.cords()[0].k_npm, cfg.wires.material.ea_n / cfg.wires.length_m, 1e-9);
  }
}

TEST(NetMaterial, StaticHangTensionEqualsTheWeight) {
  SimConfig cfg;
  MaterialNet n = hung_net(cfg);
  for (int k = 0; k < 20000; ++k) {
    damp_all(n.net, 3.0);
    n.net.advance(kH, Vector3d(0, 0, kG));
  }
  const double weight = total_mass(n.net) * kG;
  const double fz = n.net.cords()[0].mean_force_n.z() + n.net.cords()[1].mean_force_n.z();
  EXPECT_NEAR(fz, weight, 0.005 * weight);
  RecordProperty("static_hang_n", std::to_string(fz) + " vs " + std::to_string(weight));
  // Symmetric: each cord carries half.
  EXPECT_NEAR(n.net.cords()[0].mean_force_n.z(), 0.5 * weight, 0.005 * 0.5 * weight);
  for (const auto& v : n.net.v()) EXPECT_LT(v.norm(), 1e-3);
}

TEST(NetMaterial, StaticShapeConvergesUnderRefinement) {
  // The top edge's sag at mid-span, coarse vs twice as fine vs four times as fine.
  double sag[3] = {0, 0, 0};
  int idx = 0;
  for (auto [nx, ny] : {std::pair{11, 7}, {21, 13}, {41, 25}}) {
    SimConfig cfg;
    cfg.net.nodes_across = nx;
    cfg.net.nodes_down = ny;
    MaterialNet n = hung_net(cfg);
    for (int k = 0; k < 15000; ++k) {
      damp_all(n.net, 3.0);
      n.net.advance(kH, Vector3d(0, 0, kG));
    }
    sag[idx++] = n.net.x()[static_cast<std::size_t>(nx / 2)].z() - n.net.x()[n.corner_node[0]].z();
  }
  EXPECT_GT(sag[0], 0.02);
  EXPECT_NEAR(sag[1], sag[2], 0.05 * sag[2]);
  EXPECT_NEAR(sag[0], sag[2], 0.10 * sag[2]);
  RecordProperty("sag_m", std::to_string(sag[0]) + " " + std::to_string(sag[1]) + " " + std::to_string(sag[2]));
}

TEST(NetMaterial, CordMassSpringFrequencyIsTheViscoelasticRoot) {
  // The aircraft's mass hanging on one cord of the default material. Its backbone k is the
  // relaxed stiffness; at 26 Hz the Maxwell arms stiffen it (storage modulus E'(f) > k), so the
  // closed form is the oscillating root of m s^2 + k E(s)/k = 0, f = Im(s) / 2 pi (above
  // sqrt(k / m) / 2 pi).
  SimConfig cfg;
  const double m = cfg.aircraft.mass_kg, L = cfg.wires.length_m;
  const double k = cfg.wires.stiffness_npm();
  const MaxwellArms arms = cord_arms();
  const double z_static = L + m * kG / k;
  MassSpringNet net({Vector3d(0, 0, z_static + 0.2 * m * kG / k)}, {m}, {});
  net.add_cord(Cord{0, L, k, Knot{}, arms});
  std::vector<double> z;
  for (int s = 0; s < 400; ++s) {
    net.advance(kH, Vector3d(0, 0, kG));
    z.push_back(net.x()[0].z());
  }
  const std::complex<double> root = oscillating_root(m, k, arms);
  const double f_expect = root.imag() / (2 * std::numbers::pi);
  const double f_elastic = std::sqrt(k / m) / (2 * std::numbers::pi);
  const double f_sim = 1.0 / period_s(z, kH);
  EXPECT_NEAR(f_sim, f_expect, 0.02 * f_expect) << "sqrt(k/m) / 2 pi = " << f_elastic;
  EXPECT_GT(f_expect, 1.02 * f_elastic);  // the stiffening is larger than the bound: the test can tell
  RecordProperty("cord_mass_frequency_hz", std::to_string(f_sim) + " vs " + std::to_string(f_expect) + " (elastic " +
                                               std::to_string(f_elastic) + ")");
}

TEST(NetMaterial, CordSnapLoadOfAFallingMass) {
  // The aircraft's mass falling freely onto one default cord from h above its taut length (no
  // material damping, so energy is conserved): m g (h + x) = k x^2 / 2 gives the snap load
  // F = m g + sqrt((m g)^2 + k m v^2), v^2 = 2 g h (~ m g + v sqrt(k m) for a hard snap). The
  // peak load of a slack-taut catch follows from the impact speed and sqrt(k m), at 1 and 2 kHz.
  SimConfig cfg;
  const double m = cfg.aircraft.mass_kg, L = cfg.wires.length_m, k = cfg.wires.stiffness_npm();
  for (double h_fall : {0.2, 1.0}) {
    const double v2 = 2 * kG * h_fall;
    const double f_expect = m * kG + std::sqrt(m * kG * m * kG + k * m * v2);
    for (double step : {kH, 0.5 * kH}) {
      MassSpringNet net({Vector3d(0, 0, L - h_fall)}, {m}, {});
      net.add_cord(Cord{0, L, k});
      double peak = 0;
      for (int s = 0; s < static_cast<int>(1.0 / step); ++s) {
        net.advance(step, Vector3d(0, 0, kG));
        peak = std::max(peak, net.cords()[0].mean_tension_n);
      }
      EXPECT_NEAR(peak, f_expect, 0.02 * f_expect) << "fall " << h_fall << " m, step " << step << " s";
      RecordProperty("snap_" + std::to_string(h_fall) + "m_" + std::to_string(step) + "s",
                     std::to_string(peak) + " vs " + std::to_string(f_expect));
    }
  }
}

// One strip of twine, L long, as n_ties ties in a chain (the strip's own mass, 2 g, on the inner
// nodes), fixed at one end, the aircraft's mass on the other. Each tie loads at EA / its length
// times k_scale, with the viscoelastic law `arms` and a knot from `hy` when given.
constexpr double kStripEa = 4250.0, kStripL = 1.0, kStripMass = 3.0, kStripV0 = 2.0, kStripTwineKg = 0.002;
MassSpringNet make_strip(int n_ties, double k_scale, const MaxwellArms& arms, const Hysteresis* hy) {
  std::vector<Vector3d> x;
  std::vector<double> m;
  std::vector<Tie> ties;
  std::vector<Knot> knots;
  const double seg = kStripL / n_ties;
  for (int i = 0; i <= n_ties; ++i) {
    x.emplace_back(i * seg, 0, 0);
    m.push_back(i == 0 ? 0.0 : (i == n_ties ? kStripMass : kStripTwineKg / (n_ties - 1)));
    if (i == 0) continue;
    const double k_load = kStripEa / seg;
    ties.push_back({static_cast<std::uint32_t>(i - 1), static_cast<std::uint32_t>(i), seg, k_load * k_scale});
    if (hy != nullptr) knots.push_back(knot_for(*hy, k_load));
  }
  return MassSpringNet(x, m, ties, knots, arms);
}

// Pulls the strip's mass out at v0 with no gravity for one load-unload cycle (0.2 s).
// Returns {loading k x the strip's peak stretch, the mass's rebound speed}.
std::array<double, 2> pull_cycle(MassSpringNet& net, double step_s) {
  std::vector<Vector3d> v(net.x().size(), Vector3d::Zero());
  v.back() = Vector3d(kStripV0, 0, 0);
  net.set_velocities(v);
  double peak = 0;
  for (int s = 0; s < static_cast<int>(0.2 / step_s); ++s) {
    net.advance(step_s, Vector3d::Zero());
    peak = std::max(peak, (net.x().back().x() - kStripL) * kStripEa / kStripL);
  }
  return {peak, -net.v().back().x()};
}

// The strip with knot hysteresis of loss psi (and no dashpot).
std::array<double, 2> hysteresis_cycle(double psi, int n_ties, double step_s) {
  const Hysteresis hy = hysteresis_for_loss(psi, SimConfig{}.net.material.reversal_stiffness_ratio);
  MassSpringNet net = make_strip(n_ties, hy.backbone_scale, MaxwellArms{}, &hy);
  return pull_cycle(net, step_s);
}

TEST(NetMaterial, HysteresisLosesTheStatedFractionPerCycle) {
  // Knotted twine returns 1 - psi of the work of a load-unload cycle (docs/SIMULATOR.md,
  // "Material model"): the mass leaves at v1 = v0 sqrt(1 - psi), whatever the resolution of the
  // strip and the physics step. The loading branch is the material's k: the stretch peaks at
  // v0 sqrt(m / k) (as without hysteresis).
  constexpr double kV0 = 2.0, kK = 4250.0, kMass = 3.0;
  for (double psi : {0.3, 0.5}) {
    for (int n_ties : {1, 8}) {
      for (double step : {kH, 0.5 * kH}) {
        const auto [peak_n, v1] = hysteresis_cycle(psi, n_ties, step);
        const double v1_expect = kV0 * std::sqrt(1.0 - psi);
        const double peak_expect = kV0 * std::sqrt(kK * kMass);  // k * max stretch
        EXPECT_NEAR(v1, v1_expect, 0.02 * v1_expect) << "psi " << psi << ", " << n_ties << " ties, step " << step;
        EXPECT_NEAR(peak_n, peak_expect, 0.02 * peak_expect) << "psi " << psi << ", " << n_ties << " ties, step " << step;
        RecordProperty("hysteresis_psi" + std::to_string(psi) + "_n" + std::to_string(n_ties) + "_h" + std::to_string(step),
                       "v1 " + std::to_string(v1) + " vs " + std::to_string(v1_expect) + ", k*stretch " + std::to_string(peak_n) +
                           " vs " + std::to_string(peak_expect));
      }
    }
  }
  // Without hysteresis the cycle is elastic (the test can tell the two apart).
  EXPECT_NEAR(hysteresis_cycle(0.0, 8, kH)[1], kV0, 0.01 * kV0);
  // The closed form the material inverts: the loop of the friction found loses psi.
  for (double r : {2.5, 3.0, 6.0}) {
    const Hysteresis hy = hysteresis_for_loss(0.5, r);
    EXPECT_NEAR(hysteresis_cycle_loss(hy.friction_ratio, r), 0.5, 1e-9) << "reversal ratio " << r;
    EXPECT_NEAR(hy.backbone_scale + hy.slip_scale, r, 1e-9);  // tangent after a reversal = r k_load
  }
  EXPECT_THROW(hysteresis_for_loss(0.7, 3.0), std::invalid_argument);  // beyond 1 - 1/r
}

TEST(NetMaterial, HysteresisOfCordsAndHooksToo) {
  // The same cycle through the two other element kinds that carry a knot: a cord (node to a
  // fixed rigid point) and a hook tie (rigid point to a net point, here one node), each with the
  // aircraft's mass on the net side: v1 = v0 sqrt(1 - psi) at 1 and 2 kHz.
  constexpr double kK = 4250.0, kL = 1.0, kMass = 3.0, kV0 = 2.0, kPsi = 0.5;
  const Hysteresis hy = hysteresis_for_loss(kPsi, 3.0);
  for (bool hook : {false, true}) {
    for (double step : {kH, 0.5 * kH}) {
      MassSpringNet net({Vector3d(kL, 0, 0)}, {kMass}, {});
      if (hook) {
        const HookLeg leg{0, kL, kK * hy.backbone_scale, knot_for(hy, kK)};
        net.add_hook(Vector3d::Zero(), Vector3d::Zero(), {&leg, 1});
      } else {
        net.add_cord(Cord{0, kL, kK * hy.backbone_scale, knot_for(hy, kK)});
      }
      net.set_velocity(Vector3d(kV0, 0, 0));
      double peak_n = 0;
      for (int s = 0; s < static_cast<int>(0.2 / step); ++s) {
        net.advance(step, Vector3d::Zero());
        peak_n = std::max(peak_n, hook ? net.leg_mean_tension_n(0, 0) : net.cords()[0].mean_tension_n);
      }
      const double v1_expect = kV0 * std::sqrt(1.0 - kPsi), peak_expect = kV0 * std::sqrt(kK * kMass);
      EXPECT_NEAR(-net.v()[0].x(), v1_expect, 0.02 * v1_expect) << (hook ? "hook" : "cord") << ", step " << step;
      // The load cell and the hook see the tension with the knot's share in it.
      EXPECT_NEAR(peak_n, peak_expect, 0.02 * peak_expect) << (hook ? "hook" : "cord") << ", step " << step;
    }
  }
}

// One cycle of the strip with the viscoelastic loss only: the fraction of the kinetic energy lost.
double viscoelastic_cycle_loss(int n_ties, double step_s, const MaxwellArms& arms) {
  MassSpringNet net = make_strip(n_ties, 1.0, arms, nullptr);
  const double v1 = pull_cycle(net, step_s)[1];
  return 1.0 - v1 * v1 / (kStripV0 * kStripV0);
}

// The exact response of the mass m on one viscoelastic element (backbone k, arms) pulled out at
// v0 from rest, arms relaxed: z = (x, v, q_1..q_N) with x' = v, v' = -(k / m)(x + sum q_i),
// q_i' = g_i v - q_i / tau_i, so z(t) = V e^{Lambda t} V^-1 z0; the mass leaves where the tension
// k (x + sum q_i) returns to zero (pull-only) and coasts. Returns the fraction of energy lost.
double released_cycle_loss(double m, double k, const MaxwellArms& arms, double v0) {
  const int n = 2 + arms.count;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a(0, 1) = 1.0;
  a(1, 0) = -k / m;
  for (int i = 0; i < arms.count; ++i) {
    a(1, 2 + i) = -k / m;
    a(2 + i, 1) = arms.stiffness_ratio[i];
    a(2 + i, 2 + i) = -1.0 / arms.relaxation_s[i];
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  const Eigen::MatrixXcd vecs = es.eigenvectors();
  const Eigen::VectorXcd lambda = es.eigenvalues();
  Eigen::VectorXcd z0 = Eigen::VectorXcd::Zero(n);
  z0[1] = v0;
  const Eigen::VectorXcd c = vecs.partialPivLu().solve(z0);
  auto state = [&](double t) -> Eigen::VectorXd {
    const Eigen::VectorXcd modes = (lambda * t).array().exp().matrix().cwiseProduct(c);
    return (vecs * modes).real();
  };
  auto tension = [&](double t) {
    const Eigen::VectorXd z = state(t);
    return z[0] + z.tail(arms.count).sum();
  };
  constexpr double kScan = 1e-4;
  double lo = kScan;
  while (tension(lo + kScan) > 0) lo += kScan;
  double hi = lo + kScan;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tension(mid) > 0 ? lo : hi) = mid;
  }
  const double v1 = state(lo)[1];
  return 1.0 - v1 * v1 / (v0 * v0);
}

TEST(NetMaterial, ViscoelasticLossIsTheSameAtAnyResolution) {
  // n equal viscoelastic ties in series are one element of the same law (the strain splits
  // evenly; the interior nodes carry 2 g against 3 kg), so the strip loses the same fraction per
  // cycle as one tie, and one tie loses what the exact solution of the mass on one generalized
  // Maxwell element loses (released_cycle_loss). The Kelvin-Voigt dashpot, applied as an implicit
  // impulse per tie, lost 16.9 / 7.5 / 2.2 / 0.56 % here (1 / 2 / 8 / 32 ties): it could not act
  // through the light interior nodes.
  const MaxwellArms arms = twine_arms();
  const double closed = released_cycle_loss(kStripMass, kStripEa / kStripL, arms, kStripV0);
  const double one = viscoelastic_cycle_loss(1, kH, arms);
  EXPECT_NEAR(one, closed, 0.02 * closed);
  std::string measured = std::to_string(one);
  for (int n : {2, 8, 32}) {
    const double loss = viscoelastic_cycle_loss(n, kH, arms);
    EXPECT_NEAR(loss, one, 0.1 * one) << n << " ties";
    measured += " " + std::to_string(loss);
  }
  const double fine_2khz = viscoelastic_cycle_loss(8, 0.5 * kH, arms);
  EXPECT_NEAR(fine_2khz, one, 0.1 * one) << "8 ties, 2 kHz";
  EXPECT_LT(viscoelastic_cycle_loss(8, kH, MaxwellArms{}), 1e-3);  // no arms: elastic
  // The linear mode alone (no release) would lose 1 - exp(-2 pi sigma / omega_d): the pull-only
  // release is part of the element, and the test can tell the two apart.
  const std::complex<double> root = oscillating_root(kStripMass, kStripEa / kStripL, arms);
  EXPECT_GT(1.0 - std::exp(-2.0 * std::numbers::pi * -root.real() / root.imag()), 1.1 * closed);
  RecordProperty("viscoelastic_cycle_loss_1_2_8_32", measured + ", 8 ties 2 kHz " + std::to_string(fine_2khz) +
                                                         " vs closed form " + std::to_string(closed));
}

// Drives one element (a cord, or a hook tie on one node) sinusoidally, e = e0 + A sin(omega t),
// from its rigid end (the node is fixed) and returns its loss factor from the tension's first
// harmonic: in phase E' k A, in quadrature E'' k A, eta = E'' / E'.
double driven_loss_factor(bool hook, const MaxwellArms& arms, double f_hz) {
  constexpr double kK = 4250.0, kL = 1.0, kAmp = 1e-3, kSamples = 400;
  const double e0 = kAmp * (2.0 + arms.instantaneous_ratio()), w = 2 * std::numbers::pi * f_hz, step = 1.0 / (kSamples * f_hz);
  // Massless: fixed. A hook's leg is the net's twine: its law is the net's.
  MassSpringNet net({Vector3d::Zero()}, {0.0}, {}, {}, hook ? arms : MaxwellArms{});
  if (hook) {
    const HookLeg leg{0, kL, kK, Knot{}};
    net.add_hook(Vector3d::Zero(), Vector3d::Zero(), {&leg, 1});
  } else {
    net.add_cord(Cord{0, kL, kK, Knot{}, arms});
  }
  auto extension = [&](int i) { return e0 + kAmp * std::sin(w * i * step); };
  // Ten times the slowest relaxation time to forget the start, then ten cycles.
  const int warm = static_cast<int>(std::ceil(10.0 * arms.relaxation_s[0] * f_hz)) * static_cast<int>(kSamples);
  const int cycles = 10 * static_cast<int>(kSamples);
  double in_phase = 0, quadrature = 0;
  for (int i = 0; i < warm + cycles; ++i) {
    const double x0 = -(kL + extension(i)), x1 = -(kL + extension(i + 1));
    const Vector3d p(x0, 0, 0), v((x1 - x0) / step, 0, 0);
    if (hook) {
      net.move_hook(0, p, v);
    } else {
      net.cord(0).point_m = p;
      net.cord(0).point_mps = v;
    }
    net.advance(step, Vector3d::Zero());  // one sub-step: the tension at the step's start
    const double tension = hook ? net.leg_mean_tension_n(0, 0) : net.cords()[0].mean_tension_n;
    if (i < warm) continue;
    in_phase += tension * std::sin(w * i * step);
    quadrature += tension * std::cos(w * i * step);
  }
  return quadrature / in_phase;
}

TEST(NetMaterial, ElementLossFactorFollowsTheGeneralizedMaxwellClosedForm) {
  // The fit (net_material.h, maxwell_arms_for): one arm per decade of 1 Hz - 1 kHz, eta exactly
  // the material's at 1, 10, 100, 1000 Hz and within -12 % / +4 % of it between; and one driven
  // element (cord and hook tie, the explicit arms integrated exactly per sub-step) has the
  // closed form's loss factor at every frequency of the band.
  for (const auto& [arms, eta] : {std::pair{twine_arms(), SimConfig{}.net.material.loss_factor},
                                  std::pair{cord_arms(), SimConfig{}.wires.material.loss_factor}}) {
    ASSERT_EQ(arms.count, 4);
    for (double f : {1.0, 10.0, 100.0, 1000.0}) EXPECT_NEAR(loss_factor_at(arms, f), eta, 1e-9 * eta) << f << " Hz";
    for (double f = 1.0; f <= 1000.0; f *= std::pow(10.0, 0.05)) {
      EXPECT_GT(loss_factor_at(arms, f), 0.88 * eta) << f << " Hz";
      EXPECT_LT(loss_factor_at(arms, f), 1.04 * eta) << f << " Hz";
    }
    EXPECT_LT(loss_factor_at(arms, 1e5), 0.2 * eta);  // it does fall off outside the band
  }
  const MaxwellArms arms = twine_arms();
  for (bool hook : {false, true}) {
    for (double f : {1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0}) {
      const double eta_sim = driven_loss_factor(hook, arms, f), eta_closed = loss_factor_at(arms, f);
      EXPECT_NEAR(eta_sim, eta_closed, 0.01 * eta_closed) << (hook ? "hook" : "cord") << ", " << f << " Hz";
      RecordProperty(std::string(hook ? "hook" : "cord") + "_loss_factor_" + std::to_string(f) + "hz",
                     std::to_string(eta_sim) + " vs " + std::to_string(eta_closed));
    }
  }
  // Bounds of the fit: no loss, no arms; too high a loss over the band, an error.
  EXPECT_EQ(maxwell_arms_for(0.0, 10, 1, 1000).count, 0);
  EXPECT_EQ(maxwell_arms_for(0.3, 10, 10, 10).count, 1);
  EXPECT_THROW(maxwell_arms_for(1.0, 10, 1, 1000), std::invalid_argument);
  EXPECT_THROW(maxwell_arms_for(0.1, 10, 20, 1000), std::invalid_argument);  // the band misses f_ref
}

TEST(NetMaterial, HungNetAndAircraftPendulumPeriod) {
  // The net with the aircraft's mass at its centre, hung from two fixed points, swinging normal to
  // its plane about the axis through the points: a compound pendulum, T = 2 pi sqrt(I / (M g d)).
  SimConfig cfg;
  MaterialNet n = hung_net(cfg);
  const std::size_t centre = static_cast<std::size_t>(cfg.net.nodes_across / 2 + (cfg.net.nodes_down / 2) * cfg.net.nodes_across);
  std::vector<double> mass = n.net.mass_kg();
  mass[centre] += cfg.aircraft.mass_kg;
  MassSpringNet net(n.net.x(), mass, n.net.ties(), n.net.tie_knots(), n.net.tie_arms());
  for (const Cord& c : n.net.cords()) net.add_cord(c);
  for (int k = 0; k < 20000; ++k) {
    damp_all(net, 3.0);
    net.advance(kH, Vector3d(0, 0, kG));
  }
  // Closed form from the settled shape: axis = the y axis through the attachment points (z = 0).
  double I = 0, Md = 0;
  for (std::size_t k = 0; k < net.size(); ++k) {
    I += mass[k] * (net.x()[k].x() * net.x()[k].x() + net.x()[k].z() * net.x()[k].z());
    Md += mass[k] * net.x()[k].z();
  }
  const double T_expect = 2 * std::numbers::pi * std::sqrt(I / (kG * Md));
  // Small swing, no air: every node starts with the velocity of a rotation at 0.05 rad/s about
  // the axis (v = w x r).
  auto& f = net.external_force_n();
  std::fill(f.begin(), f.end(), Vector3d::Zero());
  std::vector<Vector3d> v0(net.size());
  for (std::size_t k = 0; k < net.size(); ++k) v0[k] = Vector3d(0, 0.05, 0).cross(net.x()[k]);
  net.set_velocities(v0);
  std::vector<double> xs;
  for (int k = 0; k < 8000; ++k) {
    net.advance(kH, Vector3d(0, 0, kG));
    xs.push_back(net.x()[centre].x());
  }
  const double T_sim = period_s(xs, kH);
  EXPECT_NEAR(T_sim, T_expect, 0.02 * T_expect);
  RecordProperty("pendulum_period_s", std::to_string(T_sim) + " vs " + std::to_string(T_expect));
}

TEST(ImpactModel, PaperNominalNumbersByHand) {
  // Paper §V: m_f = 3 kg at 15 m/s into the 0.675 kg net at 7 m/s, along x.
  ImpactBodies b;
  b.aircraft_mass_kg = 3.0;
  b.net_mass_kg = 0.675;
  b.aircraft_velocity_mps = {15, 0, 0};
  b.net_velocity_mps = {7, 0, 0};
  b.aircraft_inertia_kgm2 = {{{0.18, 0, 0}, {0, 0.15, 0}, {0, 0, 0.32}}};
  b.net_inertia_kgm2 = {{{1.9125, 0, 0}, {0, 0.50625, 0}, {0, 0, 1.40625}}};
  b.aircraft_rate_radps = {0.5, 0, 0};
  const ImpactModelResult r = impact_model(b, 0.25);
  // (21) P = 45 + 4.725 = 49.725; (23) v+ = 49.725 / 3.675 = 13.5306.
  EXPECT_NEAR(r.momentum_kgmps[0], 49.725, 1e-12);
  EXPECT_NEAR(r.common_velocity_mps[0], 13.530612244898, 1e-9);
  // (25) J_n = 0.675 (13.5306 - 7) = 4.40816; average over 0.25 s = 17.633 N.
  EXPECT_NEAR(r.net_impulse_ns[0], 4.408163265306, 1e-9);
  EXPECT_NEAR(r.average_force_n[0], 17.632653061224, 1e-9);
  // (26) as printed: ((m_f + m_n) v+ - m_n v_n-) / dt = m_f v_f- / dt = 180 N.
  EXPECT_NEAR(r.average_force_as_printed_n[0], 180.0, 1e-9);
  // (22, 24) L = 0.18 * 0.5 = 0.09; w+ = 0.09 / (0.18 + 1.9125) = 0.0430108.
  EXPECT_NEAR(r.angular_momentum_kgm2ps[0], 0.09, 1e-12);
  EXPECT_NEAR(r.common_rate_radps[0], 0.09 / 2.0925, 1e-12);
  EXPECT_NEAR(r.net_angular_impulse_nms[0], 1.9125 * 0.09 / 2.0925, 1e-12);
  EXPECT_DOUBLE_EQ(r.common_velocity_mps[1], 0.0);
}

TEST(ImpactModel, OffCentreHitByHand) {
  // 3 kg at 15 m/s along x, 1 m right (+y) of the 0.675 kg net's centre (at rest), no spins:
  // c = (0, 3/3.675, 0); L_z = m_f (d_f x v_f)_z = -3 * (1 - 0.81633) * 15 = -8.2653 (d_f along +y, v along +x);
  // the net's orbital term is 0 (at rest); so L_c = (0, 0, -3 * 0.183673 * 15).
  ImpactBodies b;
  b.aircraft_mass_kg = 3.0;
  b.net_mass_kg = 0.675;
  b.aircraft_velocity_mps = {15, 0, 0};
  b.aircraft_inertia_kgm2 = {{{0.18, 0, 0}, {0, 0.15, 0}, {0, 0, 0.32}}};
  b.net_inertia_kgm2 = {{{1.9125, 0, 0}, {0, 0.50625, 0}, {0, 0, 1.40625}}};
  b.aircraft_position_m = {0, 1, 0};
  const ImpactModelResult r = impact_model(b, 0.25);
  const double c = 3.0 / 3.675, df = 1.0 - c, dn = -c;
  const double Lz = -3.0 * df * 15.0;
  EXPECT_NEAR(r.angular_momentum_about_com_kgm2ps[2], Lz, 1e-9);
  EXPECT_NEAR(r.angular_momentum_about_com_kgm2ps[0], 0.0, 1e-12);
  // About z: I_zz = 0.32 + 1.40625 + 3 df^2 + 0.675 dn^2.
  const double Izz = 0.32 + 1.40625 + 3.0 * df * df + 0.675 * dn * dn;
  EXPECT_NEAR(r.common_rate_about_com_radps[2], Lz / Izz, 1e-9);
  // Eq. 22/24 as printed: no spins, so no angular momentum and no common rate.
  EXPECT_DOUBLE_EQ(r.angular_momentum_kgm2ps[2], 0.0);
  EXPECT_DOUBLE_EQ(r.common_rate_radps[2], 0.0);
  // Coincident centres of mass: the complete form is the printed one.
  b.aircraft_position_m = {0, 0, 0};
  b.aircraft_rate_radps = {0.5, 0, 0};
  const ImpactModelResult r0 = impact_model(b, 0.25);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r0.common_rate_about_com_radps[i], r0.common_rate_radps[i], 1e-12);
}
