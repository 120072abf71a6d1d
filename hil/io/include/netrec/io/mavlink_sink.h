// Controller outputs -> MAVLink setpoints for ArduCopter in GUIDED (and the companion
// computer's own HEARTBEAT and telemetry-rate requests).
//
// Per multirotor i (target_system = sysid of mr<i>, target_component 1), after a tick whose
// time is due for a setpoint (setpoint_rate_hz; always the outputs of the tick just made, never
// a repeated old one, so a stalled controller sends nothing and the vehicle's GUIDED timeout
// takes over):
//   setpoint = "position": SET_POSITION_TARGET_LOCAL_NED, frame MAV_FRAME_LOCAL_NED,
//     type_mask 0x0800 (yaw-rate ignored; position, velocity, acceleration and yaw used):
//       velocity  = v_d (the coordination controller's common velocity, eq. 3)
//       accel     = F_i / m_i + g (ArduCopter's acceleration target excludes gravity: its own
//                   hover thrust supplies -m g, so thrust = m (a - g) = F_i, wire feed-forward
//                   included)
//       position  = the multirotor's last measured position carried forward at v_d to the tick
//                   time (the loop closes in F_i; ArduCopter's position term only removes the
//                   drift between two setpoints)
//       yaw       = the runway course (heading along the runway, as the simulator holds it)
//   setpoint = "attitude": SET_ATTITUDE_TARGET, type_mask 0x07 (body rates ignored): attitude
//     whose body -z axis is along F_i at yaw = course, thrust = |F_i| / max_thrust in [0, 1]
//     (needs ArduCopter GUID_OPTIONS bit 3 "thrust as thrust"; else thrust is a climb rate).
//   A setpoint without authority (active = false) is a position hold: SET_POSITION_TARGET_LOCAL_NED
//     type_mask 0x0DF8 (position + yaw) at the last measured position.
// service(): HEARTBEAT (MAV_TYPE_ONBOARD_CONTROLLER) at 1 Hz and, every 5 s (0.2 s until a peer is
// known), SET_MESSAGE_INTERVAL
// (MAV_CMD 511) for ATTITUDE_QUATERNION, LOCAL_POSITION_NED / GLOBAL_POSITION_INT at
// telemetry_rate_hz and GPS_RAW_INT at gps_rate_hz to each vehicle, and GLOBAL_POSITION_INT at
// gps_rate_hz from the aircraft also when position = "local" (the wave-off's reposition target is
// placed from it; without it the wave-off can only fall back to DO_GO_AROUND).
// The aircraft's wave-off: once the controller's outputs carry aircraft_command.wave_off, the
// WaveOffCommander's commands (wave_off_commander.h: DO_REPOSITION into GUIDED ahead on the
// course at the climb altitude, then GUIDED_CHANGE_ALTITUDE at the climb rate; DO_GO_AROUND when
// refused) go to sysid_fw, resent until its COMMAND_ACK. ACKs and the aircraft's
// GLOBAL_POSITION_INT are read through a receive tap on the link, so they arrive whoever polls it
// (normally the MAVLink source that shares the link; without one nothing is received and each
// step is sent its 10 attempts unanswered).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "netrec/control/recovery_controller.h"
#include "netrec/io/mavlink_config.h"
#include "netrec/io/wave_off_commander.h"
#include "netrec/mavlink/link.h"

namespace netrec::io {

inline constexpr uint16_t kTypeMaskPosVelAccelYaw = 0x0800;
inline constexpr uint16_t kTypeMaskPositionHold = 0x0DF8;
inline constexpr uint8_t kAttitudeTypeMaskNoRates = 0x07;

struct SetpointMessages {
  bool position_hold = false;
  mavlink_set_position_target_local_ned_t position{};
  mavlink_set_attitude_target_t attitude{};
  bool use_attitude = false;
};

// The message for one multirotor at tick t_us (pure; exposed for tests).
// yaw_rad: the runway course in use (ControllerOutputs::runway_course_rad; default controller.runway).
SetpointMessages make_setpoint(const MavlinkConfig& cfg, const control::ControllerConfig& ctl, int multirotor_index,
                               int64_t t_us, const control::Setpoint& sp, const control::VehicleInput& own,
                               std::optional<double> yaw_rad = std::nullopt);

// The SET_MESSAGE_INTERVAL requests service() sends (pure; exposed for tests).
std::vector<mavlink_command_long_t> message_interval_requests(const MavlinkConfig& cfg);

class MavlinkSetpointSink {
 public:
  MavlinkSetpointSink(std::shared_ptr<mavlink::Link> link, MavlinkConfig cfg, control::ControllerConfig ctl);
  ~MavlinkSetpointSink();
  MavlinkSetpointSink(const MavlinkSetpointSink&) = delete;
  MavlinkSetpointSink& operator=(const MavlinkSetpointSink&) = delete;
  // After every tick (t_us on the controller clock; now_unix_us for signing and the tlog).
  void on_tick(int64_t t_us, const control::ControllerOutputs& o, const control::ControllerInputs& in, int64_t now_unix_us);
  void service(int64_t now_unix_us);
  uint64_t setpoints_sent() const { return sent_; }
  const WaveOffCommander& wave_off() const { return wave_off_; }

 private:
  void on_frame(const mavlink::Frame& f);
  void send_commands(int64_t now_unix_us);
  std::shared_ptr<mavlink::Link> link_;
  MavlinkConfig cfg_;
  control::ControllerConfig ctl_;
  int64_t period_us_;
  std::optional<int64_t> next_send_us_;
  int64_t next_heartbeat_us_ = 0, next_interval_us_ = 0;
  uint64_t sent_ = 0;
  WaveOffCommander wave_off_;
  int tap_ = -1;
};

}  // namespace netrec::io
