#include "netrec/sim/net_geometry.h"

#include <algorithm>
#include <cmath>


namespace netrec::sim::detail {

NetGrid grid_of(const NetConfig& net) {
  return {net.nodes_across, net.nodes_down, net.width_m / (net.nodes_across - 1), net.height_m / (net.nodes_down - 1)};
}

std::optional<CaughtPoint> caught_point(const NetGeometry& g, const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& p,
                                        double reach) {
  const int face = nearest_face_within(g, x, p, reach);
  if (face < 0) return std::nullopt;
  const auto& f = g.faces[static_cast<std::size_t>(face)];
  return CaughtPoint{{f[0], f[1], f[2]}, closest_point_weights(p, x[f[0]], x[f[1]], x[f[2]])};
}

NetGeometry make_grid_geometry(int nx, int ny) {
  NetGeometry g;
  auto id = [nx](int ix, int iy) { return static_cast<std::uint32_t>(ix + iy * nx); };
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      if (ix + 1 < nx && iy + 1 < ny) {
        const std::uint32_t a = id(ix, iy), b = id(ix + 1, iy), c = id(ix, iy + 1), d = id(ix + 1, iy + 1);
        if ((ix + iy) % 2 == 0) {
          g.faces.push_back({a, b, d});
          g.faces.push_back({a, d, c});
        } else {
          g.faces.push_back({a, b, c});
          g.faces.push_back({b, d, c});
        }
      }
    }
  return g;
}

void finish_geometry(NetGeometry& g, const std::vector<Eigen::Vector3d>& x) {
  g.node_faces.assign(x.size(), {});
  g.rest_area_m2.clear();
  g.max_edge_m = 0;
  for (std::size_t k = 0; k < g.faces.size(); ++k) {
    const auto& f = g.faces[k];
    const Eigen::Vector3d& a = x[f[0]];
    const Eigen::Vector3d& b = x[f[1]];
    const Eigen::Vector3d& c = x[f[2]];
    for (auto n : f) g.node_faces[n].push_back(static_cast<std::uint32_t>(k));
    g.rest_area_m2.push_back(0.5 * (b - a).cross(c - a).norm());
    g.max_edge_m = std::max({g.max_edge_m, (b - a).norm(), (c - b).norm(), (a - c).norm()});
  }
  g.stamp.assign(g.faces.size(), 0);
}

double point_triangle_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (p - (a + ab * v + ac * w)).squaredNorm();
}

std::array<double, 3> closest_point_weights(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            const Eigen::Vector3d& c) {
  // Projected barycentric coordinates, clamped to the triangle and renormalised (the hook is
  // within the engage distance of the triangle, so the clamp only trims a little).
  const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  if (den <= 1e-18) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  double wb = (d11 * d20 - d01 * d21) / den, wc = (d00 * d21 - d01 * d20) / den, wa = 1.0 - wb - wc;
  wa = std::max(wa, 0.0), wb = std::max(wb, 0.0), wc = std::max(wc, 0.0);
  const double s = wa + wb + wc;
  return {wa / s, wb / s, wc / s};
}

int nearest_face_within(const NetGeometry& g, const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& p, double reach) {
  // Edges stretch under load: search a little beyond the rest edge length.
  const double r = 1.5 * g.max_edge_m + reach;
  const double r2 = r * r;
  if (++g.stamp_now == 0) {
    std::fill(g.stamp.begin(), g.stamp.end(), 0u);
    g.stamp_now = 1;
  }
  int best = -1;
  double best_d2 = reach * reach;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if ((x[k] - p).squaredNorm() > r2) continue;
    for (std::uint32_t fi : g.node_faces[k]) {
      if (g.stamp[fi] == g.stamp_now) continue;
      g.stamp[fi] = g.stamp_now;
      const auto& f = g.faces[fi];
      const double d2 = point_triangle_distance2(p, x[f[0]], x[f[1]], x[f[2]]);
      if (d2 <= best_d2) {
        best_d2 = d2;
        best = static_cast<int>(fi);
      }
    }
  }
  return best;
}

}  // namespace netrec::sim::detail
