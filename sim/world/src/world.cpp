// The Bullet world of the recovery. See world.h for the contract and docs/SIMULATOR.md for the
// model; the measured facts that shaped it are in shared/notes/bullet-net.md.
//
// One physics step (h = 1 / physics_rate_hz):
//   wind -> autopilots (motor forces) -> net aerodynamics -> the net's sub-steps with the cords
//   and hooks (their mean forces onto the multirotors and the aircraft) -> aircraft
//   aero/autopilot -> Bullet step (rigid bodies) -> frame re-base -> hooks -> impact record ->
//   wire truth -> catch state -> truth -> sensor models.
#include "netrec/sim/world_impl.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "netrec/sim/aircraft_aero.h"
#include "netrec/sim/airframe_outline.h"

namespace netrec::sim {

using detail::to_arr;
using detail::to_bt;
using detail::to_eigen;
using Eigen::Vector3d;
using namespace detail;

std::unique_ptr<btRigidBody> detail::make_body(btCollisionShape* shape, double mass, const Vector3d& inertia,
                                       const Vector3d& pos, const btQuaternion& q) {
  btTransform tr(q, to_bt(pos));
  btRigidBody::btRigidBodyConstructionInfo ci(static_cast<btScalar>(mass), nullptr, shape, to_bt(inertia));
  ci.m_startWorldTransform = tr;
  ci.m_linearDamping = 0;
  ci.m_angularDamping = 0;
  ci.m_friction = 0.5;
  ci.m_restitution = 0;
  auto b = std::make_unique<btRigidBody>(ci);
  b->setActivationState(DISABLE_DEACTIVATION);
  b->setSleepingThresholds(0, 0);
  return b;
}

World::Impl::Impl(const SimConfig& c, std::uint64_t s) : cfg(c), seed(s) {
  validate_sim_config(cfg);
  h = 1.0 / cfg.world.physics_rate_hz;
  const double g = cfg.world.gravity_mps2;
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(), collision_config.get());
  world->setGravity(btVector3(0, 0, static_cast<btScalar>(g)));  // NED: gravity is +z

  // Multirotors.
  const auto& mc = cfg.multirotor;
  for (int k = 0; k < 3; ++k) {
    frame_origin[k] = 0.5 * (mc.start_ned_m_1[k] + mc.start_ned_m_2[k]);
    frame_vel[k] = mc.start_velocity_ned_mps[k];
  }
  auto mr_shape = std::make_unique<btSphereShape>(static_cast<btScalar>(0.5 * mc.motor_to_motor_m));
  const Vector3d J(mc.inertia_kgm2[0], mc.inertia_kgm2[1], mc.inertia_kgm2[2]);
  const btQuaternion q_yaw(btVector3(0, 0, 1), static_cast<btScalar>(mc.yaw_deg * kDeg));
  const Vector3d v0(mc.start_velocity_ned_mps[0], mc.start_velocity_ned_mps[1], mc.start_velocity_ned_mps[2]);
  const double hover_n = (mc.mass_kg + cfg.hover_load_kg()) * g;
  for (int i = 0; i < 2; ++i) {
    const auto& p = i == 0 ? mc.start_ned_m_1 : mc.start_ned_m_2;
    mr[i].body = make_body(mr_shape.get(), mc.mass_kg, J, Vector3d(Vector3d(p[0], p[1], p[2]) - frame_origin), q_yaw);
    mr[i].body->setLinearVelocity(to_bt(Vector3d(v0 - frame_vel)));
    world->addRigidBody(mr[i].body.get(), kGroupInert, 0);
    mr[i].autopilot = std::make_unique<detail::Autopilot>(mc, cfg.max_thrust_n());
    mr[i].autopilot->preset_thrust(hover_n);
    mr[i].yaw_sp_rad = mc.yaw_deg * kDeg;
  }
  shapes.push_back(std::move(mr_shape));

  // Net hanging straight below the attachment points, top corners at wire length.
  const Vector3d a0 = attach_point(0), a1 = attach_point(1);
  const Vector3d down(0, 0, cfg.wires.length_m);
  // Wire 0 (multirotor 1) holds the corner on its side; the top edge runs corner1 -> corner0.
  build_net(a1 + down, a0 + down, v0 - frame_vel);
  if (cfg.aircraft.enabled) build_aircraft();

  // Wind.
  const Vec3 steady_wind = steady_wind_ned_mps(cfg.wind);
  wind_ned = Vector3d(steady_wind[0], steady_wind[1], steady_wind[2]);
  wind_rng = Rng(seed, static_cast<std::uint64_t>(RngStream::kWind));
  {
    const double alt = cfg.world.ground_down_m - 0.5 * (mc.start_ned_m_1[2] + mc.start_ned_m_2[2]);
    detail::DrydenParams dp = detail::dryden_low_altitude(cfg.wind.turbulence_w20_mps, alt);
    for (int k = 0; k < 3; ++k) {
      if (cfg.wind.sigma_mps[k] > 0) dp.sigma_mps[k] = cfg.wind.sigma_mps[k];
      if (cfg.wind.length_m[k] > 0) dp.length_m[k] = cfg.wind.length_m[k];
    }
    // Frozen turbulence at the net's reference airspeed (approach speed 7 m/s + steady wind).
    const double v_ref = std::max(3.0, 7.0 + wind_ned.norm());
    turbulence = dp.sigma_mps[0] > 0 || dp.sigma_mps[1] > 0 || dp.sigma_mps[2] > 0;
    for (int k = 0; k < 3; ++k) gust[k] = detail::DrydenAxis(dp.sigma_mps[k], std::max(dp.length_m[k], 1.0), v_ref, h, k > 0);
  }

  // Sensors.
  const auto& sc = cfg.sensors;
  for (int i = 0; i < 2; ++i) {
    load_cells.emplace_back(sc.load_cell, Rng(seed, static_cast<std::uint64_t>(RngStream::kLoadCell0) + i), i);
    encoders.emplace_back(sc.encoder, Rng(seed, static_cast<std::uint64_t>(RngStream::kEncoder0) + i), i);
    attitude.emplace_back(sc.attitude, Rng(seed, static_cast<std::uint64_t>(RngStream::kAttitude0) + i), i + 1);
  }
  const GnssEncoder enc = default_gnss_encoder();
  for (int v = 0; v < 3; ++v) {
    gnss.emplace_back(sc.gnss, cfg.world.origin, Rng(seed, static_cast<std::uint64_t>(RngStream::kGnss0) + v), v);
    gnss.back().set_encoder(enc);
  }

  compute_wires();
  update_truth();
}

World::Impl::~Impl() {
  if (plate_hook) world->removeConstraint(plate_hook.get());
  if (net_plate) world->removeRigidBody(net_plate.get());
  if (aircraft) world->removeRigidBody(aircraft.get());
  for (auto& m : mr)
    if (m.body) world->removeRigidBody(m.body.get());
  world.reset();
}

void World::Impl::build_aircraft() {
  const auto& ac = cfg.aircraft;
  // Flying-wing hull: nose, root trailing edge, swept wing tips (top and bottom surfaces).
  const Planform pf = planform_of(ac);
  const double t = 0.5 * ac.thickness_m;
  auto hull = std::make_unique<btConvexHullShape>();
  auto add = [&](double x, double y, double z) {
    hull->addPoint(btVector3(static_cast<btScalar>(x), static_cast<btScalar>(y), static_cast<btScalar>(z)), false);
  };
  for (double z : {-t, t}) {
    add(pf.x_nose_m, 0, z);
    add(pf.x_root_te_m, 0, z);
    for (double s : {-1.0, 1.0}) {
      add(pf.x_tip_le_m, s * pf.half_span_m, 0.15 * z);
      add(pf.x_tip_te_m, s * pf.half_span_m, 0.15 * z);
    }
  }
  hull->recalcLocalAabb();
  hull->setMargin(static_cast<btScalar>(ac.hull_margin_m));
  const double course = ac.course_deg * kDeg;
  const Vector3d p = Vector3d(ac.start_ned_m[0], ac.start_ned_m[1], ac.start_ned_m[2]) - frame_origin;
  aircraft = make_body(hull.get(), ac.mass_kg, Vector3d(ac.inertia_kgm2[0], ac.inertia_kgm2[1], ac.inertia_kgm2[2]),
                       p, btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(course)));
  aircraft->setLinearVelocity(
      to_bt(Vector3d(Vector3d(ac.speed_mps * std::cos(course), ac.speed_mps * std::sin(course), 0.0) - frame_vel)));
  world->addRigidBody(aircraft.get(), kGroupAircraft, 0);

  shapes.push_back(std::move(hull));
  for (const auto& hp : cfg.hooks.points_body_m) hooks.push_back(Hook{Vector3d(hp[0], hp[1], hp[2])});
  for (const auto& sp : snag_points_body_m(pf, cfg.hooks.snag_spacing_m, kHookStandoffM))
    hooks.push_back(Hook{Vector3d(sp[0], sp[1], sp[2])});
}

Vector3d World::Impl::attach_point(int i) const {
  const btTransform& tr = mr[i].body->getCenterOfMassTransform();
  return to_eigen(tr * btVector3(0, 0, static_cast<btScalar>(cfg.wires.attach_below_cog_m)));
}

void World::Impl::apply_multirotor(int i, double t) {
  auto& m = mr[i];
  const btTransform& tr = m.body->getCenterOfMassTransform();
  const Eigen::Matrix3d R = to_eigen(tr.getBasis());
  const Vector3d v = to_eigen(m.body->getLinearVelocity()) + frame_vel;  // NED
  const Vector3d omega_b = R.transpose() * to_eigen(m.body->getAngularVelocity());
  Vector3d sp = m.setpoint_ned_n;
  if (!m.have_setpoint || t - m.last_setpoint_t_s > cfg.multirotor.setpoint_timeout_s) {
    // Failsafe loiter of the autopilot: carry the own weight and the load share, brake to rest.
    const double g = cfg.world.gravity_mps2;
    sp = Vector3d(0, 0, -(cfg.multirotor.mass_kg + cfg.hover_load_kg()) * g) - cfg.multirotor.mass_kg * 1.0 * v;
  }
  const auto out = m.autopilot->update(sp, m.yaw_sp_rad, R, omega_b, h);
  const Vector3d f = R * out.force_body_n;
  m.thrust_ned_n = f;
  m.saturated = out.saturated;
  // Frame drag on the air-relative velocity.
  const Vector3d va = v - wind_ned;  // both NED
  const Vector3d drag = -0.5 * cfg.world.air_density_kgpm3 * cfg.multirotor.drag_area_m2 * va.norm() * va;
  m.body->applyCentralForce(to_bt(Vector3d(f + drag)));
  m.body->applyTorque(to_bt(Vector3d(R * out.torque_body_nm)));
}

void World::Impl::apply_aircraft() {
  if (!aircraft) return;
  const auto& ac = cfg.aircraft;
  const Eigen::Matrix3d R = to_eigen(aircraft->getCenterOfMassTransform().getBasis());
  const Vector3d v = to_eigen(aircraft->getLinearVelocity()) + frame_vel;       // NED
  const Vector3d p = to_eigen(aircraft->getCenterOfMassPosition()) + frame_origin;
  const Vector3d wb = R.transpose() * to_eigen(aircraft->getAngularVelocity());
  const double rho = cfg.world.air_density_kgpm3;
  detail::AeroOutput aero = detail::aircraft_aero(ac, rho, R, v, wb, wind_ned);
  Vector3d f = aero.force_ned_n;
  Vector3d tau_b = aero.torque_body_nm;
  if (truth.state == CatchState::kApproach || truth.state == CatchState::kMissed) {
    detail::PathClimb climb;
    if (wave_off) {
      const double t = static_cast<double>(steps) * h;
      climb.up_m = std::clamp(wave_off->climb_rate_mps * (t - wave_off->t_s), 0.0, wave_off->climb_m);
      climb.up_rate_mps = climb.up_m < wave_off->climb_m && t >= wave_off->t_s ? wave_off->climb_rate_mps : 0.0;
    }
    const auto ap =
        detail::aircraft_autopilot(ac, rho, cfg.world.gravity_mps2, R, p, v, wb, wind_ned, aero.force_ned_n, climb);
    f += ap.force_ned_n;
    tau_b += ap.torque_body_nm;
  }
  aircraft->applyCentralForce(to_bt(f));
  aircraft->applyTorque(to_bt(Vector3d(R * tau_b)));
}

void World::Impl::step_once() {
  const double t = static_cast<double>(steps) * h;
  if (turbulence) {
    const double c = std::cos(cfg.aircraft.course_deg * kDeg), s = std::sin(cfg.aircraft.course_deg * kDeg);
    const double u = gust[0].step(wind_rng), v = gust[1].step(wind_rng), w = gust[2].step(wind_rng);
    const Vec3 steady = steady_wind_ned_mps(cfg.wind);
    wind_ned = Vector3d(steady[0] + c * u - s * v, steady[1] + s * u + c * v, steady[2] + w);
  }
  air_local = wind_ned - frame_vel;
  for (int i = 0; i < 2; ++i) apply_multirotor(i, t);
  apply_net_aero();
  couple_net();
  apply_aircraft();
  world->stepSimulation(static_cast<btScalar>(h), 0, static_cast<btScalar>(h));
  ++steps;
  frame_origin += frame_vel * h;
  rebase_frame();
  update_hooks();
  record_impact_progress();
  compute_wires();
  update_state();
  update_truth();
  update_sensors();
}

void World::Impl::update_truth() {
  Truth& t = truth;
  t.t_s = static_cast<double>(steps) * h;
  t.step = steps;
  bool finite = true;
  auto body = [&](const btRigidBody& b, BodyTruth& o) {
    const btTransform& tr = b.getCenterOfMassTransform();
    o.position_ned_m = to_arr(Vector3d(to_eigen(tr.getOrigin()) + frame_origin));
    o.velocity_ned_mps = to_arr(Vector3d(to_eigen(b.getLinearVelocity()) + frame_vel));
    o.attitude_q_wxyz = detail::quat_wxyz(tr.getRotation());
    o.angular_rate_body_radps = to_arr(Vector3d(to_eigen(tr.getBasis()).transpose() * to_eigen(b.getAngularVelocity())));
    for (int k = 0; k < 3; ++k) finite &= std::isfinite(o.position_ned_m[k]) && std::isfinite(o.velocity_ned_mps[k]);
  };
  for (int i = 0; i < 2; ++i) {
    body(*mr[i].body, t.multirotors[i]);
    t.multirotors[i].thrust_ned_n = to_arr(mr[i].thrust_ned_n);
    t.multirotors[i].setpoint_ned_n = to_arr(mr[i].setpoint_ned_n);
    t.multirotors[i].thrust_saturated = mr[i].saturated;
    t.wires[i] = wire[i];
    for (int k = 0; k < 3; ++k) {
      t.wires[i].attach_ned_m[static_cast<std::size_t>(k)] += frame_origin[k];
      t.wires[i].corner_ned_m[static_cast<std::size_t>(k)] += frame_origin[k];
    }
    finite &= std::isfinite(wire[i].tension_n);
  }
  if (aircraft) body(*aircraft, t.aircraft);
  const Vector3d c = net_centroid() + frame_origin;
  t.net_centroid_ned_m = to_arr(c);
  t.net_velocity_ned_mps = to_arr(Vector3d(net_velocity() + frame_vel));
  finite &= c.allFinite();
  t.wind_ned_mps = to_arr(wind_ned);
  t.impact = impact;
  t.finite = t.finite && finite;
}

// ---- public API --------------------------------------------------------------------------

World::World(const SimConfig& cfg, std::uint64_t seed) : impl_(std::make_unique<Impl>(cfg, seed)) {}
World::~World() = default;

void World::apply_setpoint(int i, const Vec3& f, double t_s) {
  if (i < 0 || i > 1) return;
  auto& m = impl_->mr[i];
  m.setpoint_ned_n = Vector3d(f[0], f[1], f[2]);
  m.last_setpoint_t_s = t_s;
  m.have_setpoint = true;
}

void World::command_aircraft_wave_off(double climb_m, double climb_rate_mps, double t_s) {
  impl_->wave_off = Impl::WaveOff{std::max(0.0, climb_m), std::max(0.1, climb_rate_mps), t_s};
}

void World::apply_yaw_setpoint(int i, double yaw_rad) {
  if (i >= 0 && i <= 1) impl_->mr[i].yaw_sp_rad = yaw_rad;
}

void World::step(double dt_s) {
  impl_->carry_steps += dt_s / impl_->h;
  const auto n = static_cast<std::int64_t>(std::floor(impl_->carry_steps + 1e-6));
  impl_->carry_steps -= static_cast<double>(n);
  for (std::int64_t k = 0; k < n; ++k) impl_->step_once();
}

void World::step() { impl_->step_once(); }
double World::time_s() const { return impl_->truth.t_s; }
double World::physics_dt_s() const { return impl_->h; }
const Truth& World::truth() const { return impl_->truth; }
const SimConfig& World::config() const { return impl_->cfg; }
SensorBatch World::take_sensor_output() { return std::exchange(impl_->batch, {}); }

double World::net_mass_kg() const { return impl_->cfg.net_mass_kg(); }
int World::net_node_count() const { return impl_->soft ? static_cast<int>(impl_->cloth.size()) : 0; }

Vec3 World::aircraft_net_angular_momentum() const { return to_arr(impl_->pair_angular_momentum()); }

Vec3 World::aircraft_net_momentum() const {
  const auto& I = *impl_;
  Vector3d p = Vector3d::Zero();
  if (I.aircraft) p += I.cfg.aircraft.mass_kg * (to_eigen(I.aircraft->getLinearVelocity()) + I.frame_vel);
  p += I.net_mass_total_kg() * (I.net_velocity() + I.frame_vel);
  return to_arr(p);
}

}  // namespace netrec::sim
