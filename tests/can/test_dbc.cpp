// DBC parser errors name the line; the generated firmware codec matches the DBC it came from.
#include <gtest/gtest.h>

#include <cstring>

#include "netrec/can/dbc.h"
#include "netrec_sensor_node_dbc.h"

using namespace netrec::can;

TEST(Dbc, GeneratedCodecTableMatchesTheDbc) {
  std::string err;
  auto db = DbcDatabase::load(NETREC_SOURCE_DIR "/firmware/dbc/netrec_sensor_node.dbc", err);
  ASSERT_TRUE(db) << err;
  size_t n = 0;
  for (const auto& m : db->messages()) n += m.signals.size();
  ASSERT_EQ(n, std::size(netrec::fw::dbc::kSignals));
  for (const auto& g : netrec::fw::dbc::kSignals) {
    const DbcMessage* m = db->find(g.message_id, false);
    ASSERT_TRUE(m) << g.message;
    EXPECT_EQ(m->name, g.message);
    const DbcSignal* s = nullptr;
    for (const auto& x : m->signals)
      if (x.name == g.name) s = &x;
    ASSERT_TRUE(s) << g.name;
    EXPECT_EQ(s->start_bit, g.start_bit) << g.name;
    EXPECT_EQ(s->length, g.length) << g.name;
    EXPECT_EQ(s->is_signed, g.is_signed) << g.name;
    EXPECT_EQ(s->factor, g.factor) << g.name;
    EXPECT_EQ(s->offset, g.offset) << g.name;
    EXPECT_TRUE(s->little_endian);
  }
  EXPECT_EQ(db->find("TensionSample")->id, netrec::fw::dbc::TensionSample::kId);
  EXPECT_EQ(db->find("NodeCommandAck")->dlc, netrec::fw::dbc::NodeCommandAck::kDlc);
  EXPECT_EQ(db->find("NodeHeartbeat")->signals[0].choices.at(2), "Degraded");
  EXPECT_NE(db->find("TensionSample")->comment.find("ratiometric"), std::string::npos);
}

TEST(Dbc, MotorolaBitLayoutKnownValues) {
  // SigA : 7|12@0+ : MSB at byte0 bit7, 12 bits -> byte0 all + byte1 high nibble.
  DbcSignal s;
  s.start_bit = 7;
  s.length = 12;
  s.little_endian = false;
  uint8_t d[8] = {0xAB, 0xCD, 0, 0, 0, 0, 0, 0};
  bool fits;
  EXPECT_EQ(dbc_extract_raw(d, 8, s, fits), 0xABCu);
  EXPECT_TRUE(fits);
  uint8_t e[8] = {};
  dbc_insert_raw(e, 8, s, 0xABC);
  EXPECT_EQ(e[0], 0xAB);
  EXPECT_EQ(e[1], 0xC0);
  // Intel across bytes: 4|12
  DbcSignal t;
  t.start_bit = 4;
  t.length = 12;
  uint8_t f[2] = {0xF0, 0xAB};
  EXPECT_EQ(dbc_extract_raw(f, 2, t, fits), 0xABFu);
}

TEST(Dbc, ErrorsNameTheLine) {
  std::string err;
  EXPECT_FALSE(DbcDatabase::parse("BO_ 1 A: 8 X\n SG_ S : 60|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc", err));
  EXPECT_EQ(err.rfind("t.dbc:2:", 0), 0u) << err;
  EXPECT_NE(err.find("does not fit"), std::string::npos);
  EXPECT_FALSE(DbcDatabase::parse("VERSION \"\"\n\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n", "t.dbc", err));
  EXPECT_EQ(err.rfind("t.dbc:3:", 0), 0u) << err;
  EXPECT_FALSE(DbcDatabase::parse("BO_ 1 A: 8 X\n SG_ S : 0|8@2+ (1,0) [0|1] \"\" X\n", "t.dbc", err));
  EXPECT_NE(err.find("SG_"), std::string::npos);
  EXPECT_FALSE(DbcDatabase::parse("BO_ 1 A: 8 X\nBO_ 1 B: 8 X\n", "t.dbc", err));
  EXPECT_NE(err.find("duplicate"), std::string::npos);
  EXPECT_FALSE(DbcDatabase::parse("BO_ 1 A: 8 X\n SG_ S : 7|12@0+ (1,0) [0|1] \"\" X\n SG_ T : 12|1@1+ (1,0) [0|1] \"\" X\n",
                                  "t.dbc", err));
  EXPECT_NE(err.find("S and T overlap"), std::string::npos) << err;  // Motorola 7|12 covers byte 1 bits 4..7
  EXPECT_TRUE(DbcDatabase::parse("BO_ 1 A: 8 X\n SG_ M M : 0|4@1+ (1,0) [0|1] \"\" X\n SG_ P m0 : 8|8@1+ (1,0) [0|1] \"\" X\n"
                                 " SG_ Q m1 : 8|8@1+ (1,0) [0|1] \"\" X\n",
                                 "t.dbc", err))
      << err;  // different multiplexer values may share bits
  EXPECT_FALSE(DbcDatabase::parse("CM_ \"never closed\n", "t.dbc", err));
  EXPECT_NE(err.find("unterminated"), std::string::npos);
}

TEST(Dbc, UnknownIdsAndShortFrames) {
  std::string err;
  auto db = DbcDatabase::parse("BO_ 16 A: 8 X\n SG_ Lo : 0|8@1+ (1,0) [0|1] \"\" X\n SG_ Hi : 56|8@1+ (1,0) [0|1] \"\" X\n",
                               "t.dbc", err);
  ASSERT_TRUE(db) << err;
  const DbcMessage* m = nullptr;
  std::vector<DecodedSignal> s;
  EXPECT_FALSE(db->decode(make_frame(0x11, "00"), m, s));
  EXPECT_FALSE(db->decode(make_frame(0x10, "00", true), m, s));  // extended 0x10 is another id
  ASSERT_TRUE(db->decode(make_frame(0x10, "2A"), m, s));
  ASSERT_EQ(s.size(), 1u);  // only the signal that fits in 1 byte
  EXPECT_EQ(s[0].value, 42.0);
}
