// MTS-360 gimbal kinematics: two encoder angles -> wire direction in the multirotor body frame
// (FRD: x forward, y right, z down) -> force vector, and with the vehicle attitude -> NED.
//
// Gimbal angles from the encoder angles a1, a2 (deg, 0..360):
//   phi   = sign1 * wrap180(a1 - zero1_deg)      rotation about the gimbal x axis
//   theta = sign2 * wrap180(a2 - zero2_deg)      rotation about the gimbal y axis
// The NTNU setup (ntnu_preset()) is phi = -(a1 - 180), theta = (a2 - 180), zero = wire hanging
// straight down. Wire unit vector (from the attachment point along the wire, toward the load):
//   u_g = R_y(theta) R_x(phi) e_z = [cos(phi) sin(theta), -sin(phi), cos(phi) cos(theta)]
//   u_b = R_mount * u_g                              (gimbal mounted rotated on the airframe)
// The wire pulls the multirotor along u_b: force_body = tension * u_b. force_ned = R_nb force_body
// with R_nb from roll/pitch/yaw (ZYX). Angles beyond max_deflection_deg (the wire would be above
// the gimbal's mechanical range) are rejected as invalid.
#pragma once

#include <Eigen/Core>

namespace netrec::tension {

struct GimbalConfig {
  double zero1_deg = 180.0, zero2_deg = 180.0;
  double sign1 = -1.0, sign2 = 1.0;
  double mount_roll_rad = 0.0, mount_pitch_rad = 0.0, mount_yaw_rad = 0.0;
  double max_deflection_deg = 85.0;

  static GimbalConfig ntnu_preset() { return GimbalConfig{}; }
};

struct GimbalAngles {
  double phi_rad = 0.0;
  double theta_rad = 0.0;
  bool valid = false;
};

double wrap180_deg(double a);
// Encoder angles (deg) -> gimbal angles; valid = both encoders valid and inside the range.
GimbalAngles gimbal_angles(const GimbalConfig& cfg, double a1_deg, double a2_deg, bool enc1_valid, bool enc2_valid);
// Unit vector of the wire in the body frame.
Eigen::Vector3d wire_unit_body(const GimbalConfig& cfg, const GimbalAngles& g);
// Rotation body -> NED (ZYX Euler: yaw, pitch, roll).
Eigen::Matrix3d body_to_ned(double roll_rad, double pitch_rad, double yaw_rad);

}  // namespace netrec::tension
