// MTS-360 gimbal kinematics: NTNU mapping, wrap-around, mounting, NED rotation, invalid data.
#include <gtest/gtest.h>

#include <cmath>

#include "netrec/tension/gimbal.h"

using namespace netrec::tension;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST(Gimbal, NtnuPresetMapping) {
  const GimbalConfig c = GimbalConfig::ntnu_preset();
  auto g = gimbal_angles(c, 180.0, 180.0, true, true);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR((wire_unit_body(c, g) - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-15);  // hanging straight down
  g = gimbal_angles(c, 170.0, 180.0, true, true);  // phi = -(170 - 180) = +10 deg
  EXPECT_NEAR(g.phi_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR((wire_unit_body(c, g) - Eigen::Vector3d(0, -std::sin(10 * kDeg), std::cos(10 * kDeg))).norm(), 0, 1e-12);
  g = gimbal_angles(c, 180.0, 200.0, true, true);  // theta = +20 deg: wire trails toward +x
  EXPECT_NEAR(g.theta_rad, 20 * kDeg, 1e-12);
  EXPECT_NEAR((wire_unit_body(c, g) - Eigen::Vector3d(std::sin(20 * kDeg), 0, std::cos(20 * kDeg))).norm(), 0, 1e-12);
  g = gimbal_angles(c, 150.0, 210.0, true, true);
  EXPECT_NEAR(wire_unit_body(c, g).norm(), 1.0, 1e-15);
}

TEST(Gimbal, ZeroAcrossTheEncoderWrapAndSigns) {
  GimbalConfig c;
  c.zero1_deg = 355.0;  // encoder mounted so that "down" reads 355 deg
  c.sign1 = 1.0;
  c.zero2_deg = 0.0;
  auto g = gimbal_angles(c, 5.0, 359.0, true, true);
  EXPECT_NEAR(g.phi_rad, 10 * kDeg, 1e-12);     // 5 - 355 wraps to +10
  EXPECT_NEAR(g.theta_rad, -1 * kDeg, 1e-12);   // 359 - 0 wraps to -1
  EXPECT_TRUE(g.valid);
}

TEST(Gimbal, InvalidEncoderOrOutOfRangeIsNeverValid) {
  const GimbalConfig c;
  EXPECT_FALSE(gimbal_angles(c, 180, 180, false, true).valid);
  EXPECT_FALSE(gimbal_angles(c, 180, 180, true, false).valid);
  EXPECT_FALSE(gimbal_angles(c, 0, 180, true, true).valid);   // phi = 180 deg: wire above the gimbal
  EXPECT_FALSE(gimbal_angles(c, 180, 270, true, true).valid);  // theta = 90 deg
  EXPECT_FALSE(gimbal_angles(c, NAN, 180, true, true).valid);
}

TEST(Gimbal, MountingAndBodyToNed) {
  GimbalConfig c;
  c.mount_yaw_rad = 90 * kDeg;  // gimbal x axis points along body y
  auto g = gimbal_angles(c, 180, 200, true, true);
  const Eigen::Vector3d u = wire_unit_body(c, g);
  EXPECT_NEAR(u.x(), 0, 1e-12);
  EXPECT_NEAR(u.y(), std::sin(20 * kDeg), 1e-12);
  // Vehicle yawed 90 deg (nose east): body x -> NED east.
  const Eigen::Matrix3d r = body_to_ned(0, 0, 90 * kDeg);
  EXPECT_NEAR((r * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-12);
  // Rolled 90 deg right: body y -> NED down.
  EXPECT_NEAR((body_to_ned(90 * kDeg, 0, 0) * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-12);
}
