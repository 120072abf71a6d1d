// The flying wing's aerodynamics (aircraft_aero.h) beyond stall, against the flat plate's closed
// form: a stalled plate's force is normal to it, C_N = cd_90 sin(alpha) (Viterna & Corrigan,
// NASA CP-2230, 1982), so lift cd_90 / 2 sin(2 alpha) and drag cd_90 sin^2(alpha), plus the
// profile and induced drag cd0 + k CL^2 along the air velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "netrec/sim/aircraft_aero.h"

using namespace netrec::sim;

TEST(AircraftAero, StalledWingIsAFlatPlate) {
  const AircraftConfig c;
  const double rho = 1.225, V = 10.0, q_s = 0.5 * rho * V * V * c.wing_area_m2;
  // Beyond the stall (cl_max / cl_alpha = 18 deg) and its 10-degree blend.
  for (double alpha_deg : {30.0, 45.0, 60.0, 80.0}) {
    const double a = alpha_deg * std::numbers::pi / 180.0;
    // Body axes = NED (R = I): air from ahead and below, alpha = atan2(w, u).
    const Eigen::Vector3d v(V * std::cos(a), 0.0, V * std::sin(a));
    const auto out = detail::aircraft_aero(c, rho, Eigen::Matrix3d::Identity(), v, Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero());
    const double cl = 0.5 * c.cd_90 * std::sin(2.0 * a);
    const double parasitic = c.cd0 + c.induced_drag_k * cl * cl;
    // Normal to the plate (up, -z) and along its chord (x).
    EXPECT_NEAR(-out.force_ned_n.z(), q_s * std::sin(a) * (c.cd_90 + parasitic), 1e-9 * q_s) << alpha_deg << " deg";
    EXPECT_NEAR(out.force_ned_n.x(), -q_s * parasitic * std::cos(a), 1e-9 * q_s) << alpha_deg << " deg";
    // The chordwise force is a drag: never a suction forward along the chord (a 2-D plate's
    // 0.9 sin 2 alpha lift with a finite plate's 1.2 drag gave one).
    EXPECT_LT(out.force_ned_n.x(), 0.0) << alpha_deg << " deg";
  }
}
