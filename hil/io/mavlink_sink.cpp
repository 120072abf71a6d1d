#include "netrec/io/mavlink_sink.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace netrec::io {
namespace {
constexpr uint8_t kAutopilotCompid = MAV_COMP_ID_AUTOPILOT1;
constexpr int64_t kHeartbeatPeriodUs = 1000000;
constexpr int64_t kIntervalRequestPeriodUs = 5000000;
constexpr int64_t kIntervalRetryUs = 200000;

uint32_t boot_ms(int64_t t_us) { return static_cast<uint32_t>(static_cast<uint64_t>(t_us / 1000) & 0xffffffffu); }

// Attitude whose body -z axis points along f (the thrust direction) at heading yaw.
Eigen::Quaterniond attitude_for_force(const Eigen::Vector3d& f, double yaw_rad) {
  const double n = f.norm();
  const Eigen::Vector3d zb = n > 1e-9 ? Eigen::Vector3d(-f / n) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d xc(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  Eigen::Vector3d yb = zb.cross(xc);
  if (yb.norm() < 1e-6) yb = Eigen::Vector3d(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  yb.normalize();
  const Eigen::Vector3d xb = yb.cross(zb);
  Eigen::Matrix3d r;
  r.col(0) = xb;
  r.col(1) = yb;
  r.col(2) = zb;
  return Eigen::Quaterniond(r).normalized();
}
}  // namespace

SetpointMessages make_setpoint(const MavlinkConfig& cfg, const control::ControllerConfig& ctl, int i, int64_t t_us,
                               const control::Setpoint& sp, const control::VehicleInput& own, std::optional<double> yaw_rad) {
  SetpointMessages m;
  const auto idx = static_cast<size_t>(i);
  const uint8_t target = cfg.sysid[idx + 1];
  const double yaw = yaw_rad.value_or(ctl.runway.course_rad);
  auto& p = m.position;
  p.time_boot_ms = boot_ms(t_us);
  p.target_system = target;
  p.target_component = kAutopilotCompid;
  p.coordinate_frame = MAV_FRAME_LOCAL_NED;
  p.yaw = static_cast<float>(yaw);
  if (!sp.active) {
    m.position_hold = true;
    p.type_mask = kTypeMaskPositionHold;
    p.x = static_cast<float>(own.position_ned_m.x());
    p.y = static_cast<float>(own.position_ned_m.y());
    p.z = static_cast<float>(own.position_ned_m.z());
    return m;
  }
  if (cfg.setpoint == "attitude") {
    m.use_attitude = true;
    auto& a = m.attitude;
    a.time_boot_ms = boot_ms(t_us);
    a.target_system = target;
    a.target_component = kAutopilotCompid;
    a.type_mask = kAttitudeTypeMaskNoRates;
    const Eigen::Quaterniond q = attitude_for_force(sp.force_ned_n, yaw);
    a.q[0] = static_cast<float>(q.w());
    a.q[1] = static_cast<float>(q.x());
    a.q[2] = static_cast<float>(q.y());
    a.q[3] = static_cast<float>(q.z());
    a.thrust = static_cast<float>(std::clamp(sp.force_ned_n.norm() / ctl.formation.max_thrust_n, 0.0, 1.0));
    return m;
  }
  p.type_mask = kTypeMaskPosVelAccelYaw;
  const double carry_s = std::max(0.0, t_us * 1e-6 - own.t_s);
  const Eigen::Vector3d pos = own.position_ned_m + sp.velocity_ned_mps * carry_s;
  const Eigen::Vector3d acc = sp.force_ned_n / ctl.formation.mass_kg[idx] + Eigen::Vector3d(0, 0, ctl.formation.gravity_mps2);
  p.x = static_cast<float>(pos.x());
  p.y = static_cast<float>(pos.y());
  p.z = static_cast<float>(pos.z());
  p.vx = static_cast<float>(sp.velocity_ned_mps.x());
  p.vy = static_cast<float>(sp.velocity_ned_mps.y());
  p.vz = static_cast<float>(sp.velocity_ned_mps.z());
  p.afx = static_cast<float>(acc.x());
  p.afy = static_cast<float>(acc.y());
  p.afz = static_cast<float>(acc.z());
  return m;
}

MavlinkSetpointSink::MavlinkSetpointSink(std::shared_ptr<mavlink::Link> link, MavlinkConfig cfg, control::ControllerConfig ctl)
    : link_(std::move(link)), cfg_(std::move(cfg)), ctl_(std::move(ctl)), wave_off_([&] {
        WaveOffCommander::Options o;
        o.target_sysid = cfg_.sysid[0];
        return o;
      }()) {
  period_us_ = static_cast<int64_t>(std::llround(1e6 / cfg_.setpoint_rate_hz));
  tap_ = link_->add_receive_tap([this](const mavlink::Frame& f) { on_frame(f); });
}

MavlinkSetpointSink::~MavlinkSetpointSink() { link_->remove_receive_tap(tap_); }

void MavlinkSetpointSink::on_frame(const mavlink::Frame& f) {
  if (f.sysid != cfg_.sysid[0]) return;  // only the aircraft's answers and position matter here
  mavlink_command_ack_t ack;
  mavlink_global_position_int_t gp;
  if (mavlink::decode(f, ack)) {
    wave_off_.on_ack(ack, f.t_rx_us);
  } else if (mavlink::decode(f, gp)) {
    wave_off_.on_position(gp);
  }
}

void MavlinkSetpointSink::send_commands(int64_t now_unix_us) {
  while (const auto c = wave_off_.due(now_unix_us)) {
    c->is_int ? link_->send(c->int_cmd, now_unix_us) : link_->send(c->long_cmd, now_unix_us);
  }
}

void MavlinkSetpointSink::on_tick(int64_t t_us, const control::ControllerOutputs& o, const control::ControllerInputs& in,
                                  int64_t now_unix_us) {
  const auto& cmd = o.aircraft_command;
  if (cmd.wave_off && wave_off_.step() == WaveOffCommander::Step::idle) {
    // The climb is relative to where the aircraft is now (its GLOBAL_POSITION_INT altitude + climb).
    const double climb_m = std::max(0.0, in.aircraft.position_ned_m.z() - cmd.target_down_m);
    wave_off_.start({climb_m, cmd.climb_rate_mps, cmd.course_rad}, now_unix_us);
  }
  send_commands(now_unix_us);
  if (!next_send_us_) next_send_us_ = t_us;
  if (t_us < *next_send_us_) return;
  // Next due time on the setpoint grid; a long gap does not cause a burst of catch-up sends.
  while (*next_send_us_ <= t_us) *next_send_us_ += period_us_;
  for (int i = 0; i < 2; ++i) {
    const auto& own = in.multirotor[static_cast<size_t>(i)];
    const auto& sp = o.setpoint[static_cast<size_t>(i)];
    if (!sp.active && own.t_s <= 0.0) continue;  // nothing known to hold at yet
    const auto m = make_setpoint(cfg_, ctl_, i, t_us, sp, own, o.runway_course_rad);
    const bool ok = m.use_attitude ? link_->send(m.attitude, now_unix_us) : link_->send(m.position, now_unix_us);
    if (ok) ++sent_;
  }
}

std::vector<mavlink_command_long_t> message_interval_requests(const MavlinkConfig& cfg) {
  const uint32_t pos_msg = cfg.position == "global" ? MAVLINK_MSG_ID_GLOBAL_POSITION_INT : MAVLINK_MSG_ID_LOCAL_POSITION_NED;
  auto request = [](uint8_t sys, uint32_t msgid, double hz) {
    mavlink_command_long_t c{};
    c.target_system = sys;
    c.target_component = kAutopilotCompid;
    c.command = MAV_CMD_SET_MESSAGE_INTERVAL;
    c.param1 = static_cast<float>(msgid);
    c.param2 = static_cast<float>(1e6 / hz);
    return c;
  };
  std::vector<mavlink_command_long_t> out;
  for (const uint8_t sys : cfg.sysid) {
    out.push_back(request(sys, MAVLINK_MSG_ID_ATTITUDE_QUATERNION, cfg.telemetry_rate_hz));
    out.push_back(request(sys, pos_msg, cfg.telemetry_rate_hz));
    out.push_back(request(sys, MAVLINK_MSG_ID_GPS_RAW_INT, cfg.gps_rate_hz));
  }
  // The aircraft's geodetic position for the wave-off's reposition target (wave_off_commander.h).
  if (pos_msg != MAVLINK_MSG_ID_GLOBAL_POSITION_INT)
    out.push_back(request(cfg.sysid[0], MAVLINK_MSG_ID_GLOBAL_POSITION_INT, cfg.gps_rate_hz));
  return out;
}

void MavlinkSetpointSink::service(int64_t now_unix_us) {
  send_commands(now_unix_us);  // retries between ticks
  if (now_unix_us >= next_heartbeat_us_) {
    next_heartbeat_us_ = now_unix_us + kHeartbeatPeriodUs;
    mavlink_heartbeat_t hb{};
    hb.type = MAV_TYPE_ONBOARD_CONTROLLER;
    hb.autopilot = MAV_AUTOPILOT_INVALID;
    hb.system_status = MAV_STATE_ACTIVE;
    hb.mavlink_version = 3;
    link_->send(hb, now_unix_us);
  }
  if (now_unix_us >= next_interval_us_) {
    bool all_sent = true;
    for (const auto& c : message_interval_requests(cfg_)) all_sent = link_->send(c, now_unix_us) && all_sent;
    // A listening link has nobody to send to until the vehicles are heard: retry soon.
    next_interval_us_ = now_unix_us + (all_sent ? kIntervalRequestPeriodUs : kIntervalRetryUs);
  }
}

}  // namespace netrec::io
