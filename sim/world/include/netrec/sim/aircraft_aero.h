// Fixed-wing (flying wing) aerodynamics and its pre-capture path-holding autopilot (pure math).
//
// Aero: lift CL(alpha) linear to cl_max then a stalled flat plate's cd_90 / 2 sin(2 alpha) beyond
// stall (continuous); drag CD = cd0 + k CL^2 + cd_90 sin^2(alpha), so that beyond stall the force
// is normal to the plate but for cd0 + k CL^2 (Viterna & Corrigan) — the cd_90 term is what damps the
// captured aircraft's swing (without it it swings like an undamped pendulum); side drag on the
// side velocity; rotational damping. All from the air-relative velocity (wind included).
// Autopilot (before capture only): airspeed hold by thrust, attitude hold (wings level, trim
// pitch, heading = course) by a PD torque, path (altitude, cross-track) by a corrective force.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "netrec/sim/sim_config.h"

namespace netrec::sim::detail {

struct AeroOutput {
  Eigen::Vector3d force_ned_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_body_nm = Eigen::Vector3d::Zero();
};

// Aerodynamic force (NED) and damping torque (body) for velocity v, wind w, attitude R.
AeroOutput aircraft_aero(const AircraftConfig& c, double rho, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& v_ned, const Eigen::Vector3d& omega_body,
                         const Eigen::Vector3d& wind_ned);

// Climb above the approach altitude commanded by a wave-off: target height and its rate.
struct PathClimb {
  double up_m = 0.0;
  double up_rate_mps = 0.0;
};

// Pre-capture control force (NED) and torque (body) added to the aero so the aircraft flies the
// runway (start point, course, altitude + climb.up_m) at speed_mps airspeed.
AeroOutput aircraft_autopilot(const AircraftConfig& c, double rho, double g, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& p_ned, const Eigen::Vector3d& v_ned,
                              const Eigen::Vector3d& omega_body, const Eigen::Vector3d& wind_ned,
                              const Eigen::Vector3d& aero_force_ned, const PathClimb& climb = {});

}  // namespace netrec::sim::detail
