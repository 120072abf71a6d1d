// The generated LCM types encode and decode losslessly, and their wire size is what the
// LCM encoding rules (big-endian fixed fields, u32 length + NUL for strings) predict.
#include <gtest/gtest.h>

#include <vector>

#include "netrec/gnss_fix_t.hpp"
#include "netrec/header_t.hpp"
#include "netrec/sim_truth_t.hpp"
#include "netrec/wire_tension_t.hpp"

TEST(LcmMessages, HeaderWireSizeFollowsLcmEncoding) {
  netrec::header_t h;
  h.t_us = 1;
  h.seq = 2;
  h.source_id = "sim/mr1";
  // 8 (fingerprint) + 8 + 8 + 4 (length) + 7 chars + 1 NUL.
  EXPECT_EQ(h.getEncodedSize(), 8 + 8 + 8 + 4 + 7 + 1);
}

TEST(LcmMessages, WireTensionRoundTrip) {
  netrec::wire_tension_t m{};
  m.header.t_us = 123456789;
  m.header.seq = 42;
  m.header.source_id = "can0/node1";
  m.vehicle_id = netrec::vehicle_state_t::VEHICLE_MULTIROTOR_2;
  m.tension_n = 18.04;
  m.force_ned_n[2] = 18.0;
  m.status = netrec::wire_tension_t::STATUS_OVERLOAD | netrec::wire_tension_t::STATUS_ENCODER2_ERROR;
  m.valid = false;
  std::vector<uint8_t> buf(m.getEncodedSize());
  ASSERT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  netrec::wire_tension_t d;
  ASSERT_EQ(d.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(d.header.t_us, 123456789);
  EXPECT_EQ(d.header.seq, 42);
  EXPECT_EQ(d.header.source_id, "can0/node1");
  EXPECT_EQ(d.vehicle_id, 2);
  EXPECT_DOUBLE_EQ(d.tension_n, 18.04);
  EXPECT_DOUBLE_EQ(d.force_ned_n[2], 18.0);
  EXPECT_EQ(d.status, 1 | 8);
  EXPECT_FALSE(d.valid);
}

TEST(LcmMessages, TruncatedBufferIsRejected) {
  netrec::gnss_fix_t m{};
  m.header.source_id = "ubx";
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  netrec::gnss_fix_t d;
  EXPECT_LT(d.decode(buf.data(), 0, static_cast<int>(buf.size()) - 1), 0);
}

TEST(LcmMessages, NestedTruthCarriesVehicles) {
  netrec::sim_truth_t t{};
  t.vehicles[1].position_ned_m[0] = 3.5;
  t.wires[0].tension_n = 17.9;
  std::vector<uint8_t> buf(t.getEncodedSize());
  t.encode(buf.data(), 0, static_cast<int>(buf.size()));
  netrec::sim_truth_t d;
  ASSERT_GT(d.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  EXPECT_DOUBLE_EQ(d.vehicles[1].position_ned_m[0], 3.5);
  EXPECT_DOUBLE_EQ(d.wires[0].tension_n, 17.9);
}
