// Vehicle states from an ArduPilot DataFlash log: POS (position), GPS (velocity, fix status),
// ATT (attitude) -> netrec::vehicle_state_t in the local NED frame at a configured origin.
//
// Inputs: decoded DataFlash messages in log order (push()). Outputs: one state per POS message
// (pop via take()), stamped with the message's TimeUS (µs since the autopilot booted) plus
// time_offset_us. Velocity and attitude are the latest GPS/ATT values at or before that POS
// message; until both have been seen the state is marked invalid. The origin is either given
// or, when absent, the first POS position (so a flight log replays around 0,0,0).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "netrec/dataflash/dataflash_parser.h"
#include "netrec/vehicle_state_t.hpp"

namespace netrec::dataflash {

struct GeodeticOrigin {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;
};

struct VehicleExtractConfig {
  int8_t vehicle_id = netrec::vehicle_state_t::VEHICLE_FIXED_WING;
  std::optional<GeodeticOrigin> origin;
  int64_t time_offset_us = 0;
  std::string source_id = "dataflash";
};

class DataFlashVehicleExtractor {
 public:
  explicit DataFlashVehicleExtractor(VehicleExtractConfig cfg) : cfg_(std::move(cfg)) {}
  void push(const Message& m);
  std::vector<netrec::vehicle_state_t> take();
  const std::optional<GeodeticOrigin>& origin() const { return cfg_.origin; }

 private:
  VehicleExtractConfig cfg_;
  std::optional<std::array<double, 3>> vel_ned_mps_;
  std::optional<std::array<double, 4>> q_wxyz_;
  int gps_status_ = 0;
  int num_sats_ = 0;
  double hdop_ = 99.0;
  int64_t seq_ = 0;
  std::vector<netrec::vehicle_state_t> out_;
};

// WGS-84 geodetic -> local NED at `origin` (exact through ECEF; mm-accurate at flight ranges).
std::array<double, 3> geodetic_to_ned(const GeodeticOrigin& origin, double lat_deg, double lon_deg,
                                      double height_m);
// ZYX Euler angles (roll, pitch, yaw, radians) -> unit quaternion body->NED (w, x, y, z).
std::array<double, 4> euler_to_quaternion(double roll_rad, double pitch_rad, double yaw_rad);

}  // namespace netrec::dataflash
