#include "netrec/sim/aircraft_aero.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace netrec::sim::detail {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

double lift_coefficient(const AircraftConfig& c, double alpha) {
  const double a_stall = c.cl_max / c.cl_alpha_per_rad;
  if (std::abs(alpha) <= a_stall) return c.cl_alpha_per_rad * alpha;
  // Beyond stall: blend to a flat plate, continuous at the stall angle. A stalled plate's force
  // is normal to it, C_N = cd_90 sin(alpha), so its lift is C_N cos(alpha) = cd_90 / 2 sin(2 alpha)
  // and its drag the cd_90 sin^2(alpha) of aircraft_aero (Viterna & Corrigan, NASA CP-2230, 1982:
  // the same C_D,max in both; theirs for this aspect ratio is 1.11 + 0.018 AR = 1.21).
  const double plate = 0.5 * c.cd_90 * std::sin(2.0 * alpha);
  const double at_stall = std::copysign(c.cl_max, alpha);
  const double w = std::min(1.0, (std::abs(alpha) - a_stall) / (10.0 * kDeg));
  return (1.0 - w) * at_stall + w * plate;
}
}  // namespace

AeroOutput aircraft_aero(const AircraftConfig& c, double rho, const Eigen::Matrix3d& R, const Eigen::Vector3d& v,
                         const Eigen::Vector3d& omega, const Eigen::Vector3d& wind) {
  AeroOutput out;
  out.torque_body_nm = -c.rotational_damping_nms * omega;
  const Eigen::Vector3d vb = R.transpose() * (v - wind);
  const double V = vb.norm();
  if (V < 1e-3) return out;
  const double q = 0.5 * rho * V * V;
  const double alpha = std::atan2(vb.z(), vb.x());
  const double cl = lift_coefficient(c, alpha);
  const double sa = std::sin(alpha);
  const double cd = c.cd0 + c.induced_drag_k * cl * cl + c.cd_90 * sa * sa;
  const Eigen::Vector3d vhat = vb / V;
  Eigen::Vector3d f_b = -q * c.wing_area_m2 * cd * vhat;
  // Lift: perpendicular to the x-z part of the air velocity, "up" (-z) for positive alpha.
  Eigen::Vector3d vxz(vb.x(), 0.0, vb.z());
  if (vxz.norm() > 1e-6) {
    const Eigen::Vector3d ldir = Eigen::Vector3d::UnitY().cross(vxz.normalized());
    f_b += q * c.wing_area_m2 * cl * ldir * (vxz.norm() / V);
  }
  // Side drag of the fuselage pod and winglets (~0.15 m^2 flat).
  f_b.y() -= 0.5 * rho * 0.15 * c.cd_90 * std::abs(vb.y()) * vb.y();
  out.force_ned_n = R * f_b;
  return out;
}

AeroOutput aircraft_autopilot(const AircraftConfig& c, double rho, double g, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& omega,
                              const Eigen::Vector3d& wind, const Eigen::Vector3d& aero_f, const PathClimb& climb) {
  AeroOutput out;
  const double course = c.course_deg * kDeg;
  const Eigen::Vector3d cross(-std::sin(course), std::cos(course), 0.0);
  const Eigen::Vector3d start(c.start_ned_m[0], c.start_ned_m[1], c.start_ned_m[2]);
  const Eigen::Vector3d va = v - wind;
  const double V = std::max(va.norm(), 1.0);
  // Path hold (elevator/aileron authority abstracted as a force): altitude and cross-track PD,
  // plus the lift deficit/excess so a gust perturbs but does not run away.
  const Eigen::Vector3d e = p - start;
  const double e_cross = e.dot(cross), v_cross = v.dot(cross);
  const double wn = 1.0, zeta = 0.9;
  Eigen::Vector3d path_f = -c.mass_kg * (wn * wn * e_cross + 2 * zeta * wn * v_cross) * cross;
  // Altitude: the approach altitude, raised by a wave-off climb (up is -z), its rate fed forward.
  path_f.z() += -c.mass_kg * (wn * wn * (e.z() + climb.up_m) + 2 * zeta * wn * (v.z() + climb.up_rate_mps));
  // Thrust along the nose holds the airspeed: it cancels every other force along the air
  // velocity (drag, gravity, the path-hold forces) and closes the error with tau = 0.5 s, so the
  // airspeed settles on speed_mps exactly (a drag-only feed-forward left 14.65 of 15 m/s).
  const Eigen::Vector3d nose = R.col(0);
  const Eigen::Vector3d vhat = va / V;
  const Eigen::Vector3d other = aero_f + path_f + Eigen::Vector3d(0, 0, c.mass_kg * g);
  const double nose_along = std::max(nose.dot(vhat), 0.5);  // never divide by a sideways nose
  const double thrust = std::clamp((-other.dot(vhat) + c.mass_kg * 2.0 * (c.speed_mps - va.norm())) / nose_along, 0.0,
                                   2.0 * c.mass_kg * std::max(g, 1.0));
  out.force_ned_n = thrust * nose + path_f;
  // Attitude hold: wings level, trim pitch for lift = weight at this airspeed, heading = course.
  const double q = 0.5 * rho * V * V;
  const double qs = q * c.wing_area_m2;
  const double alpha_trim = qs > 1e-9 ? std::clamp(c.mass_kg * g / qs / c.cl_alpha_per_rad, 0.0, 0.3) : 0.0;
  const double gamma = std::atan2(-va.z(), va.head<2>().norm());
  const double pitch = alpha_trim + gamma;
  const double cy = std::cos(course), sy = std::sin(course), cp = std::cos(pitch), sp = std::sin(pitch);
  Eigen::Matrix3d Rd;
  Rd << cy * cp, -sy, cy * sp, sy * cp, cy, sy * sp, -sp, 0.0, cp;
  const Eigen::Matrix3d E = 0.5 * (Rd.transpose() * R - R.transpose() * Rd);
  const Eigen::Vector3d eR(E(2, 1), E(0, 2), E(1, 0));
  const Eigen::Vector3d J(c.inertia_kgm2[0], c.inertia_kgm2[1], c.inertia_kgm2[2]);
  const double an = 8.0;
  out.torque_body_nm = J.cwiseProduct(-an * an * eR - 2.0 * 0.8 * an * omega);
  return out;
}

}  // namespace netrec::sim::detail
