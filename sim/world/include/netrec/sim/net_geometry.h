// Triangle topology of the cloth net and the hook-vs-triangle query.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "netrec/sim/sim_config.h"

namespace netrec::sim::detail {

// The flat net's grid: node (ix, iy) = index ix + iy * nodes_across sits at material coordinates
// (ix * spacing_across_m, iy * spacing_down_m).
struct NetGrid {
  int nodes_across = 0, nodes_down = 0;
  double spacing_across_m = 0, spacing_down_m = 0;
};
NetGrid grid_of(const NetConfig& net);

// A caught point: a triangle's nodes and the barycentric weights of the point a hook met.
struct CaughtPoint {
  std::array<std::uint32_t, 3> node{};
  std::array<double, 3> weight{};
};

struct NetGeometry {
  std::vector<std::array<std::uint32_t, 3>> faces;      // node indices
  std::vector<std::vector<std::uint32_t>> node_faces;   // faces touching each node
  std::vector<double> rest_area_m2;                     // per face, at construction
  double max_edge_m = 0.0;                              // longest rest edge (query radius)
  mutable std::vector<std::uint32_t> stamp;             // per-face visit marks for queries
  mutable std::uint32_t stamp_now = 0;
};

// Grid of nx * ny nodes (index ix + iy * nx): two triangles per cell, split along a diagonal whose
// direction alternates by (ix + iy) parity (mirror-symmetric for odd nx). The triangles carry the
// aerodynamics and the hook test; the structure is the mass-spring net's ties.
NetGeometry make_grid_geometry(int nx, int ny);
// Node -> faces adjacency, rest areas and edge lengths from the node positions.
void finish_geometry(NetGeometry& g, const std::vector<Eigen::Vector3d>& x);

// Squared distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c);

// Barycentric weights (>= 0, sum 1) of the point of triangle (a, b, c) closest to p.
std::array<double, 3> closest_point_weights(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            const Eigen::Vector3d& c);

// Index of the triangle nearest to p if within `reach`, else -1. Only faces around nodes within
// max_edge + reach are tested.
int nearest_face_within(const NetGeometry& g, const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& p, double reach);

// The hook test: the point of the triangle nearest to p, if one is within `reach`.
std::optional<CaughtPoint> caught_point(const NetGeometry& g, const std::vector<Eigen::Vector3d>& x, const Eigen::Vector3d& p,
                                        double reach);

}  // namespace netrec::sim::detail
