// TI ADS1220 24-bit delta-sigma ADC driver (SPI mode 1; DRDY active low).
// Chosen over the HX711 / ADS1232 of ../shared/notes/sensors-and-formats.md because those stop
// at 80 SPS, far too slow for the catch's impact transient; the ADS1220 reaches 2000 SPS in
// turbo mode with PGA gain up to 128, ratiometric reference inputs and a SPI register interface.
//
// Protocol used (datasheet SBAS501, section 8.5): RESET 0x06; WREG 0x43 + 4 config bytes
// (register 0 .. 3); RREG 0x23 reads them back; START/SYNC 0x08 starts continuous conversions;
// when DRDY goes low, 3 bytes clocked out with NOP (0xFF... here 0x00) are the code, MSB first,
// two's complement. +FS = 0x7FFFFF, -FS = 0x800000 (the converter clips there: saturation).
#pragma once

#include <cstdint>

#include "netrec/fw/hal.h"

namespace netrec::fw {

namespace ads1220 {
inline constexpr uint8_t kCmdReset = 0x06;
inline constexpr uint8_t kCmdStartSync = 0x08;
inline constexpr uint8_t kCmdRdata = 0x10;
inline constexpr uint8_t kCmdWreg0x4 = 0x43;  // WREG starting at reg 0, 4 registers
inline constexpr uint8_t kCmdRreg0x4 = 0x23;  // RREG starting at reg 0, 4 registers
inline constexpr int32_t kCodeMax = 0x7FFFFF;
inline constexpr int32_t kCodeMin = -0x800000;
// Register values: returns false for unsupported gain / rate.
bool config_registers(uint8_t gain, uint32_t rate_sps, uint8_t regs[4]);
}  // namespace ads1220

class Ads1220 {
 public:
  HalStatus init(Hal& hal, uint8_t gain, uint32_t rate_sps);
  // Reads one conversion (call when DRDY is low). saturated = code at a rail.
  HalStatus read(Hal& hal, int32_t& code, bool& saturated);
  static int32_t sign_extend24(uint32_t raw);
};

}  // namespace netrec::fw
