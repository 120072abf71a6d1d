#include "netrec/sim/hook_hold.h"

#include <algorithm>
#include <cmath>

namespace netrec::sim::detail {

LegMaterial leg_material_of(const NetMaterialConfig& m) {
  return {m.twine_ea_n, m.mesh_bar_m, hysteresis_for_loss(m.hysteresis_loss, m.reversal_stiffness_ratio)};
}

std::array<HookLeg, 4> hook_legs(const NetGrid& g, const CaughtPoint& caught, const std::vector<Eigen::Vector3d>& x,
                                 const Eigen::Vector3d& hook_m, const LegMaterial& mat) {
  // The caught point in material coordinates, and its gap to the hook now.
  double u_m = 0, v_m = 0;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) {
    const std::uint32_t n = caught.node[static_cast<std::size_t>(j)];
    const double w = caught.weight[static_cast<std::size_t>(j)];
    u_m += w * static_cast<double>(n % static_cast<std::uint32_t>(g.nodes_across)) * g.spacing_across_m;
    v_m += w * static_cast<double>(n / static_cast<std::uint32_t>(g.nodes_across)) * g.spacing_down_m;
    point_m += w * x[n];
  }
  const double gap_m = (point_m - hook_m).norm();
  const int ix0 = std::clamp(static_cast<int>(std::floor(u_m / g.spacing_across_m)), 0, g.nodes_across - 2);
  const int iy0 = std::clamp(static_cast<int>(std::floor(v_m / g.spacing_down_m)), 0, g.nodes_down - 2);
  std::array<HookLeg, 4> legs;
  for (int c = 0; c < 4; ++c) {
    const int ix = ix0 + (c & 1), iy = iy0 + (c >> 1);
    const auto node = static_cast<std::uint32_t>(ix + iy * g.nodes_across);
    const double twine_m = std::abs(u_m - ix * g.spacing_across_m) + std::abs(v_m - iy * g.spacing_down_m);
    HookLeg& leg = legs[static_cast<std::size_t>(c)];
    leg.node = node;
    leg.rest_m = std::max(twine_m + gap_m, (x[node] - hook_m).norm());
    const double k_load = mat.twine_ea_n / std::max(leg.rest_m, mat.mesh_bar_m);
    leg.k_npm = k_load * mat.hysteresis.backbone_scale;
    leg.knot = knot_for(mat.hysteresis, k_load);
  }
  return legs;
}

}  // namespace netrec::sim::detail
