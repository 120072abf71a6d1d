#include "netrec/runner/truth_msg.h"

namespace netrec::runner {
namespace {
void fill_body(const sim::BodyTruth& b, int id, int64_t t_us, netrec::vehicle_state_t& v) {
  v.header.t_us = t_us;
  v.header.source_id = "sim/truth";
  v.vehicle_id = static_cast<int8_t>(id);
  for (int k = 0; k < 3; ++k) {
    v.position_ned_m[k] = b.position_ned_m[static_cast<size_t>(k)];
    v.velocity_ned_mps[k] = b.velocity_ned_mps[static_cast<size_t>(k)];
    v.angular_rate_body_radps[k] = b.angular_rate_body_radps[static_cast<size_t>(k)];
  }
  for (int k = 0; k < 4; ++k) v.attitude_q_wxyz[k] = b.attitude_q_wxyz[static_cast<size_t>(k)];
  v.quality = netrec::vehicle_state_t::QUALITY_RTK_FIXED;
  v.valid = true;
}
}  // namespace

netrec::sim_truth_t truth_message(const sim::Truth& t, int64_t t_us, int64_t seq) {
  netrec::sim_truth_t m{};
  m.header.t_us = t_us;
  m.header.seq = seq;
  m.header.source_id = "sim/truth";
  fill_body(t.aircraft, 0, t_us, m.vehicles[0]);
  fill_body(t.multirotors[0], 1, t_us, m.vehicles[1]);
  fill_body(t.multirotors[1], 2, t_us, m.vehicles[2]);
  for (int i = 0; i < 2; ++i) {
    auto& w = m.wires[i];
    const auto& tw = t.wires[i];
    w.header.t_us = t_us;
    w.header.source_id = "sim/truth";
    w.vehicle_id = static_cast<int8_t>(i + 1);
    w.tension_n = tw.tension_n;
    w.gimbal_phi_rad = tw.gimbal_phi_rad;
    w.gimbal_theta_rad = tw.gimbal_theta_rad;
    for (int k = 0; k < 3; ++k) {
      w.force_body_n[k] = tw.force_body_n[static_cast<size_t>(k)];
      w.force_ned_n[k] = tw.force_ned_n[static_cast<size_t>(k)];
    }
    w.valid = true;
  }
  for (int k = 0; k < 3; ++k) {
    m.net_centroid_ned_m[k] = t.net_centroid_ned_m[static_cast<size_t>(k)];
    m.net_velocity_ned_mps[k] = t.net_velocity_ned_mps[static_cast<size_t>(k)];
    m.wind_ned_mps[k] = t.wind_ned_mps[static_cast<size_t>(k)];
  }
  m.hooks_engaged = static_cast<int16_t>(t.hooks_engaged);
  m.caught = t.state == sim::CatchState::kCaught;
  m.torn_free = t.state == sim::CatchState::kTornFree;
  return m;
}

}  // namespace netrec::runner
