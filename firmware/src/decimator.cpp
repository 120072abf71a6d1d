#include "netrec/fw/decimator.h"

namespace netrec::fw {

constexpr int32_t Decimator::kCoeff[Decimator::kTaps];

void Decimator::reset() {
  for (int i = 0; i < kTaps; ++i) {
    hist_[i] = 0;
    sat_hist_[i] = false;
  }
  sat_in_window_ = 0;
  head_ = 0;
  fill_ = 0;
  phase_ = 0;
}

bool Decimator::push(int32_t x, bool saturated, int32_t& out) {
  if (sat_hist_[head_]) --sat_in_window_;
  hist_[head_] = x;
  sat_hist_[head_] = saturated;
  if (saturated) ++sat_in_window_;
  head_ = (head_ + 1) % kTaps;
  if (fill_ < kTaps) ++fill_;
  if (++phase_ < factor_) return false;
  phase_ = 0;
  // Symmetric taps: the order of the history does not matter for the sum's value, only that
  // each sample meets the tap of its age.
  int64_t acc = 0;
  for (int k = 0; k < kTaps; ++k) {
    const int idx = (head_ + k) % kTaps;  // oldest first
    acc += static_cast<int64_t>(kCoeff[k]) * hist_[idx];
  }
  // Round half away from zero, then shift (exact for 24-bit inputs: |acc| < 2^30).
  const int64_t half = int64_t{1} << (kShift - 1);
  out = static_cast<int32_t>(acc >= 0 ? (acc + half) >> kShift : -((-acc + half) >> kShift));
  return true;
}

}  // namespace netrec::fw
