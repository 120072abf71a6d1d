#include "netrec/tension/lcm_adapter.h"

namespace netrec::tension {

static_assert(kStatusOverload == 1 && kStatusNoAttitude == 128, "status bits follow wire_tension_t");

netrec::wire_tension_t to_lcm(const WireTension& w, int8_t vehicle_id, const std::string& source_id, int64_t seq) {
  netrec::wire_tension_t m{};
  m.header.t_us = w.t_us;
  m.header.seq = seq;
  m.header.source_id = source_id;
  m.vehicle_id = vehicle_id;
  m.tension_n = w.tension_n;
  m.gimbal_phi_rad = w.gimbal_phi_rad;
  m.gimbal_theta_rad = w.gimbal_theta_rad;
  for (int i = 0; i < 3; ++i) {
    m.force_body_n[i] = w.force_body_n[i];
    m.force_ned_n[i] = w.force_ned_n[i];
  }
  m.status = w.status;
  m.valid = w.valid;
  return m;
}

}  // namespace netrec::tension
