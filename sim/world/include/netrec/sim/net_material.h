// The material model (docs/SIMULATOR.md, "Material model"): from the net's geometry and areal
// density and the [net.material] / [wires.material] blocks to the mass-spring net's node masses,
// ties and cords. Nothing here depends on the physics step.
#pragma once

#include <Eigen/Core>

#include <complex>
#include <cstdint>

#include "netrec/sim/mass_spring_net.h"
#include "netrec/sim/sim_config.h"

namespace netrec::sim::detail {

// The material's loss as a Prony series (mass_spring_net.h, MaxwellArms): one arm per decade,
// at f_j = reference_hz x 10^j for every such f_j in [band_low_hz, band_high_hz] (tau_j = 1 / (2 pi
// f_j)), with the stiffness ratios g_i that make the loss factor exactly loss_factor at every f_j
// (a linear system: sum_i g_i (L_ij - eta S_ij) = eta, L_ij = x / (1 + x^2), S_ij = x^2 / (1 + x^2),
// x = 2 pi f_j tau_i). Between the f_j it stays within about -11 % / +3 % of it (eta = 0.1; see
// docs/SIMULATOR.md), and falls off outside the band. loss_factor 0: no arms. Throws
// std::invalid_argument when the band holds more than MaxwellArms::kMaxArms arms, does not
// contain reference_hz, or the loss is too high to be held by positive arms over it.
MaxwellArms maxwell_arms_for(double loss_factor, double reference_hz, double band_low_hz, double band_high_hz);
// The closed form of the generalized Maxwell element: its stiffness over the backbone's in the
// Laplace domain, E(s) / k = 1 + sum_i g_i s tau_i / (1 + s tau_i) (s = i omega: the complex modulus).
std::complex<double> relative_modulus(const MaxwellArms& arms, std::complex<double> s);
// Its loss factor at f_hz: Im / Re of relative_modulus(i 2 pi f).
double loss_factor_at(const MaxwellArms& arms, double f_hz);

// The knot friction (mass_spring_net.h, Knot) of a material that loses the fraction psi of the
// work of a load-unload cycle (0 -> e -> 0: the loop's area over the work put in) and whose
// stiffness just after a reversal is reversal_ratio x its loading stiffness k_load. Loading then
// follows k_load exactly: backbone k_load / (1 + zeta), slider spring slip_scale x k_load. psi
// must be below 1 - 1 / reversal_ratio (the loop of an infinitely strong friction).
struct Hysteresis {
  double friction_ratio = 0.0;    // zeta
  double backbone_scale = 1.0;    // k_backbone / k_load = 1 / (1 + zeta)
  double slip_scale = 0.0;        // k_slip / k_load
};
Hysteresis hysteresis_for_loss(double cycle_loss_fraction, double reversal_ratio);
// The cycle's loss fraction of a Knot of friction ratio zeta and reversal_ratio (closed form).
double hysteresis_cycle_loss(double friction_ratio, double reversal_ratio);
// The element's knot for a loading stiffness k_load.
Knot knot_for(const Hysteresis& h, double k_load_npm);

struct MaterialNet {
  MassSpringNet net;
  std::uint32_t corner_node[2] = {0, 0};  // wire 0 (multirotor 1): top-right; wire 1: top-left
};

// The net hanging flat from top_left to top_right (top edge) and down by net.height_m, every node
// at velocity v0, hung on its headrope (net.headrope: in the top ties, its mass on the top nodes),
// with a cord of wires.length_m on each top corner (rigid ends set by the caller).
// Node (ix, iy) = index ix + iy * nodes_across, (0, 0) top-left.
MaterialNet make_material_net(const SimConfig& cfg, const Eigen::Vector3d& top_left, const Eigen::Vector3d& top_right,
                              const Eigen::Vector3d& v0);

}  // namespace netrec::sim::detail
