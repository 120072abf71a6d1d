// World::Impl: the state of one simulated world, shared by the files that implement its parts
// (one concept per file, all in sim/world/src):
//   world.cpp            construction, the step sequence, multirotors, aircraft, truth, public API
//   net_body.cpp         the net (material mass–spring cloth or rigid plate): build, coupling to the
//                        rigid bodies, corners, centroid, aerodynamics, mesh
//   wires.cpp            the cords between the multirotors and the net's top corners (truth, plate)
//   capture.cpp          hooks and the catch state machine (approach/caught/missed/torn_free/crashed)
//   impact_record.cpp    the impact as simulated, beside the paper's model (impact_model.h)
//   frame_rebase.cpp     the simulation frame that follows the formation (velocity boosts, shifts)
//   sensor_schedule.cpp  when each sensor model samples the truth and emits bytes
// Private to netrec_sim (not for users of World).
#pragma once

#include <btBulletDynamicsCommon.h>

#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include "netrec/sim/autopilot.h"
#include "netrec/sim/bullet_util.h"
#include "netrec/sim/dryden.h"
#include "netrec/sim/sensors/attitude_model.h"
#include "netrec/sim/sensors/encoder_model.h"
#include "netrec/sim/sensors/gnss_model.h"
#include "netrec/sim/sensors/load_cell_model.h"
#include "netrec/sim/world.h"
#include "netrec/sim/hook_hold.h"
#include "netrec/sim/impact_model.h"
#include "netrec/sim/mass_spring_net.h"
#include "netrec/sim/net_material.h"
#include "netrec/sim/net_geometry.h"

namespace netrec::sim {

namespace detail {
constexpr double kDeg = std::numbers::pi / 180.0;
// Collision groups: nothing collides (the net is force-coupled through cords and hooks; the
// aircraft and the multirotors never touch in a catch that works).
constexpr int kGroupAircraft = 1 << 6;
constexpr int kGroupInert = 1 << 8;
constexpr int kNetAeroDivider = 4;          // net aero at 1/4 of the physics rate (250 Hz at 1 kHz)
constexpr double kBoostThresholdMps = 0.25;  // re-base the frame velocity beyond this
constexpr double kShiftThresholdM = 25.0;    // re-base the frame origin beyond this

// Rigid body with no Bullet damping, never deactivated.
std::unique_ptr<btRigidBody> make_body(btCollisionShape* shape, double mass, const Eigen::Vector3d& inertia,
                                       const Eigen::Vector3d& pos, const btQuaternion& q);

inline Eigen::Vector3d point_velocity(const btRigidBody& b, const Eigen::Vector3d& world_point) {
  return to_eigen(b.getVelocityInLocalPoint(to_bt(world_point) - b.getCenterOfMassPosition()));
}
}  // namespace detail

using Eigen::Vector3d;

struct World::Impl {
  SimConfig cfg;
  std::uint64_t seed = 0;
  double h = 0.001;
  std::uint64_t steps = 0;
  double carry_steps = 0.0;

  // Bullet, rigid bodies only (destruction order matters: world first, then bodies/shapes, then
  // infrastructure).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;

  struct Multirotor {
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<detail::Autopilot> autopilot;
    Vector3d setpoint_ned_n = Vector3d::Zero();
    double yaw_sp_rad = 0.0;
    double last_setpoint_t_s = -1e9;
    bool have_setpoint = false;
    Vector3d thrust_ned_n = Vector3d::Zero();
    bool saturated = false;
  } mr[2];

  // Net: the material mass–spring cloth (soft) or the paper's rigid plate.
  bool soft = true;
  detail::MassSpringNet cloth;
  std::unique_ptr<btRigidBody> net_plate;
  detail::NetGeometry geom;
  std::uint32_t corner_node[2] = {0, 0};    // soft: node index of wire i's corner
  Vector3d plate_corner_local[2];           // rigid: corner in the plate frame
  double corner_mass_kg = 1.0;              // rigid: mass at the wire's net end (implicit cord force)

  std::unique_ptr<btRigidBody> aircraft;
  struct Hook {
    Vector3d local;
    bool engaged = false;
    bool broken = false;
    int cloth_hook = -1;  // soft: its index among the cloth's hooks (-1 = none; legs: hook_hold.h)
  };
  std::vector<Hook> hooks;
  std::unique_ptr<btFixedConstraint> plate_hook;

  // Wire truth of the last step (rigid plate: also the force applied during the next step).
  WireTruth wire[2];

  // Wind.
  Rng wind_rng{0, 0};
  detail::DrydenAxis gust[3];
  bool turbulence = false;
  Vector3d wind_ned = Vector3d::Zero();    // world (NED) wind at the formation
  Vector3d air_local = Vector3d::Zero();   // the same air velocity seen in the simulation frame

  // Simulation frame: Bullet coordinates are NED minus frame_origin, velocities NED minus
  // frame_vel. The frame follows the formation by Galilean re-basing (velocity boosts of every
  // body and node, exact for an inertial frame) and rare position shifts, so the net's nodes
  // barely move in Bullet's coordinates (fewer DBVT re-inserts) and float coordinates stay
  // small wherever the run goes (no float drift 100s of metres from the origin).
  Vector3d frame_origin = Vector3d::Zero();
  Vector3d frame_vel = Vector3d::Zero();
  int aero_phase = 0;                      // net aerodynamics every kNetAeroDivider steps
  std::vector<Vector3d> net_aero_force;    // per node, held between updates

  // The impact (eq. 21-26): pre-impact state, the model, and the simulated interval.
  ImpactTruth impact;
  Vector3d impact_vrel_dir = Vector3d::Zero();

  // Sensor models and their schedules.
  std::vector<LoadCellModel> load_cells;
  std::vector<EncoderModel> encoders;
  std::vector<GnssModel> gnss;
  std::vector<AttitudeModel> attitude;
  double lc_sum_n[2] = {0, 0};
  int lc_count[2] = {0, 0};
  std::uint64_t lc_done = 0, enc_done = 0;
  SensorBatch batch;

  Truth truth;
  // Aircraft wave-off command (go-around climb), if any.
  struct WaveOff {
    double climb_m = 0.0;
    double climb_rate_mps = 0.0;
    double t_s = 0.0;
  };
  std::optional<WaveOff> wave_off;

  Impl(const SimConfig& c, std::uint64_t s);
  ~Impl();
  void build_net(const Vector3d& top_left, const Vector3d& top_right, const Vector3d& v0);
  void build_aircraft();
  void step_once();
  void apply_multirotor(int i, double t);
  void compute_wires();
  void apply_wires();
  void couple_net();
  void record_impact_start();
  void record_impact_progress();
  Eigen::Matrix3d net_inertia_world() const;
  Vector3d pair_angular_momentum() const;  // aircraft + net about their common CoM (sim frame)
  Vector3d net_angular_velocity() const;
  double net_mass_total_kg() const;   // soft: the nodes' (twine + the cords' lumped mass)
  void apply_net_aero();
  void apply_aircraft();
  void update_hooks();
  void update_state();
  void update_truth();
  void update_sensors();
  void rebase_frame();
  void boost(const Vector3d& dv);
  void shift(const Vector3d& dp);
  Vector3d attach_point(int i) const;
  Vector3d corner_pos(int i) const;
  Vector3d corner_vel(int i) const;
  Vector3d net_centroid() const;
  Vector3d net_velocity() const;
};

}  // namespace netrec::sim
