// The net: the material mass–spring cloth (soft) or the paper's rigid plate. Building it from
// the material (docs/SIMULATOR.md, "Material model"), coupling it to the rigid bodies each step,
// its corners, centre of mass, velocity and inertia, its aerodynamics and the deformed mesh.
#include "netrec/sim/world_impl.h"

#include <algorithm>
#include <cmath>

namespace netrec::sim {

using detail::to_arr;
using detail::to_bt;
using detail::to_eigen;
using Eigen::Vector3d;
using namespace detail;


void World::Impl::build_net(const Vector3d& top_left, const Vector3d& top_right, const Vector3d& v0) {
  const auto& nc = cfg.net;
  const double mass = cfg.net_mass_kg();
  const Vector3d down(0, 0, nc.height_m);
  soft = nc.model == NetModel::kSoft;
  if (soft) {
    detail::MaterialNet mn = detail::make_material_net(cfg, top_left, top_right, v0);
    cloth = std::move(mn.net);
    corner_node[0] = mn.corner_node[0];
    corner_node[1] = mn.corner_node[1];
    geom = detail::make_grid_geometry(nc.nodes_across, nc.nodes_down);
    detail::finish_geometry(geom, cloth.x());
    net_aero_force.assign(cloth.size(), Vector3d::Zero());
  } else {
    // Rigid plate (the paper's model): thin box in the y-z plane.
    const Vector3d centre = 0.5 * (top_left + top_right) + 0.5 * down;
    auto shape = std::make_unique<btBoxShape>(
        btVector3(0.01f, static_cast<btScalar>(0.5 * nc.width_m), static_cast<btScalar>(0.5 * nc.height_m)));
    btVector3 inertia;
    shape->calculateLocalInertia(static_cast<btScalar>(mass), inertia);
    net_plate = make_body(shape.get(), mass, to_eigen(inertia), centre, btQuaternion::getIdentity());
    net_plate->setLinearVelocity(to_bt(v0));
    world->addRigidBody(net_plate.get(), kGroupInert, 0);
    shapes.push_back(std::move(shape));
    plate_corner_local[0] = top_right - centre;
    plate_corner_local[1] = top_left - centre;
    corner_mass_kg = 0.5 * mass;
  }
}

void World::Impl::couple_net() {
  if (!soft) {
    apply_wires();
    return;
  }
  // Rigid ends move on their current straight line during the step; the net answers with the
  // mean forces it puts on them, applied to the bodies in this same step.
  for (int i = 0; i < 2; ++i) {
    Cord& c = cloth.cord(static_cast<std::size_t>(i));
    c.point_m = attach_point(i);
    c.point_mps = point_velocity(*mr[i].body, c.point_m);
  }
  for (const Hook& hk : hooks) {
    if (hk.cloth_hook < 0) continue;
    const Vector3d p = to_eigen(aircraft->getCenterOfMassTransform() * to_bt(hk.local));
    cloth.move_hook(static_cast<std::size_t>(hk.cloth_hook), p, point_velocity(*aircraft, p));
  }
  cloth.external_force_n() = net_aero_force;
  cloth.advance(h, Vector3d(0, 0, cfg.world.gravity_mps2));
  for (int i = 0; i < 2; ++i) {
    const Cord& c = cloth.cords()[static_cast<std::size_t>(i)];
    btRigidBody& b = *mr[i].body;
    b.applyForce(to_bt(c.mean_force_n), to_bt(c.point_m) - b.getCenterOfMassPosition());
  }
  for (const Hook& hk : hooks) {
    if (hk.cloth_hook < 0) continue;
    const auto i = static_cast<std::size_t>(hk.cloth_hook);
    aircraft->applyForce(to_bt(cloth.hook_mean_force_n(i)), to_bt(cloth.hook_point_m(i)) - aircraft->getCenterOfMassPosition());
  }
}

Vector3d World::Impl::corner_pos(int i) const {
  if (soft) return cloth.x()[corner_node[i]];
  return to_eigen(net_plate->getCenterOfMassTransform() * to_bt(plate_corner_local[i]));
}

Vector3d World::Impl::corner_vel(int i) const {
  if (soft) return cloth.v()[corner_node[i]];
  return point_velocity(*net_plate, corner_pos(i));
}

Vector3d World::Impl::net_centroid() const {
  if (!soft) return to_eigen(net_plate->getCenterOfMassPosition());
  Vector3d s = Vector3d::Zero();
  double m = 0;
  for (std::size_t k = 0; k < cloth.size(); ++k) {
    s += cloth.mass_kg()[k] * cloth.x()[k];
    m += cloth.mass_kg()[k];
  }
  return s / m;
}

Vector3d World::Impl::net_velocity() const {
  if (!soft) return to_eigen(net_plate->getLinearVelocity());
  Vector3d s = Vector3d::Zero();
  double m = 0;
  for (std::size_t k = 0; k < cloth.size(); ++k) {
    s += cloth.mass_kg()[k] * cloth.v()[k];
    m += cloth.mass_kg()[k];
  }
  return s / m;
}

double World::Impl::net_mass_total_kg() const {
  if (!soft) return cfg.net_mass_kg();
  double m = 0;
  for (double mk : cloth.mass_kg()) m += mk;
  return m;
}

Eigen::Matrix3d World::Impl::net_inertia_world() const {
  if (!soft) {
    const Eigen::Matrix3d R = to_eigen(net_plate->getCenterOfMassTransform().getBasis());
    const Vector3d d = to_eigen(net_plate->getLocalInertia());
    return R * d.asDiagonal() * R.transpose();
  }
  const Vector3d c = net_centroid();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < cloth.size(); ++k) {
    const Vector3d r = cloth.x()[k] - c;
    I += cloth.mass_kg()[k] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return I;
}

Vector3d World::Impl::net_angular_velocity() const {
  if (!soft) return to_eigen(net_plate->getAngularVelocity());
  // The rate whose rigid motion carries the nodes' angular momentum about the centre of mass.
  const Vector3d c = net_centroid(), vc = net_velocity();
  Vector3d L = Vector3d::Zero();
  for (std::size_t k = 0; k < cloth.size(); ++k) L += cloth.mass_kg()[k] * (cloth.x()[k] - c).cross(cloth.v()[k] - vc);
  return net_inertia_world().ldlt().solve(L);
}

void World::Impl::apply_net_aero() {
  const double rho = cfg.world.air_density_kgpm3;
  const double cd = cfg.net.drag_coefficient, cl = cfg.net.linear_damping_nspm2;
  if (soft) {
    // Aerodynamic forces change slowly: recompute every kNetAeroDivider steps, hold between.
    if (aero_phase++ % kNetAeroDivider != 0) return;
    std::fill(net_aero_force.begin(), net_aero_force.end(), Vector3d::Zero());
    // Per triangle: normal relative air speed -> quadratic drag + viscous damping, a third to
    // each node.
    const auto& x = cloth.x();
    const auto& v = cloth.v();
    for (const auto& f : geom.faces) {
      const Vector3d cr = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);  // |cr| = 2 area
      const double len = cr.norm();
      if (len <= 1e-12) continue;
      const Vector3d vr = (v[f[0]] + v[f[1]] + v[f[2]]) / 3.0 - air_local;
      const double vn = vr.dot(cr) / len;
      const Vector3d fn = cr * (-(0.5 * rho * cd * std::abs(vn) * vn + cl * vn) * 0.5 / 3.0);
      for (auto n : f) net_aero_force[n] += fn;
    }
  } else {
    const Eigen::Matrix3d R = to_eigen(net_plate->getCenterOfMassTransform().getBasis());
    const Vector3d n = R.col(0);
    const Vector3d v = to_eigen(net_plate->getLinearVelocity()) - air_local;
    const double area = cfg.net.width_m * cfg.net.height_m;
    const double vn = v.dot(n);
    net_plate->applyCentralForce(to_bt(Vector3d(-(0.5 * rho * cd * area * std::abs(vn) * vn + cl * area * vn) * n)));
    // Viscous air damping of the plate's swing/twist (the cloth gets it face by face).
    net_plate->applyTorque(to_bt(Vector3d(-cl * area * to_eigen(net_plate->getAngularVelocity()))));
  }
}

NetMesh World::net_mesh() const {
  NetMesh m;
  const auto& I = *impl_;
  if (I.soft) {
    m.vertices_ned_m.reserve(I.cloth.size());
    for (const auto& x : I.cloth.x()) m.vertices_ned_m.push_back(to_arr(Vector3d(x + I.frame_origin)));
    for (const auto& f : I.geom.faces) m.indices.insert(m.indices.end(), f.begin(), f.end());
  } else {
    const btTransform& tr = I.net_plate->getCenterOfMassTransform();
    const double w = 0.5 * I.cfg.net.width_m, hh = 0.5 * I.cfg.net.height_m;
    for (auto [y, z] : {std::pair{-w, -hh}, {w, -hh}, {-w, hh}, {w, hh}})
      m.vertices_ned_m.push_back(
          to_arr(Vector3d(to_eigen(tr * btVector3(0, static_cast<btScalar>(y), static_cast<btScalar>(z))) + I.frame_origin)));
    m.indices = {0, 1, 2, 1, 3, 2};
  }
  return m;
}

}  // namespace netrec::sim
