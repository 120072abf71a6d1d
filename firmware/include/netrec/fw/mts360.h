// PIHER MTS-360 encoder in SPI mode (Melexis MLX90316 protocol; see
// ../shared/notes/sensors-and-formats.md). One read is two transfers:
//   1. start:  tx 0xAA 0xFF          (the encoder latches and prepares its answer)
//   2. >= ~140 us later, tx 0xFF x4:  rx[0..1] = data word (big endian), rx[2..3] = its complement
// Data word: bits[1:0] = 01 -> valid, angle = bits 15..2 (14 bits, 16384 steps per 360 deg);
//            bits[1:0] = 10 -> error frame: bit 4 field too strong, bit 5 field too weak;
//            00 / 11 -> invalid marker.
// The complement check and the marker bits are checked on every read (the NTNU driver did not).
// decode() is a pure function; Mts360 adds the SPI transfers.
#pragma once

#include <cstdint>

#include "netrec/fw/hal.h"

namespace netrec::fw {

namespace mts360 {
inline constexpr uint8_t kStart0 = 0xAA;
inline constexpr uint8_t kStart1 = 0xFF;
inline constexpr uint16_t kMarkerMask = 0x0003;
inline constexpr uint16_t kMarkerValid = 0x0001;
inline constexpr uint16_t kMarkerError = 0x0002;
inline constexpr uint16_t kErrFieldTooStrong = 1u << 4;
inline constexpr uint16_t kErrFieldTooWeak = 1u << 5;
inline constexpr uint32_t kSteps = 16384;
}  // namespace mts360

struct Mts360Reading {
  uint16_t angle_raw = 0;  // 0..16383 (valid only when valid)
  bool valid = false;
  bool complement_error = false;
  bool error_frame = false;  // error frame or invalid marker bits
  bool field_too_strong = false;
  bool field_too_weak = false;
  bool no_response = false;  // SPI failure or all-0 / all-1 answer
};

// Decodes the 4 answer bytes.
Mts360Reading mts360_decode(const uint8_t rx[4]);

class Mts360 {
 public:
  explicit Mts360(SpiDevice dev = SpiDevice::kEncoder1) : dev_(dev) {}
  HalStatus start(Hal& hal);
  Mts360Reading read(Hal& hal);

 private:
  SpiDevice dev_;
};

}  // namespace netrec::fw
