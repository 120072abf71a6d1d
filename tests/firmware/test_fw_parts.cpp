// Firmware building blocks: ADS1220 register values, MTS-360 word decoding, the decimator.
#include <gtest/gtest.h>

#include "netrec/fw/ads1220.h"
#include "netrec/fw/decimator.h"
#include "netrec/fw/mts360.h"

using namespace netrec::fw;

TEST(Ads1220, RegistersForGain128Turbo2000) {
  uint8_t r[4];
  ASSERT_TRUE(ads1220::config_registers(128, 2000, r));
  EXPECT_EQ(r[0], 0x0E);  // MUX AIN0/AIN1, GAIN=111 (128), PGA on
  EXPECT_EQ(r[1], 0xD4);  // DR=110, MODE=10 turbo, CM=1 continuous
  EXPECT_EQ(r[2], 0x40);  // external ratiometric reference REFP0/REFN0
  ASSERT_TRUE(ads1220::config_registers(1, 20, r));
  EXPECT_EQ(r[0], 0x00);
  EXPECT_EQ(r[1], 0x04);
  EXPECT_FALSE(ads1220::config_registers(3, 2000, r));
  EXPECT_FALSE(ads1220::config_registers(128, 500, r));
  EXPECT_EQ(Ads1220::sign_extend24(0x800000), -8388608);
  EXPECT_EQ(Ads1220::sign_extend24(0x7FFFFF), 8388607);
  EXPECT_EQ(Ads1220::sign_extend24(0xFFFFFF), -1);
}

namespace {
Mts360Reading dec(uint16_t word, uint16_t comp) {
  const uint8_t rx[4] = {static_cast<uint8_t>(word >> 8), static_cast<uint8_t>(word), static_cast<uint8_t>(comp >> 8),
                         static_cast<uint8_t>(comp)};
  return mts360_decode(rx);
}
}  // namespace

TEST(Mts360, DecodesValidErrorAndBrokenWords) {
  const uint16_t w = static_cast<uint16_t>(8192u << 2 | 1u);  // 180 deg, valid
  auto r = dec(w, static_cast<uint16_t>(~w));
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.angle_raw, 8192);
  r = dec(w, static_cast<uint16_t>(~w ^ 0x0100));  // one flipped bit in the complement
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.complement_error);
  const uint16_t strong = 0x0012, weak = 0x0022;  // error frame + bit 4 / bit 5
  r = dec(strong, static_cast<uint16_t>(~strong));
  EXPECT_TRUE(r.error_frame && r.field_too_strong && !r.field_too_weak && !r.valid);
  r = dec(weak, static_cast<uint16_t>(~weak));
  EXPECT_TRUE(r.error_frame && r.field_too_weak && !r.field_too_strong);
  r = dec(0x1234 & ~3u, static_cast<uint16_t>(~(0x1234 & ~3u)));  // marker 00
  EXPECT_TRUE(r.error_frame && !r.valid);
  r = dec(0x1237, static_cast<uint16_t>(~0x1237));  // marker 11
  EXPECT_TRUE(r.error_frame && !r.valid);
  r = dec(0xFFFF, 0xFFFF);
  EXPECT_TRUE(r.no_response && !r.valid);
}

TEST(Decimator, ExactDcGainNoOvershootNullAtInputNyquist) {
  Decimator d(2);
  int32_t out = 0;
  int outputs = 0;
  for (int i = 0; i < 20; ++i)
    if (d.push(-1234567, false, out)) ++outputs;
  EXPECT_EQ(outputs, 10);
  EXPECT_EQ(out, -1234567);
  EXPECT_FALSE(d.settling());
  // Alternating +A/-A is fs/2: the binomial filter has a zero there.
  Decimator z(1);
  for (int i = 0; i < 14; ++i) z.push(i % 2 ? 1000000 : -1000000, false, out);
  EXPECT_EQ(out, 0);
  // Step: monotonic, never above the final value (an impact must not ring).
  Decimator s(1);
  int32_t prev = 0;
  for (int i = 0; i < 7; ++i) s.push(0, false, out);
  for (int i = 0; i < 10; ++i) {
    s.push(8000000, false, out);
    EXPECT_GE(out, prev);
    EXPECT_LE(out, 8000000);
    prev = out;
  }
  EXPECT_EQ(out, 8000000);
  // Saturation is remembered for the window length.
  Decimator w(1);
  w.push(5, true, out);
  EXPECT_TRUE(w.window_saturated());
  for (int i = 0; i < 6; ++i) w.push(5, false, out);
  EXPECT_TRUE(w.window_saturated());
  w.push(5, false, out);
  EXPECT_FALSE(w.window_saturated());
}
