#include "netrec/tension/gimbal.h"

#include <Eigen/Geometry>
#include <cmath>

namespace netrec::tension {

double wrap180_deg(double a) {
  double w = std::fmod(a + 180.0, 360.0);
  if (w < 0) w += 360.0;
  return w - 180.0;
}

GimbalAngles gimbal_angles(const GimbalConfig& cfg, double a1_deg, double a2_deg, bool enc1_valid, bool enc2_valid) {
  GimbalAngles g;
  const double phi_deg = cfg.sign1 * wrap180_deg(a1_deg - cfg.zero1_deg);
  const double theta_deg = cfg.sign2 * wrap180_deg(a2_deg - cfg.zero2_deg);
  g.phi_rad = phi_deg * M_PI / 180.0;
  g.theta_rad = theta_deg * M_PI / 180.0;
  g.valid = enc1_valid && enc2_valid && std::isfinite(phi_deg) && std::isfinite(theta_deg) &&
            std::abs(phi_deg) <= cfg.max_deflection_deg && std::abs(theta_deg) <= cfg.max_deflection_deg;
  return g;
}

Eigen::Matrix3d body_to_ned(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d wire_unit_body(const GimbalConfig& cfg, const GimbalAngles& g) {
  const Eigen::Vector3d u_g(std::cos(g.phi_rad) * std::sin(g.theta_rad), -std::sin(g.phi_rad),
                            std::cos(g.phi_rad) * std::cos(g.theta_rad));
  return body_to_ned(cfg.mount_roll_rad, cfg.mount_pitch_rad, cfg.mount_yaw_rad) * u_g;
}

}  // namespace netrec::tension
