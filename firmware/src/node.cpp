#include "netrec/fw/node.h"

#include "netrec_sensor_node_dbc.h"

// The firmware rules are enforced by the build, not by convention.
#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "firmware sources must be compiled with -fno-exceptions -fno-rtti"
#endif
#if __cplusplus != 201703L
#error "firmware sources are C++17"
#endif

namespace netrec::fw {
namespace {

uint8_t sat8(uint32_t v) { return v > 255 ? 255 : static_cast<uint8_t>(v); }

int32_t clamp24(int64_t v) {
  if (v > ads1220::kCodeMax) return ads1220::kCodeMax;
  if (v < ads1220::kCodeMin) return ads1220::kCodeMin;
  return static_cast<int32_t>(v);
}

template <typename Msg>
CanFrame make(const Msg& m, uint8_t node_id) {
  CanFrame f;
  f.id = Msg::kBaseId | (node_id & dbc::kNodeIdMask);
  f.dlc = Msg::kDlc;
  dbc::pack(m, f.data);
  return f;
}

}  // namespace

SensorNode::SensorNode(const NodeConfig& config)
    : config_(config),
      enc_{Mts360(SpiDevice::kEncoder1), Mts360(SpiDevice::kEncoder2)},
      filter_(config.decimation) {}

HalStatus SensorNode::init(Hal& hal, uint64_t now_us) {
  boot_us_ = now_us;
  last_adc_us_ = now_us;
  enc_next_us_ = now_us + config_.encoder_period_us;
  next_heartbeat_us_ = now_us;
  hal.gpio_write(Pin::kExcitationEnable, true);
  const HalStatus st = adc_.init(hal, config_.adc_gain, config_.adc_rate_sps);
  adc_ok_ = st == HalStatus::kOk;
  if (!adc_ok_) ++counters_.adc_errors;
  next_adc_retry_us_ = now_us + config_.adc_retry_period_us;
  state_ = adc_ok_ ? NodeState::kBoot : NodeState::kFault;
  return st;
}

uint64_t SensorNode::next_deadline_us() const {
  uint64_t t = next_heartbeat_us_;
  const uint64_t enc = enc_phase_ == 0   ? enc_next_us_
                       : enc_phase_ == 1 ? enc1_read_us_
                                         : enc1_read_us_ + config_.encoder_wait_us;
  if (enc < t) t = enc;
  if (!adc_ok_ && next_adc_retry_us_ < t) t = next_adc_retry_us_;
  if (adc_ok_ && !adc_timed_out_) {
    const uint64_t to = last_adc_us_ + config_.adc_timeout_us + 1;
    if (to < t) t = to;
  }
  return t;
}

void SensorNode::step(Hal& hal, uint64_t now_us) {
  CanFrame rx;
  while (hal.can_receive(rx)) handle_command(hal, rx);

  if (!adc_ok_ && now_us >= next_adc_retry_us_) {
    next_adc_retry_us_ = now_us + config_.adc_retry_period_us;
    adc_ok_ = adc_.init(hal, config_.adc_gain, config_.adc_rate_sps) == HalStatus::kOk;
    if (adc_ok_) {
      last_adc_us_ = now_us;
      filter_.reset();
    } else {
      ++counters_.adc_errors;
    }
  }
  if (adc_ok_ && !hal.gpio_read(Pin::kAdcDrdy)) {  // DRDY is active low
    int32_t code = 0;
    bool saturated = false;
    if (adc_.read(hal, code, saturated) == HalStatus::kOk) {
      last_adc_us_ = now_us;
      adc_timed_out_ = false;
      on_adc_sample(hal, code, saturated, now_us);
    } else {
      ++counters_.adc_errors;
    }
  } else if (adc_ok_ && !adc_timed_out_ && now_us - last_adc_us_ > config_.adc_timeout_us) {
    adc_timed_out_ = true;
    timeout_flag_pending_ = true;
    ++counters_.adc_errors;
    filter_.reset();  // stale history must not be mixed with fresh samples
  }

  run_encoders(hal, now_us);

  if (now_us >= next_heartbeat_us_) {
    send_heartbeat(hal, now_us);
    next_heartbeat_us_ += config_.heartbeat_period_us;
    if (next_heartbeat_us_ <= now_us) next_heartbeat_us_ = now_us + config_.heartbeat_period_us;
  }
  update_state();
}

void SensorNode::on_adc_sample(Hal& hal, int32_t code, bool saturated, uint64_t t_us) {
  ++counters_.adc_samples;
  int32_t filtered = 0;
  if (!filter_.push(code, saturated, filtered)) return;
  const bool overload = filtered > config_.overload_code || filtered < -config_.overload_code;

  if (tare_remaining_ > 0) {
    tare_sum_ += filtered;
    tare_bad_ = tare_bad_ || overload || filter_.window_saturated() || filter_.settling();
    if (--tare_remaining_ == 0) {
      if (tare_bad_) {
        send_ack(hal, dbc::NodeCommand::kCommandTare, tare_token_, dbc::NodeCommandAck::kResultFailed);
      } else {
        const int64_t n = tare_total_;
        const int64_t mean = tare_sum_ >= 0 ? (tare_sum_ + n / 2) / n : -((-tare_sum_ + n / 2) / n);
        tare_code_ = clamp24(mean);
        tared_ = true;
        send_ack(hal, dbc::NodeCommand::kCommandTare, tare_token_, dbc::NodeCommandAck::kResultOk);
      }
    }
  }

  dbc::TensionSample m;
  m.bridge_code = clamp24(static_cast<int64_t>(filtered) - (tared_ ? tare_code_ : 0));
  m.seq = tension_seq_++;
  m.overload = overload;
  m.adc_saturated = filter_.window_saturated();
  m.adc_timeout = timeout_flag_pending_;
  timeout_flag_pending_ = false;
  m.tared = tared_;
  m.filter_settling = filter_.settling();
  // Stamp the window centre: the linear-phase filter delays its output by kGroupDelay inputs.
  const uint64_t period_us = 1000000u / config_.adc_rate_sps;
  const uint64_t delay_us = static_cast<uint64_t>(Decimator::kGroupDelay) * period_us;
  // Modulo 2^24 (receivers unwrap it), so the first samples after boot wrap below zero
  // instead of being clamped (a clamped stamp would corrupt a receiver's clock-offset estimate).
  m.sample_time = static_cast<uint32_t>((t_us - delay_us) & 0xFFFFFFu);
  send(hal, make(m, config_.node_id));
  ++counters_.tension_frames;
}

void SensorNode::run_encoders(Hal& hal, uint64_t now_us) {
  switch (enc_phase_) {
    case 0:
      if (now_us < enc_next_us_) return;
      enc_period_start_us_ = enc_next_us_;
      enc_next_us_ += config_.encoder_period_us;
      if (enc_next_us_ <= now_us) enc_next_us_ = now_us + config_.encoder_period_us;  // fell behind
      if (enc_[0].start(hal) != HalStatus::kOk) enc_reading_[0] = Mts360Reading{};
      enc_phase_ = 1;
      enc1_read_us_ = now_us + config_.encoder_wait_us;  // earliest read time
      return;
    case 1:
      if (now_us < enc1_read_us_) return;
      enc_reading_[0] = enc_[0].read(hal);
      enc1_read_us_ = now_us;
      enc_[1].start(hal);
      enc_phase_ = 2;
      return;
    default:
      if (now_us < enc1_read_us_ + config_.encoder_wait_us) return;
      enc_reading_[1] = enc_[1].read(hal);
      enc_phase_ = 0;
      send_angles(hal);
      return;
  }
}

void SensorNode::send_angles(Hal& hal) {
  const Mts360Reading& a = enc_reading_[0];
  const Mts360Reading& b = enc_reading_[1];
  if (!a.valid) ++counters_.encoder_errors;
  if (!b.valid) ++counters_.encoder_errors;
  dbc::GimbalAngles m;
  m.angle1 = a.valid ? a.angle_raw : 0;
  m.enc1_valid = a.valid;
  m.enc1_complement_error = a.complement_error;
  m.enc1_error_frame = a.error_frame;
  m.enc1_field_too_strong = a.field_too_strong;
  m.enc1_field_too_weak = a.field_too_weak;
  m.enc1_no_response = a.no_response;
  m.angle2 = b.valid ? b.angle_raw : 0;
  m.enc2_valid = b.valid;
  m.enc2_complement_error = b.complement_error;
  m.enc2_error_frame = b.error_frame;
  m.enc2_field_too_strong = b.field_too_strong;
  m.enc2_field_too_weak = b.field_too_weak;
  m.enc2_no_response = b.no_response;
  m.seq = angle_seq_++;
  m.sample_time = static_cast<uint16_t>(enc1_read_us_ & 0xFFFFu);
  send(hal, make(m, config_.node_id));
  ++counters_.angle_frames;
}

void SensorNode::send_heartbeat(Hal& hal, uint64_t now_us) {
  dbc::NodeHeartbeat m;
  m.state = static_cast<uint8_t>(state_);
  m.node_id = config_.node_id & 0xF;
  m.seq = heartbeat_seq_++;
  const uint64_t up_s = (now_us - boot_us_) / 1000000u;
  m.uptime = static_cast<uint16_t>(up_s > 65535 ? 65535 : up_s);
  m.adc_error_count = sat8(counters_.adc_errors);
  m.encoder_error_count = sat8(counters_.encoder_errors);
  m.can_tx_drop_count = sat8(counters_.can_tx_drops);
  uint32_t mv = 0;
  if (hal.adc_read_mv(AdcChannel::kExcitationMonitor, mv) == HalStatus::kOk) {
    const uint32_t excitation_mv = mv * 2;                    // 1:2 divider on the board
    m.excitation = sat8((excitation_mv + 12) / 25);           // 0.025 V per count
  }
  send(hal, make(m, config_.node_id));
  ++counters_.heartbeat_frames;
}

void SensorNode::handle_command(Hal& hal, const CanFrame& f) {
  if (f.extended || f.id != (dbc::NodeCommand::kBaseId | (config_.node_id & dbc::kNodeIdMask))) return;
  dbc::NodeCommand c;
  if (!dbc::unpack(f.data, f.dlc, c)) return;  // short frame: not a command of ours
  ++counters_.commands;
  switch (c.command) {
    case dbc::NodeCommand::kCommandTare:
      if (tare_remaining_ > 0) {
        send_ack(hal, c.command, c.token, dbc::NodeCommandAck::kResultBusy);
        return;
      }
      tare_total_ = c.tare_samples ? c.tare_samples : config_.tare_samples_default;
      tare_remaining_ = tare_total_;
      tare_sum_ = 0;
      tare_bad_ = false;
      tare_token_ = c.token;
      return;  // acknowledged when the average is complete
    case dbc::NodeCommand::kCommandClearTare:
      tared_ = false;
      tare_code_ = 0;
      send_ack(hal, c.command, c.token, dbc::NodeCommandAck::kResultOk);
      return;
    case dbc::NodeCommand::kCommandResetCounters:
      counters_.adc_errors = counters_.encoder_errors = counters_.can_tx_drops = 0;
      send_ack(hal, c.command, c.token, dbc::NodeCommandAck::kResultOk);
      return;
    default:
      send_ack(hal, c.command, c.token, dbc::NodeCommandAck::kResultUnknownCommand);
  }
}

void SensorNode::send_ack(Hal& hal, uint8_t command, uint8_t token, uint8_t result) {
  dbc::NodeCommandAck a;
  a.command = command;
  a.token = token;
  a.result = result;
  a.tare_code = tared_ ? tare_code_ : 0;
  send(hal, make(a, config_.node_id));
}

void SensorNode::send(Hal& hal, const CanFrame& f) {
  if (hal.can_send(f) != HalStatus::kOk) ++counters_.can_tx_drops;
}

void SensorNode::update_state() {
  if (!adc_ok_) {
    state_ = NodeState::kFault;
    return;
  }
  if (counters_.tension_frames == 0 && !adc_timed_out_) return;  // still booting
  const bool enc_ok = counters_.angle_frames == 0 || (enc_reading_[0].valid && enc_reading_[1].valid);
  state_ = (!adc_timed_out_ && enc_ok) ? NodeState::kRunning : NodeState::kDegraded;
}

}  // namespace netrec::fw
