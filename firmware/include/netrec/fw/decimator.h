// Anti-alias FIR + decimation of the ADC stream, integer only (exact, no float on the MCU).
// Taps: 7-tap binomial [1 6 15 20 15 6 1] / 64 — |H(f)| = cos^6(pi f / fs): unity DC gain
// exactly, -3 dB at 0.108 fs (216 Hz at 2000 SPS), -18 dB at the output Nyquist for
// decimation 2 (500 Hz), linear phase with a group delay of 3 input samples (1.5 ms at
// 2000 SPS; the node stamps each output at the window centre). Chosen over a sharper
// half-band because the impact transient must not ring and 200 Hz bandwidth resolves it.
#pragma once

#include <cstdint>

namespace netrec::fw {

class Decimator {
 public:
  static constexpr int kTaps = 7;
  static constexpr int kGroupDelay = 3;  // input samples
  static constexpr int32_t kCoeff[kTaps] = {1, 6, 15, 20, 15, 6, 1};
  static constexpr int kShift = 6;  // sum of coefficients = 64

  explicit Decimator(uint8_t factor = 2) : factor_(factor == 0 ? 1 : factor) {}
  // Forget history (after an ADC timeout): the next kTaps-1 outputs are "settling".
  void reset();
  // Pushes one input sample (saturated = the code was at a rail); returns true when an output
  // is due (every factor-th input), with the filtered value in out (rounded to nearest).
  bool push(int32_t x, bool saturated, int32_t& out);
  // True while the window still holds samples from before the last reset.
  bool settling() const { return fill_ < kTaps; }
  // True when any input inside the current window was saturated.
  bool window_saturated() const { return sat_in_window_ > 0; }

 private:
  int32_t hist_[kTaps] = {0, 0, 0, 0, 0, 0, 0};
  bool sat_hist_[kTaps] = {false, false, false, false, false, false, false};
  int sat_in_window_ = 0;
  int head_ = 0;
  int fill_ = 0;
  uint8_t factor_;
  uint8_t phase_ = 0;
};

}  // namespace netrec::fw
