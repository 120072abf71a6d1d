// TensionFrontend: CAN frames of one sensor node -> wire tension vector (ArduPilot-style
// frontend: it owns sequence-gap detection, staleness and health; the byte decoding is the
// DBC-generated codec, the physics is calibration.h + gimbal.h).
//
//   TensionFrontend fe(config);
//   for each received can::TimedFrame f:   fe.feed(f);        // frames of other nodes are ignored
//   fe.set_attitude(t_us, roll, pitch, yaw);                 // from the vehicle state
//   if (fe.take_new_sample()) publish(to_lcm(fe.sample(t_now_us), ...));
//
// Time: every time here is the receiver's clock (TimedFrame::t_us). The node's own clock
// (SampleTime fields) is unwrapped and mapped onto the receiver clock by a minimum-latency
// offset: t = node_time + min over frames of (rx - (node_time + node_tx_delay_us)). Sample times
// keep the node's spacing and its filter group-delay correction; the residual error is the
// smallest bus + driver latency seen (~100-300 us on a 1 Mbit/s bus).
// Not thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "netrec/can/frame.h"
#include "netrec/tension/calibration.h"
#include "netrec/tension/gimbal.h"

namespace netrec::tension {

// Same bit values as netrec::wire_tension_t::STATUS_* (checked by a test).
enum Status : int32_t {
  kStatusOverload = 1,
  kStatusAdcSaturated = 2,
  kStatusEncoder1Error = 4,
  kStatusEncoder2Error = 8,
  kStatusSequenceGap = 16,
  kStatusStale = 32,
  kStatusNotCalibrated = 64,
  kStatusNoAttitude = 128,
};

struct FrontendConfig {
  uint8_t node_id = 1;
  LoadCellCalibration calibration;  // coefficients empty = not calibrated (status bit)
  GimbalConfig gimbal;
  int64_t tension_stale_us = 20000;   // 20 frames at 1 kHz
  int64_t angles_stale_us = 40000;    // 10 frames at 250 Hz
  int64_t attitude_stale_us = 200000;
  // Node sample instant -> its CAN transmission: the firmware stamps the filter window centre
  // and sends when the window is complete, Decimator::kGroupDelay inputs later (3 x 500 us at
  // 2000 SPS). The clock-offset estimate removes it so sample times are not arrival times.
  int64_t node_tx_delay_us = 1500;
  // Assumed clock drift between node and receiver when tracking the time offset.
  double clock_drift_ppm = 200.0;
};

struct WireTension {
  int64_t t_us = 0;      // sample time of the tension on the receiver clock
  int64_t seq = 0;       // tension samples decoded so far (unwrapped node sequence)
  double tension_n = 0.0;
  double mv_per_v = 0.0;
  double gimbal_phi_rad = 0.0, gimbal_theta_rad = 0.0;
  Eigen::Vector3d force_body_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_ned_n = Eigen::Vector3d::Zero();
  int32_t status = 0;  // Status bits
  bool valid = false;
};

struct FrontendCounters {
  uint64_t tension_frames = 0, angle_frames = 0, heartbeat_frames = 0, ack_frames = 0;
  uint64_t tension_lost = 0, angle_lost = 0, heartbeat_lost = 0;  // from sequence gaps
  uint64_t malformed = 0;                                          // wrong DLC / extended id
};

struct NodeHealth {
  bool seen = false;
  int64_t t_us = 0;
  uint8_t state = 0, adc_errors = 0, encoder_errors = 0, can_tx_drops = 0;
  uint16_t uptime_s = 0;
  double excitation_v = 0.0;
};

struct TareAck {
  int64_t t_us = 0;
  uint8_t command = 0, token = 0, result = 0;
  int32_t tare_code = 0;
};

class TensionFrontend {
 public:
  explicit TensionFrontend(FrontendConfig config);

  // Returns true when the frame is one of this node's and was used.
  bool feed(const can::TimedFrame& f);
  void set_attitude(int64_t t_us, double roll_rad, double pitch_rad, double yaw_rad);
  // True once per new TensionSample frame (then call sample()).
  bool take_new_sample();
  // The current estimate, with staleness judged at t_now_us.
  WireTension sample(int64_t t_now_us) const;

  const FrontendCounters& counters() const { return counters_; }
  const NodeHealth& health() const { return health_; }
  std::optional<TareAck> last_ack() const { return ack_; }
  // Builds the NodeCommand frame for a tare of n samples (0 = node default).
  static can::Frame make_tare_command(uint8_t node_id, uint8_t token, uint16_t samples = 0);
  LoadCellChannel& channel() { return channel_; }

 private:
  int64_t to_receiver_time(uint64_t node_t_us, int64_t rx_t_us);
  FrontendConfig cfg_;
  LoadCellChannel channel_;
  FrontendCounters counters_;
  NodeHealth health_;
  std::optional<TareAck> ack_;
  // tension
  bool have_tension_ = false, new_sample_ = false;
  int64_t tension_rx_us_ = 0, tension_t_us_ = 0, tension_seq_unwrapped_ = 0;
  uint8_t last_tension_seq_ = 0;
  ForceReading force_{};
  bool tension_gap_flag_ = false;
  // node clock
  bool have_node_time_ = false;
  uint64_t node_time_us_ = 0;
  bool have_offset_ = false;
  int64_t offset_us_ = 0, offset_rx_us_ = 0;
  // angles
  bool have_angles_ = false;
  int64_t angles_rx_us_ = 0;
  uint8_t last_angle_seq_ = 0;
  GimbalAngles angles_{};
  bool enc1_ok_ = false, enc2_ok_ = false;
  // heartbeat
  uint8_t last_hb_seq_ = 0;
  // attitude
  bool have_attitude_ = false;
  int64_t attitude_t_us_ = 0;
  Eigen::Matrix3d r_nb_ = Eigen::Matrix3d::Identity();
};

}  // namespace netrec::tension
