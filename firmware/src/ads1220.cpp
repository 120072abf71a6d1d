#include "netrec/fw/ads1220.h"

namespace netrec::fw {
namespace ads1220 {

bool config_registers(uint8_t gain, uint32_t rate_sps, uint8_t regs[4]) {
  // Reg0: MUX[7:4] = 0000 (AIN0/AIN1 differential), GAIN[3:1], PGA_BYPASS[0] = 0.
  uint8_t g;
  switch (gain) {
    case 1: g = 0; break;
    case 2: g = 1; break;
    case 4: g = 2; break;
    case 8: g = 3; break;
    case 16: g = 4; break;
    case 32: g = 5; break;
    case 64: g = 6; break;
    case 128: g = 7; break;
    default: return false;
  }
  regs[0] = static_cast<uint8_t>(g << 1);
  // Reg1: DR[7:5], MODE[4:3] (00 normal, 10 turbo), CM[2] = 1 continuous, TS = 0, BCS = 0.
  // Turbo mode doubles the modulator clock: 40..2000 SPS.
  uint8_t dr, mode;
  switch (rate_sps) {
    case 20: dr = 0; mode = 0; break;
    case 45: dr = 1; mode = 0; break;
    case 90: dr = 2; mode = 0; break;
    case 175: dr = 3; mode = 0; break;
    case 330: dr = 4; mode = 0; break;
    case 600: dr = 5; mode = 0; break;
    case 1000: dr = 6; mode = 0; break;
    case 1200: dr = 5; mode = 2; break;
    case 2000: dr = 6; mode = 2; break;
    default: return false;
  }
  regs[1] = static_cast<uint8_t>(dr << 5 | mode << 3 | 1u << 2);
  // Reg2: VREF[7:6] = 01 external REFP0/REFN0 (the bridge excitation: ratiometric),
  // 50/60 Hz rejection off (not available above 20 SPS), PSW = 0, IDAC off.
  regs[2] = 0x40;
  // Reg3: IDAC routing off, DRDYM = 0 (DRDY on its own pin).
  regs[3] = 0x00;
  return true;
}

}  // namespace ads1220

HalStatus Ads1220::init(Hal& hal, uint8_t gain, uint32_t rate_sps) {
  uint8_t regs[4];
  if (!ads1220::config_registers(gain, rate_sps, regs)) return HalStatus::kError;
  uint8_t cmd = ads1220::kCmdReset, rx[5];
  if (hal.spi_transfer(SpiDevice::kAdc, &cmd, rx, 1) != HalStatus::kOk) return HalStatus::kError;
  const uint8_t wreg[5] = {ads1220::kCmdWreg0x4, regs[0], regs[1], regs[2], regs[3]};
  if (hal.spi_transfer(SpiDevice::kAdc, wreg, rx, 5) != HalStatus::kOk) return HalStatus::kError;
  const uint8_t rreg[5] = {ads1220::kCmdRreg0x4, 0, 0, 0, 0};
  if (hal.spi_transfer(SpiDevice::kAdc, rreg, rx, 5) != HalStatus::kOk) return HalStatus::kError;
  for (int i = 0; i < 4; ++i)
    if (rx[1 + i] != regs[i]) return HalStatus::kError;  // wiring / device fault
  cmd = ads1220::kCmdStartSync;
  return hal.spi_transfer(SpiDevice::kAdc, &cmd, rx, 1);
}

int32_t Ads1220::sign_extend24(uint32_t raw) {
  raw &= 0xFFFFFFu;
  return static_cast<int32_t>(raw ^ 0x800000u) - 0x800000;
}

HalStatus Ads1220::read(Hal& hal, int32_t& code, bool& saturated) {
  const uint8_t tx[3] = {0, 0, 0};  // in continuous mode the data are clocked out directly
  uint8_t rx[3] = {0, 0, 0};
  const HalStatus st = hal.spi_transfer(SpiDevice::kAdc, tx, rx, 3);
  if (st != HalStatus::kOk) return st;
  code = sign_extend24(static_cast<uint32_t>(rx[0]) << 16 | static_cast<uint32_t>(rx[1]) << 8 | rx[2]);
  saturated = code == ads1220::kCodeMax || code == ads1220::kCodeMin;
  return HalStatus::kOk;
}

}  // namespace netrec::fw
