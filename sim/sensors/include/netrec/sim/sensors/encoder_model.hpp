// Gimbal encoder model: wire direction -> two gimbal angles -> two MTS-360 SPI responses.
//
// Gimbal kinematics (must match the tension driver's inverse): u = unit vector of the wire from
// the attachment point toward the net, in the multirotor body frame (x fwd, y right, z down);
// hanging straight down u = (0, 0, 1). phi = atan2(-u_y, u_z) (rotation about body x),
// theta = asin(u_x) (rotation about the gimbal's second axis) so that
// u = (sin th, -sin ph cos th, cos ph cos th). Encoder angles: a1 = a1_zero + phi / a1_sign...,
// i.e. phi = a1_sign * (a1 - a1_zero), theta = a2_sign * (a2 - a2_zero) (NTNU mounting default).
#pragma once

#include <array>

#include "netrec/sim/sensors/random.hpp"
#include "netrec/sim/sensors/sensor_config.hpp"
#include "netrec/sim/sensors/sensor_output.hpp"

namespace netrec::sim {

struct GimbalAngles {
  double phi_rad = 0.0;
  double theta_rad = 0.0;
};

// u need not be normalised; a zero vector gives (0, 0).
GimbalAngles gimbal_angles_from_direction(const std::array<double, 3>& u_body);
std::array<double, 3> direction_from_gimbal_angles(const GimbalAngles& a);

// Build the MLX90316-protocol word of an angle (degrees, wrapped to [0, 360)).
std::uint16_t mts360_angle_word(double angle_deg, int resolution_bits);
// Error word: bits[1:0] = 10, bit 5 field too weak (weak = true) or bit 4 too strong.
std::uint16_t mts360_error_word(bool weak);
std::array<std::uint8_t, 6> mts360_spi_transfer(std::uint16_t word);

class EncoderModel {
 public:
  EncoderModel(const EncoderConfig& cfg, Rng rng, int wire);
  // Both encoders' responses at t_s for the true gimbal angles.
  std::array<EncoderSpiResponse, 2> read(const GimbalAngles& truth, double t_s);
  // Encoder angles (deg) for gimbal angles, per the configured mounting.
  std::array<double, 2> encoder_angles_deg(const GimbalAngles& g) const;

 private:
  EncoderConfig cfg_;
  Rng rng_;
  int wire_;
};

}  // namespace netrec::sim
