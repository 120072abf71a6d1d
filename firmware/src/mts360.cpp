#include "netrec/fw/mts360.h"

namespace netrec::fw {

Mts360Reading mts360_decode(const uint8_t rx[4]) {
  Mts360Reading r;
  const uint16_t word = static_cast<uint16_t>(rx[0] << 8 | rx[1]);
  const uint16_t comp = static_cast<uint16_t>(rx[2] << 8 | rx[3]);
  if ((word == 0xFFFF && comp == 0xFFFF) || (word == 0 && comp == 0)) {
    r.no_response = true;  // MISO stuck high (pull-up, disconnected) or low
    return r;
  }
  if (static_cast<uint16_t>(~word) != comp) {
    r.complement_error = true;  // corrupted transfer: nothing in the word is trusted
    return r;
  }
  switch (word & mts360::kMarkerMask) {
    case mts360::kMarkerValid:
      r.valid = true;
      r.angle_raw = static_cast<uint16_t>(word >> 2);
      break;
    case mts360::kMarkerError:
      r.error_frame = true;
      r.field_too_strong = (word & mts360::kErrFieldTooStrong) != 0;
      r.field_too_weak = (word & mts360::kErrFieldTooWeak) != 0;
      break;
    default:
      r.error_frame = true;  // 00 / 11: not a defined frame type
      break;
  }
  return r;
}

HalStatus Mts360::start(Hal& hal) {
  const uint8_t tx[2] = {mts360::kStart0, mts360::kStart1};
  uint8_t rx[2];
  return hal.spi_transfer(dev_, tx, rx, 2);
}

Mts360Reading Mts360::read(Hal& hal) {
  const uint8_t tx[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  uint8_t rx[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  if (hal.spi_transfer(dev_, tx, rx, 4) != HalStatus::kOk) {
    Mts360Reading r;
    r.no_response = true;
    return r;
  }
  return mts360_decode(rx);
}

}  // namespace netrec::fw
