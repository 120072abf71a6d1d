#include "netrec/sim/net_material.h"

#include "netrec/sim/net_geometry.h"

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace netrec::sim::detail {

using Eigen::Vector3d;

MaxwellArms maxwell_arms_for(double eta, double f_ref, double f_lo, double f_hi) {
  MaxwellArms arms;
  if (eta <= 0) return arms;
  if (!(f_lo > 0 && f_lo <= f_ref && f_ref <= f_hi))
    throw std::invalid_argument("the loss band [" + std::to_string(f_lo) + ", " + std::to_string(f_hi) +
                                "] Hz must contain the reference frequency " + std::to_string(f_ref) + " Hz");
  // Decades below and above f_ref inside the band (a hair of slack for band edges on the grid).
  constexpr double kSlack = 1e-9;
  const int below = static_cast<int>(std::floor(std::log10(f_ref / f_lo) + kSlack));
  const int above = static_cast<int>(std::floor(std::log10(f_hi / f_ref) + kSlack));
  const int n = below + above + 1;
  if (n > MaxwellArms::kMaxArms)
    throw std::invalid_argument("the loss band spans " + std::to_string(n) + " decades; at most " +
                                std::to_string(MaxwellArms::kMaxArms) + " arms (one per decade)");
  arms.count = n;
  for (int i = 0; i < n; ++i) arms.relaxation_s[i] = 1.0 / (2.0 * std::numbers::pi * f_ref * std::pow(10.0, i - below));
  // Collocation: eta(omega_j) = eta at each arm's own frequency omega_j = 1 / tau_j.
  Eigen::MatrixXd a(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = arms.relaxation_s[i] / arms.relaxation_s[j];
      a(j, i) = (x - eta * x * x) / (1.0 + x * x);
    }
  const Eigen::VectorXd g = a.fullPivLu().solve(Eigen::VectorXd::Constant(n, eta));
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(g[i]) || g[i] <= 0)
      throw std::invalid_argument("a loss factor of " + std::to_string(eta) + " cannot be held by one Maxwell arm per decade over [" +
                                  std::to_string(f_lo) + ", " + std::to_string(f_hi) + "] Hz (a lower loss or a narrower band can)");
    arms.stiffness_ratio[i] = g[i];
  }
  return arms;
}

std::complex<double> relative_modulus(const MaxwellArms& arms, std::complex<double> s) {
  std::complex<double> e = 1.0;
  for (int i = 0; i < arms.count; ++i) e += arms.stiffness_ratio[i] * s * arms.relaxation_s[i] / (1.0 + s * arms.relaxation_s[i]);
  return e;
}

double loss_factor_at(const MaxwellArms& arms, double f_hz) {
  const std::complex<double> e = relative_modulus(arms, {0.0, 2.0 * std::numbers::pi * f_hz});
  return e.imag() / e.real();
}

double hysteresis_cycle_loss(double zeta, double r) {
  // In units of the backbone k and the cycle's peak extension: loading pulls (1 + zeta) e; the
  // reversal sticks with tangent 1 + n (n = k_slip / k) down to e1, where the slider slips
  // backwards, then (1 - zeta) e to zero.
  const double n = r * (1.0 + zeta) - 1.0;
  const double e1 = (n - zeta) / (n + zeta);
  auto sticking_work = [&](double e) { return 0.5 * (1.0 + n) * e * e + (zeta - n) * e; };
  const double returned = sticking_work(1.0) - sticking_work(e1) + 0.5 * (1.0 - zeta) * e1 * e1;
  return 1.0 - returned / (0.5 * (1.0 + zeta));
}

Hysteresis hysteresis_for_loss(double psi, double r) {
  if (psi <= 0) return {};
  if (psi >= 1.0 - 1.0 / r)
    throw std::invalid_argument("hysteresis loss " + std::to_string(psi) + " needs a reversal stiffness ratio above " +
                                std::to_string(1.0 / (1.0 - psi)));
  // The loss grows monotonically with zeta from 0 to 1 - 1 / r (zeta -> 1): bisection.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hysteresis_cycle_loss(mid, r) < psi ? lo : hi) = mid;
  }
  const double zeta = 0.5 * (lo + hi);
  const double n = r * (1.0 + zeta) - 1.0;
  return {zeta, 1.0 / (1.0 + zeta), n / (1.0 + zeta)};
}

Knot knot_for(const Hysteresis& h, double k_load_npm) {
  Knot k;
  k.friction_ratio = h.friction_ratio;
  k.slip_k_npm = h.slip_scale * k_load_npm;
  return k;
}

MaterialNet make_material_net(const SimConfig& cfg, const Vector3d& top_left, const Vector3d& top_right,
                              const Vector3d& v0) {
  // Each node carries the twine of its tributary area (edge nodes half, corners a quarter). A tie
  // stands for the strip of twines of its tributary width: the square-hung mesh has
  // width / mesh_bar twines in parallel, so EA_strip = EA_twine * width / bar and
  // k = EA_strip / L_tie. No diagonals: a square mesh has no shear stiffness. The top ties also
  // hold the headrope, k = (EA_strip + EA_rope) / L_tie, and the top nodes its mass by tributary
  // length, taken out of the net's areal mass (the finished net's figure).
  const auto& nc = cfg.net;
  const auto& rope = nc.headrope;
  const auto& mat = nc.material;
  const int nx = nc.nodes_across, ny = nc.nodes_down;
  const NetGrid grid = grid_of(nc);
  const double dx = grid.spacing_across_m, dy = grid.spacing_down_m;
  const MaxwellArms arms = maxwell_arms_for(mat.loss_factor, mat.loss_reference_hz, mat.loss_band_low_hz, mat.loss_band_high_hz);
  const Hysteresis hy = hysteresis_for_loss(mat.hysteresis_loss, mat.reversal_stiffness_ratio);
  const Vector3d down(0, 0, nc.height_m);
  auto tributary = [](int i, int n, double d) { return (i == 0 || i == n - 1) ? 0.5 * d : d; };
  auto id = [nx](int ix, int iy) { return static_cast<std::uint32_t>(ix + iy * nx); };
  const double rope_kg = rope.linear_density_kgpm * nc.width_m;
  const double netting_kgpm2 = nc.areal_density_kgpm2 - rope_kg / (nc.width_m * nc.height_m);
  std::vector<Vector3d> x0(static_cast<std::size_t>(nx * ny));
  std::vector<double> m0(x0.size());
  std::vector<Tie> ties;
  std::vector<Knot> knots;  // one per tie when the twine has hysteresis
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double u = static_cast<double>(ix) / (nx - 1), w = static_cast<double>(iy) / (ny - 1);
      x0[id(ix, iy)] = top_left + u * (top_right - top_left) + w * down;
      m0[id(ix, iy)] = netting_kgpm2 * tributary(ix, nx, dx) * tributary(iy, ny, dy) +
                       (iy == 0 ? rope.linear_density_kgpm * tributary(ix, nx, dx) : 0.0);
      if (ix + 1 < nx) {
        const double rope_ea = iy == 0 ? rope.ea_n : 0.0;
        const double k = (mat.twine_ea_n * tributary(iy, ny, dy) / mat.mesh_bar_m + rope_ea) / dx;
        ties.push_back({id(ix, iy), id(ix + 1, iy), dx, k * hy.backbone_scale});
        if (hy.friction_ratio > 0) knots.push_back(knot_for(hy, k));
      }
      if (iy + 1 < ny) {
        const double k = mat.twine_ea_n * tributary(ix, nx, dx) / mat.mesh_bar_m / dy;
        ties.push_back({id(ix, iy), id(ix, iy + 1), dy, k * hy.backbone_scale});
        if (hy.friction_ratio > 0) knots.push_back(knot_for(hy, k));
      }
    }
  MaterialNet r;
  r.corner_node[0] = id(nx - 1, 0);
  r.corner_node[1] = id(0, 0);
  // The cord's mass hangs from the load cell: lumped at its net end.
  const auto& wc = cfg.wires;
  const double cord_mass = wc.material.linear_density_kgpm * wc.length_m;
  for (auto c : r.corner_node) m0[c] += cord_mass;
  r.net = MassSpringNet(std::move(x0), std::move(m0), std::move(ties), std::move(knots), arms);
  r.net.set_velocity(v0);
  const double kc = wc.stiffness_npm();
  const auto& cm = wc.material;
  const MaxwellArms cord_arms = maxwell_arms_for(cm.loss_factor, cm.loss_reference_hz, cm.loss_band_low_hz, cm.loss_band_high_hz);
  const Hysteresis hc = hysteresis_for_loss(cm.hysteresis_loss, cm.reversal_stiffness_ratio);
  for (auto c : r.corner_node) r.net.add_cord(Cord{c, wc.length_m, kc * hc.backbone_scale, knot_for(hc, kc), cord_arms});
  return r;
}

}  // namespace netrec::sim::detail
