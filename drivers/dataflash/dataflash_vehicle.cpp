#include "netrec/dataflash/dataflash_vehicle.h"

#include <cmath>
#include <numbers>

namespace netrec::dataflash {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);
// ArduPilot GPS Status: 3 = 3D fix, 4 = DGPS, 5 = RTK float, 6 = RTK fixed.
int quality_from_gps_status(int status) {
  switch (status) {
    case 3: return netrec::vehicle_state_t::QUALITY_SINGLE;
    case 4: return netrec::vehicle_state_t::QUALITY_DGPS;
    case 5: return netrec::vehicle_state_t::QUALITY_RTK_FLOAT;
    case 6: return netrec::vehicle_state_t::QUALITY_RTK_FIXED;
    default: return netrec::vehicle_state_t::QUALITY_NONE;
  }
}
std::array<double, 3> to_ecef(double lat_deg, double lon_deg, double h_m) {
  const double lat = lat_deg * kDegToRad, lon = lon_deg * kDegToRad;
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * std::sin(lat) * std::sin(lat));
  return {(n + h_m) * std::cos(lat) * std::cos(lon), (n + h_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kWgs84E2) + h_m) * std::sin(lat)};
}
}  // namespace

std::array<double, 3> geodetic_to_ned(const GeodeticOrigin& o, double lat_deg, double lon_deg,
                                      double height_m) {
  const auto p = to_ecef(lat_deg, lon_deg, height_m);
  const auto p0 = to_ecef(o.lat_deg, o.lon_deg, o.height_m);
  const double dx = p[0] - p0[0], dy = p[1] - p0[1], dz = p[2] - p0[2];
  const double lat = o.lat_deg * kDegToRad, lon = o.lon_deg * kDegToRad;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  return {-sl * co * dx - sl * so * dy + cl * dz, -so * dx + co * dy, -cl * co * dx - cl * so * dy - sl * dz};
}

std::array<double, 4> euler_to_quaternion(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

void DataFlashVehicleExtractor::push(const Message& m) {
  const std::string& name = m.name();
  if (name == "GPS") {
    const auto spd = m.get("Spd"), crs = m.get("GCrs"), vz = m.get("VZ");
    if (spd && crs && vz) {
      vel_ned_mps_ = std::array<double, 3>{*spd * std::cos(*crs * kDegToRad),
                                           *spd * std::sin(*crs * kDegToRad), *vz};
    }
    gps_status_ = static_cast<int>(m.get("Status").value_or(0));
    num_sats_ = static_cast<int>(m.get("NSats").value_or(0));
    hdop_ = m.get("HDop").value_or(99.0);
  } else if (name == "ATT") {
    const auto r = m.get("Roll"), p = m.get("Pitch"), y = m.get("Yaw");
    if (r && p && y) q_wxyz_ = euler_to_quaternion(*r * kDegToRad, *p * kDegToRad, *y * kDegToRad);
  } else if (name == "POS") {
    const auto lat = m.get("Lat"), lon = m.get("Lng"), alt = m.get("Alt"), t = m.get("TimeUS");
    if (!lat || !lon || !alt || !t) return;
    if (!cfg_.origin) cfg_.origin = GeodeticOrigin{*lat, *lon, *alt};
    netrec::vehicle_state_t s{};
    s.header.t_us = static_cast<int64_t>(*t) + cfg_.time_offset_us;
    s.header.seq = seq_++;
    s.header.source_id = cfg_.source_id;
    s.vehicle_id = cfg_.vehicle_id;
    // POS Alt is above mean sea level; treated as the height of the origin's datum (the
    // geoid-ellipsoid separation cancels in the local frame).
    const auto ned = geodetic_to_ned(*cfg_.origin, *lat, *lon, *alt);
    for (int i = 0; i < 3; ++i) s.position_ned_m[i] = ned[static_cast<size_t>(i)];
    if (vel_ned_mps_) {
      for (int i = 0; i < 3; ++i) s.velocity_ned_mps[i] = (*vel_ned_mps_)[static_cast<size_t>(i)];
    }
    const auto q = q_wxyz_.value_or(std::array<double, 4>{1, 0, 0, 0});
    for (int i = 0; i < 4; ++i) s.attitude_q_wxyz[i] = q[static_cast<size_t>(i)];
    s.quality = static_cast<int8_t>(quality_from_gps_status(gps_status_));
    // HDOP x a nominal 1.5 m UERE: a documented rough sigma, not a receiver estimate.
    const double sigma = hdop_ * 1.5;
    s.position_sigma_ned_m[0] = s.position_sigma_ned_m[1] = sigma;
    s.position_sigma_ned_m[2] = 2.0 * sigma;
    s.valid = vel_ned_mps_.has_value() && q_wxyz_.has_value() && num_sats_ >= 4 &&
              s.quality != netrec::vehicle_state_t::QUALITY_NONE;
    out_.push_back(std::move(s));
  }
}

std::vector<netrec::vehicle_state_t> DataFlashVehicleExtractor::take() {
  std::vector<netrec::vehicle_state_t> r;
  r.swap(out_);
  return r;
}

}  // namespace netrec::dataflash
