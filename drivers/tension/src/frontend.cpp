#include "netrec/tension/frontend.h"

#include <cmath>

#include "netrec_sensor_node_dbc.h"

namespace netrec::tension {
namespace dbc = netrec::fw::dbc;

namespace {
constexpr double kAngleLsbDeg = 360.0 / 16384.0;

// Lost frames between two 8-bit sequence numbers (0 when consecutive).
uint64_t lost_between(uint8_t prev, uint8_t now) { return static_cast<uint8_t>(now - prev - 1); }
}  // namespace

TensionFrontend::TensionFrontend(FrontendConfig config) : cfg_(std::move(config)), channel_(cfg_.calibration) {}

int64_t TensionFrontend::to_receiver_time(uint64_t node_t_us, int64_t rx_t_us) {
  // Offset = min over frames of (rx - node): the frame with the least latency. Let it grow by
  // the allowed drift so a slowly drifting node clock is followed, never run away from.
  const int64_t cand = rx_t_us - (static_cast<int64_t>(node_t_us) + cfg_.node_tx_delay_us);
  if (!have_offset_) {
    offset_us_ = cand;
    offset_rx_us_ = rx_t_us;
    have_offset_ = true;
  } else {
    const double leak = static_cast<double>(rx_t_us - offset_rx_us_) * cfg_.clock_drift_ppm * 1e-6;
    const int64_t leaked = offset_us_ + static_cast<int64_t>(leak > 0 ? leak : 0);
    if (leak >= 1.0 || cand < offset_us_) offset_rx_us_ = rx_t_us;
    offset_us_ = std::min(leaked, cand);
  }
  return static_cast<int64_t>(node_t_us) + offset_us_;
}

bool TensionFrontend::feed(const can::TimedFrame& tf) {
  const can::Frame& f = tf.frame;
  if (f.extended || f.remote || f.error || f.fd) return false;
  if ((f.id & dbc::kNodeIdMask) != (cfg_.node_id & dbc::kNodeIdMask)) return false;
  const uint32_t base = f.id & ~dbc::kNodeIdMask;
  switch (base) {
    case dbc::TensionSample::kBaseId: {
      dbc::TensionSample m;
      if (!dbc::unpack(f.data.data(), f.len, m)) {
        ++counters_.malformed;
        return false;
      }
      ++counters_.tension_frames;
      tension_gap_flag_ = false;  // SEQUENCE_GAP marks the first sample after a loss only
      if (have_tension_) {
        const uint64_t lost = lost_between(last_tension_seq_, m.seq);
        if (lost) {
          counters_.tension_lost += lost;
          tension_gap_flag_ = true;
        }
        tension_seq_unwrapped_ += static_cast<int64_t>(lost) + 1;
      }
      last_tension_seq_ = m.seq;
      // Unwrap the 24-bit node clock.
      if (!have_node_time_) {
        node_time_us_ = m.sample_time;
        have_node_time_ = true;
      } else {
        node_time_us_ += static_cast<uint32_t>(m.sample_time - node_time_us_) & 0xFFFFFFu;
      }
      tension_t_us_ = to_receiver_time(node_time_us_, tf.t_us);
      tension_rx_us_ = tf.t_us;
      std::optional<int32_t> tare_code;
      if (ack_ && ack_->command == dbc::NodeCommand::kCommandTare && ack_->result == 0) tare_code = ack_->tare_code;
      force_ = channel_.convert(m.bridge_code, m.tared, tare_code, m.overload, m.adc_saturated);
      have_tension_ = true;
      new_sample_ = true;
      return true;
    }
    case dbc::GimbalAngles::kBaseId: {
      dbc::GimbalAngles m;
      if (!dbc::unpack(f.data.data(), f.len, m)) {
        ++counters_.malformed;
        return false;
      }
      ++counters_.angle_frames;
      if (have_angles_) counters_.angle_lost += lost_between(last_angle_seq_, m.seq);
      last_angle_seq_ = m.seq;
      enc1_ok_ = m.enc1_valid;
      enc2_ok_ = m.enc2_valid;
      angles_ = gimbal_angles(cfg_.gimbal, m.angle1 * kAngleLsbDeg, m.angle2 * kAngleLsbDeg, m.enc1_valid, m.enc2_valid);
      angles_rx_us_ = tf.t_us;
      have_angles_ = true;
      return true;
    }
    case dbc::NodeHeartbeat::kBaseId: {
      dbc::NodeHeartbeat m;
      if (!dbc::unpack(f.data.data(), f.len, m)) {
        ++counters_.malformed;
        return false;
      }
      if (health_.seen) counters_.heartbeat_lost += lost_between(last_hb_seq_, m.seq);
      last_hb_seq_ = m.seq;
      ++counters_.heartbeat_frames;
      health_.seen = true;
      health_.t_us = tf.t_us;
      health_.state = m.state;
      health_.adc_errors = m.adc_error_count;
      health_.encoder_errors = m.encoder_error_count;
      health_.can_tx_drops = m.can_tx_drop_count;
      health_.uptime_s = m.uptime;
      health_.excitation_v = m.excitation * 0.025;
      return true;
    }
    case dbc::NodeCommandAck::kBaseId: {
      dbc::NodeCommandAck m;
      if (!dbc::unpack(f.data.data(), f.len, m)) {
        ++counters_.malformed;
        return false;
      }
      ++counters_.ack_frames;
      ack_ = TareAck{tf.t_us, m.command, m.token, m.result, m.tare_code};
      return true;
    }
    default:
      return false;
  }
}

void TensionFrontend::set_attitude(int64_t t_us, double roll, double pitch, double yaw) {
  r_nb_ = body_to_ned(roll, pitch, yaw);
  attitude_t_us_ = t_us;
  have_attitude_ = std::isfinite(roll) && std::isfinite(pitch) && std::isfinite(yaw);
}

bool TensionFrontend::take_new_sample() {
  const bool n = new_sample_;
  new_sample_ = false;
  return n;
}

WireTension TensionFrontend::sample(int64_t t_now_us) const {
  WireTension w;
  w.t_us = tension_t_us_;
  w.seq = tension_seq_unwrapped_;
  int32_t st = 0;
  if (!cfg_.calibration.valid()) st |= kStatusNotCalibrated;
  if (force_.overload) st |= kStatusOverload;
  if (force_.saturated) st |= kStatusAdcSaturated;
  if (!have_angles_ || !enc1_ok_) st |= kStatusEncoder1Error;
  if (!have_angles_ || !enc2_ok_) st |= kStatusEncoder2Error;
  if (tension_gap_flag_) st |= kStatusSequenceGap;
  if (!have_tension_ || t_now_us - tension_rx_us_ > cfg_.tension_stale_us ||
      (have_angles_ && t_now_us - angles_rx_us_ > cfg_.angles_stale_us))
    st |= kStatusStale;
  const bool attitude_ok = have_attitude_ && t_now_us - attitude_t_us_ <= cfg_.attitude_stale_us;
  if (!attitude_ok) st |= kStatusNoAttitude;

  w.mv_per_v = force_.mv_per_v;
  // A wire pulls, never pushes: a negative reading (noise around zero) is reported as 0 N.
  w.tension_n = std::max(0.0, force_.force_n);
  w.gimbal_phi_rad = angles_.phi_rad;
  w.gimbal_theta_rad = angles_.theta_rad;
  if (angles_.valid) {
    w.force_body_n = w.tension_n * wire_unit_body(cfg_.gimbal, angles_);
    w.force_ned_n = r_nb_ * w.force_body_n;
  }
  if (!angles_.valid && have_angles_ && enc1_ok_ && enc2_ok_) st |= kStatusEncoder1Error | kStatusEncoder2Error;  // out of range
  w.status = st;
  // Sequence gaps are informational: the sample itself is good.
  w.valid = have_tension_ && angles_.valid && (st & ~kStatusSequenceGap) == 0;
  if (!w.valid) {
    if (!angles_.valid) w.force_body_n.setZero();
    if (!angles_.valid || !attitude_ok) w.force_ned_n.setZero();
  }
  return w;
}

can::Frame TensionFrontend::make_tare_command(uint8_t node_id, uint8_t token, uint16_t samples) {
  dbc::NodeCommand c;
  c.command = dbc::NodeCommand::kCommandTare;
  c.token = token;
  c.tare_samples = samples;
  can::Frame f;
  f.id = dbc::NodeCommand::kBaseId | (node_id & dbc::kNodeIdMask);
  f.len = dbc::NodeCommand::kDlc;
  dbc::pack(c, f.data.data());
  return f;
}

}  // namespace netrec::tension
