// How a hook (or a snag point) holds the net it caught (docs/SIMULATOR.md, "Hooks, snags, catch
// state", and Convergence (k)): by legs, one pull-only tie from the hook to each corner node of
// the caught mesh cell, each as long as the twine between the caught point and that node along
// the square mesh (|du| + |dv| in the flat net's material coordinates) plus the hook's gap at
// engagement. A leg goes taut only when the twine would; it never binds the cell to the hook.
// (Holding the caught point of the triangle by its barycentric weights bound the whole triangle
// to the hook, as if that cell were a plate: a coarse net then held a patch of net up to a cell
// beyond the outermost hook rigidly on the aircraft, and its snap was 11 % too stiff at 11x7.)
// Pure math: geometry, positions and material in, four HookLegs out.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "netrec/sim/mass_spring_net.h"
#include "netrec/sim/net_geometry.h"
#include "netrec/sim/net_material.h"
#include "netrec/sim/sim_config.h"

namespace netrec::sim::detail {

// The twine of a leg of rest length L: loading stiffness EA_twine / max(L, mesh_bar) (a leg
// shorter than a bar is one bar of twine), with the twine's knot friction (its viscoelastic loss is
// the net's, MassSpringNet::tie_arms).
struct LegMaterial {
  double twine_ea_n = 0;
  double mesh_bar_m = 0;
  Hysteresis hysteresis{};
};
// The twine of [net.material].
LegMaterial leg_material_of(const NetMaterialConfig& material);

// The four legs from the hook at hook_m to the corners of the cell holding `caught`, each at rest
// max(twine + gap, its current length): no pull at engagement.
std::array<HookLeg, 4> hook_legs(const NetGrid& grid, const CaughtPoint& caught, const std::vector<Eigen::Vector3d>& x_m,
                                 const Eigen::Vector3d& hook_m, const LegMaterial& material);

}  // namespace netrec::sim::detail
