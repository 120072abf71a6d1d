// The controller's wave-off (control::AircraftCommand) as MAVLink commands to ArduPlane: sent
// once per wave-off event and resent until the aircraft answers with COMMAND_ACK. Pure: frames
// in, commands out, time passed in; no I/O (MavlinkSetpointSink sends what due() returns).
//
// Steps (what ArduPlane's GCS_Mavlink.cpp handles, and in which mode: docs/MAVLINK.md):
//   1. reposition: COMMAND_INT MAV_CMD_DO_REPOSITION, frame MAV_FRAME_GLOBAL (altitude AMSL),
//      param1 -1 (default speed), param2 MAV_DO_REPOSITION_FLAGS_CHANGE_MODE (AUTO -> GUIDED),
//      param3 0 (WP_LOITER_RAD), param4 0 (clockwise), x/y = lat/lon * 1e7 of the point ahead_m
//      along the runway course from the aircraft's last GLOBAL_POSITION_INT, z = its altitude +
//      the climb. The aircraft flies straight on towards that point and climbs (TECS).
//   2. climb rate (after an ACCEPTED reposition): COMMAND_INT MAV_CMD_GUIDED_CHANGE_ALTITUDE,
//      frame MAV_FRAME_GLOBAL, z = the same altitude, param3 = the climb rate (m/s). ArduPlane
//      takes it in GUIDED only; refused, the climb runs at TECS_CLMB_MAX.
//   go-around (the reposition refused, unanswered, or no aircraft position known yet): COMMAND_LONG
//      MAV_CMD_DO_GO_AROUND, param1 = the climb-to altitude above home (0: ArduPlane's default).
//      ArduPlane accepts it only in AUTO while flying a landing (trigger_land_abort).
// Each step is sent at once and resent every retry_us (COMMAND_LONG with confirmation 1, 2, ...)
// until a COMMAND_ACK for its command comes from the aircraft, at most `attempts` times.
// MAV_RESULT_IN_PROGRESS stops the resending and waits for the final result, for at most
// in_progress_timeout_us: a final ACK that never comes counts as unanswered (the reposition falls
// back to the go-around), so a wave-off never hangs on an autopilot that went silent.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "netrec/mavlink/messages.h"

namespace netrec::io {

struct WaveOffRequest {
  double climb_m = 0.0;         // above the aircraft's altitude when it is waved off
  double climb_rate_mps = 0.0;
  double course_rad = 0.0;      // the runway course it keeps flying
};

struct MavlinkCommand {
  bool is_int = false;  // COMMAND_INT (else COMMAND_LONG)
  mavlink_command_int_t int_cmd{};
  mavlink_command_long_t long_cmd{};
  uint16_t id() const { return is_int ? int_cmd.command : long_cmd.command; }
};

class WaveOffCommander {
 public:
  enum class Step { idle, reposition, climb_rate, go_around, done, failed };
  struct Options {
    uint8_t target_sysid = 1;      // the aircraft (MavlinkConfig::sysid[0])
    uint8_t target_compid = MAV_COMP_ID_AUTOPILOT1;
    int64_t retry_us = 100000;     // 0.1 s: a lost command costs one retry, not the wave-off
    int attempts = 10;             // per step: 1 s of retries, then the next step
    double ahead_m = 500.0;        // reposition target along the course (past the net)
    int64_t in_progress_timeout_us = 1000000;  // after IN_PROGRESS: the final ACK's deadline
  };
  explicit WaveOffCommander(Options o) : opt_(o) {}

  // The aircraft's latest GLOBAL_POSITION_INT (the reposition target is placed from it).
  void on_position(const mavlink_global_position_int_t& p) { position_ = p; }
  // The wave-off event; later calls are ignored (one command sequence per wave-off).
  void start(const WaveOffRequest& r, int64_t now_us);
  // A COMMAND_ACK sent by the aircraft.
  void on_ack(const mavlink_command_ack_t& ack, int64_t now_us);
  // The command to send now (first transmission or a retry), if any.
  std::optional<MavlinkCommand> due(int64_t now_us);

  Step step() const { return step_; }
  // What happened, for logs and the run summary: "reposition ACCEPTED; climb rate ACCEPTED".
  const std::string& outcome() const { return outcome_; }
  uint64_t sent() const { return sent_; }

 private:
  void enter(Step s, int64_t now_us);
  MavlinkCommand build() const;
  Options opt_;
  Step step_ = Step::idle;
  WaveOffRequest req_;
  std::optional<mavlink_global_position_int_t> position_;
  std::optional<mavlink_global_position_int_t> at_start_;  // the position the targets use
  int tries_ = 0;
  bool waiting_final_ = false;
  int64_t next_us_ = 0;
  uint64_t sent_ = 0;
  std::string outcome_;
};

const char* to_string(WaveOffCommander::Step s);

}  // namespace netrec::io
