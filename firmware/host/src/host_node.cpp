#include "netrec/fw/host_node.h"

#include <cmath>

#include "netrec/fw/ads1220.h"
#include "netrec/fw/mts360.h"

namespace netrec::fw {

// Fake devices behind the HAL. They model what the firmware can observe on the pins:
// the ADS1220's register file, continuous conversions on a fixed grid and DRDY; the
// MTS-360's start/answer sequence (answers too early = no answer).
class HostHal final : public Hal {
 public:
  explicit HostHal(uint64_t t0) : now_(t0) {}

  uint64_t monotonic_us() override { return now_; }

  HalStatus spi_transfer(SpiDevice dev, const uint8_t* tx, uint8_t* rx, size_t n) override {
    if (n == 0 || n > 16) return HalStatus::kError;
    if (dev == SpiDevice::kAdc) return adc_transfer(tx, rx, n);
    return enc_transfer(dev == SpiDevice::kEncoder1 ? 0 : 1, tx, rx, n);
  }

  bool gpio_read(Pin pin) override {
    if (pin == Pin::kAdcDrdy) return !(adc_started_ && !adc_stalled_ && latest_conversion() > last_read_);
    return pins_[static_cast<int>(pin)];
  }
  void gpio_write(Pin pin, bool level) override { pins_[static_cast<int>(pin)] = level; }

  HalStatus adc_read_mv(AdcChannel, uint32_t& mv) override {
    mv = excitation_mv_ / 2;  // through the board's 1:2 divider
    return HalStatus::kOk;
  }

  HalStatus can_send(const CanFrame& f) override {
    if (tx_limit_ > 0 && tx_.size() >= tx_limit_) return HalStatus::kBusy;
    tx_.push_back({f, now_});
    return HalStatus::kOk;
  }
  bool can_receive(CanFrame& f) override {
    if (rx_.empty() || rx_.front().t_us > now_) return false;
    f = rx_.front().frame;
    rx_.pop_front();
    return true;
  }

  // --- host side ---
  // Time of the next conversion edge after `now_` (UINT64_MAX when not converting).
  uint64_t next_conversion_us() const {
    if (!adc_started_ || adc_stalled_) return UINT64_MAX;
    const uint64_t k = latest_conversion() + 1;
    return conversion_time(k);
  }
  uint64_t next_rx_us() const { return rx_.empty() ? UINT64_MAX : rx_.front().t_us; }

  uint64_t now_ = 0;
  int32_t bridge_code_ = 0;
  bool adc_stalled_ = false;
  bool adc_absent_ = false;
  uint32_t excitation_mv_ = 5000;
  size_t tx_limit_ = 0;
  uint64_t conversions_read_ = 0;
  struct Enc {
    std::array<uint8_t, 4> response{0xFF, 0xFF, 0xFF, 0xFF};
    bool disconnected = false;
    bool started = false;
    uint64_t start_us = 0;
    std::array<uint8_t, 4> latched{0xFF, 0xFF, 0xFF, 0xFF};
  } enc_[2];
  std::vector<TimedCanFrame> tx_;
  std::deque<TimedCanFrame> rx_;

 private:
  static constexpr uint64_t kEncoderAnswerUs = 140;  // MLX90316: answer ready ~140 us after start

  uint64_t rate_sps() const {
    static const uint32_t normal[7] = {20, 45, 90, 175, 330, 600, 1000};
    const uint32_t dr = regs_[1] >> 5 & 7, mode = regs_[1] >> 3 & 3;
    const uint32_t base = dr < 7 ? normal[dr] : 1000;
    return mode == 2 ? base * 2 : base;
  }
  uint64_t conversion_time(uint64_t k) const { return adc_t0_ + (k * 1000000u + rate_sps() - 1) / rate_sps(); }
  // Index of the latest finished conversion (0 = none yet); conversion k ends at conversion_time(k).
  uint64_t latest_conversion() const {
    if (!adc_started_ || now_ < adc_t0_) return 0;
    return (now_ - adc_t0_) * rate_sps() / 1000000u;
  }

  HalStatus adc_transfer(const uint8_t* tx, uint8_t* rx, size_t n) {
    for (size_t i = 0; i < n; ++i) rx[i] = 0xFF;
    if (adc_absent_) {
      adc_started_ = false;  // nothing converts, nothing answers
      return HalStatus::kOk;
    }
    switch (tx[0]) {
      case ads1220::kCmdReset:
        adc_started_ = false;
        for (auto& r : regs_) r = 0;
        return HalStatus::kOk;
      case ads1220::kCmdWreg0x4:
        if (n != 5) return HalStatus::kError;
        for (int i = 0; i < 4; ++i) regs_[i] = tx[1 + i];
        return HalStatus::kOk;
      case ads1220::kCmdRreg0x4:
        if (n != 5) return HalStatus::kError;
        for (int i = 0; i < 4; ++i) rx[1 + i] = regs_[i];
        return HalStatus::kOk;
      case ads1220::kCmdStartSync:
        adc_started_ = true;
        adc_t0_ = now_;
        last_read_ = 0;
        return HalStatus::kOk;
      default:
        break;
    }
    if (n == 3 && adc_started_) {  // data read in continuous mode: the latest conversion
      const uint32_t raw = static_cast<uint32_t>(bridge_code_) & 0xFFFFFFu;
      rx[0] = static_cast<uint8_t>(raw >> 16);
      rx[1] = static_cast<uint8_t>(raw >> 8);
      rx[2] = static_cast<uint8_t>(raw);
      last_read_ = latest_conversion();
      ++conversions_read_;
      return HalStatus::kOk;
    }
    return HalStatus::kError;
  }

  HalStatus enc_transfer(int i, const uint8_t* tx, uint8_t* rx, size_t n) {
    Enc& e = enc_[i];
    for (size_t k = 0; k < n; ++k) rx[k] = 0xFF;
    if (e.disconnected) return HalStatus::kOk;  // MISO pulled up: all ones
    if (n == 2 && tx[0] == mts360::kStart0 && tx[1] == mts360::kStart1) {
      e.started = true;
      e.start_us = now_;
      e.latched = e.response;  // the encoder samples the field at the start sequence
      return HalStatus::kOk;
    }
    if (n == 4 && e.started && now_ >= e.start_us + kEncoderAnswerUs) {
      for (size_t k = 0; k < 4; ++k) rx[k] = e.latched[k];
      e.started = false;
    }
    return HalStatus::kOk;
  }

  bool pins_[3] = {true, false, false};
  uint8_t regs_[4] = {0, 0, 0, 0};
  bool adc_started_ = false;
  uint64_t adc_t0_ = 0;
  uint64_t last_read_ = 0;
};

HostNode::HostNode(const NodeConfig& config, uint64_t start_us, bool adc_absent_at_boot)
    : config_(config), hal_(std::make_unique<HostHal>(start_us)), node_(config) {
  hal_->adc_absent_ = adc_absent_at_boot;
  node_.init(*hal_, start_us);
  node_.step(*hal_, start_us);
}

HostNode::~HostNode() = default;

void HostNode::set_bridge_code(int32_t code) {
  if (code > ads1220::kCodeMax) code = ads1220::kCodeMax;
  if (code < ads1220::kCodeMin) code = ads1220::kCodeMin;
  hal_->bridge_code_ = code;
}

void HostNode::set_bridge_mv_per_v(double mv_per_v) {
  const double code = std::round(mv_per_v / 1000.0 * config_.adc_gain * 8388608.0);
  if (!(code < ads1220::kCodeMax)) set_bridge_code(ads1220::kCodeMax);  // also NaN -> rail
  else if (code < ads1220::kCodeMin) set_bridge_code(ads1220::kCodeMin);
  else set_bridge_code(static_cast<int32_t>(code));
}

void HostNode::set_encoder_word(int encoder, uint16_t word) {
  const uint16_t comp = static_cast<uint16_t>(~word);
  set_encoder_response(encoder, {static_cast<uint8_t>(word >> 8), static_cast<uint8_t>(word),
                                 static_cast<uint8_t>(comp >> 8), static_cast<uint8_t>(comp)});
}

void HostNode::set_encoder_angle_deg(int encoder, double angle_deg) {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0) a += 360.0;
  uint32_t steps = static_cast<uint32_t>(std::lround(a / 360.0 * mts360::kSteps)) % mts360::kSteps;
  set_encoder_word(encoder, static_cast<uint16_t>(steps << 2 | mts360::kMarkerValid));
}

void HostNode::set_encoder_response(int encoder, const std::array<uint8_t, 4>& rx) {
  if (encoder < 0 || encoder > 1) return;
  hal_->enc_[encoder].response = rx;
}

void HostNode::set_encoder_disconnected(int encoder, bool disconnected) {
  if (encoder < 0 || encoder > 1) return;
  hal_->enc_[encoder].disconnected = disconnected;
}

void HostNode::set_adc_stalled(bool stalled) { hal_->adc_stalled_ = stalled; }
void HostNode::set_adc_absent(bool absent) { hal_->adc_absent_ = absent; }
void HostNode::set_excitation_mv(uint32_t mv) { hal_->excitation_mv_ = mv; }
void HostNode::set_can_tx_limit(size_t frames) { hal_->tx_limit_ = frames; }

void HostNode::receive_can(const CanFrame& f, uint64_t t_us) {
  if (t_us < hal_->now_) t_us = hal_->now_;
  // Keep the queue ordered by delivery time (stable for equal times).
  auto it = hal_->rx_.end();
  while (it != hal_->rx_.begin() && (it - 1)->t_us > t_us) --it;
  hal_->rx_.insert(it, TimedCanFrame{f, t_us});
}

std::vector<TimedCanFrame> HostNode::take_frames() {
  std::vector<TimedCanFrame> out;
  out.swap(hal_->tx_);
  return out;
}

void HostNode::advance_to(uint64_t t_us) {
  HostHal& h = *hal_;
  while (h.now_ < t_us) {
    uint64_t next = node_.next_deadline_us();
    next = std::min(next, h.next_conversion_us());
    next = std::min(next, h.next_rx_us());
    if (next <= h.now_) next = h.now_ + 1;  // progress even if a deadline is already due
    if (next > t_us) next = t_us;
    h.now_ = next;
    node_.step(h, h.now_);
  }
}

uint64_t HostNode::now_us() const { return hal_->now_; }
uint64_t HostNode::adc_conversions() const { return hal_->conversions_read_; }

}  // namespace netrec::fw
