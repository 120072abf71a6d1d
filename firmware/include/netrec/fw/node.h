// The sensor node application: sampling scheduler, anti-alias filter + decimation, timestamps,
// sequence counters, overload/saturation detection, encoder error flags, heartbeat, tare on
// command with acknowledgement. Same source on the MCU and in the host build (HostNode).
//
// Usage (MCU main loop or host event loop):
//   SensorNode node(config);
//   node.init(hal, now);
//   for (;;) node.step(hal, hal.monotonic_us());
// step() is non-blocking: it polls DRDY, reads a ready conversion, advances the encoder state
// machine (start sequence, >= encoder_wait_us wait, read), sends due frames and handles
// received commands. next_deadline_us() tells an event-driven host loop when timed work is due
// (conversions are signalled through DRDY, which the host's fake ADC schedules itself).
//
// Frames (ids = DBC base id | node_id): TensionSample at adc_rate/decimation, GimbalAngles
// every encoder_period_us, NodeHeartbeat every heartbeat_period_us, NodeCommandAck per command.
// No heap, no exceptions; the object is plain data (place it statically on the MCU).
#pragma once

#include <cstdint>

#include "netrec/fw/ads1220.h"
#include "netrec/fw/decimator.h"
#include "netrec/fw/hal.h"
#include "netrec/fw/mts360.h"
#include "netrec/fw/node_config.h"

namespace netrec::fw {

enum class NodeState : uint8_t { kBoot = 0, kRunning = 1, kDegraded = 2, kFault = 3 };

struct NodeCounters {
  uint32_t adc_samples = 0;
  uint32_t adc_errors = 0;        // timeouts + SPI failures
  uint32_t encoder_errors = 0;    // any non-valid read of either encoder
  uint32_t can_tx_drops = 0;      // can_send() returned busy/error
  uint32_t tension_frames = 0;
  uint32_t angle_frames = 0;
  uint32_t heartbeat_frames = 0;
  uint32_t commands = 0;
};

class SensorNode {
 public:
  explicit SensorNode(const NodeConfig& config);

  // Configures the ADC (reset, registers, start continuous conversion). kError when the ADC
  // does not read back its configuration; the node then reports Fault in its heartbeat (which
  // is still sent) and retries every adc_retry_period_us.
  HalStatus init(Hal& hal, uint64_t now_us);
  void step(Hal& hal, uint64_t now_us);
  uint64_t next_deadline_us() const;

  NodeState state() const { return state_; }
  const NodeCounters& counters() const { return counters_; }
  int32_t tare_code() const { return tare_code_; }
  bool tared() const { return tared_; }
  const NodeConfig& config() const { return config_; }

 private:
  void on_adc_sample(Hal& hal, int32_t code, bool saturated, uint64_t t_us);
  void run_encoders(Hal& hal, uint64_t now_us);
  void send_angles(Hal& hal);
  void send_heartbeat(Hal& hal, uint64_t now_us);
  void handle_command(Hal& hal, const CanFrame& f);
  void send_ack(Hal& hal, uint8_t command, uint8_t token, uint8_t result);
  void send(Hal& hal, const CanFrame& f);
  void update_state();

  NodeConfig config_;
  Ads1220 adc_;
  Mts360 enc_[2];
  Decimator filter_;
  NodeState state_ = NodeState::kBoot;
  NodeCounters counters_{};
  bool adc_ok_ = false;
  uint64_t boot_us_ = 0;
  uint64_t last_adc_us_ = 0;
  bool adc_timed_out_ = false;
  bool timeout_flag_pending_ = false;
  uint8_t tension_seq_ = 0, angle_seq_ = 0, heartbeat_seq_ = 0;
  // Encoder scheduler: idle -> start enc1 -> wait -> read enc1 -> start enc2 -> wait -> read enc2.
  uint8_t enc_phase_ = 0;
  uint64_t enc_next_us_ = 0;
  uint64_t enc_period_start_us_ = 0;
  uint64_t enc1_read_us_ = 0;
  Mts360Reading enc_reading_[2]{};
  uint64_t next_heartbeat_us_ = 0;
  uint64_t next_adc_retry_us_ = 0;
  // Tare: averaging in progress over tare_remaining_ more filtered samples.
  int32_t tare_code_ = 0;
  bool tared_ = false;
  uint16_t tare_remaining_ = 0;
  uint16_t tare_total_ = 0;
  int64_t tare_sum_ = 0;
  bool tare_bad_ = false;
  uint8_t tare_token_ = 0;
};

}  // namespace netrec::fw
