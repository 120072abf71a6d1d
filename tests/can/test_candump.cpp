// candump -l codec: every record kind can-utils writes, torn input, bad input with line numbers.
#include <gtest/gtest.h>

#include "netrec/can/candump.h"

using namespace netrec::can;

namespace {
TimedFrame parse_ok(const std::string& line) {
  std::string why;
  auto f = parse_candump_line(line, why);
  EXPECT_TRUE(f.has_value()) << line << ": " << why;
  return f.value_or(TimedFrame{});
}
std::string parse_err(const std::string& line) {
  std::string why;
  auto f = parse_candump_line(line, why);
  EXPECT_FALSE(f.has_value()) << line;
  return why;
}
}  // namespace

TEST(Candump, ParsesStandardExtendedRemoteFdError) {
  auto a = parse_ok("(1626905042.645596) can1 0CF00400#507D8DD11200F48E");
  EXPECT_EQ(a.t_us, 1626905042645596);
  EXPECT_EQ(a.iface, "can1");
  EXPECT_TRUE(a.frame.extended);
  EXPECT_EQ(a.frame.id, 0x0CF00400u);
  ASSERT_EQ(a.frame.len, 8);
  EXPECT_EQ(a.frame.data[0], 0x50);
  EXPECT_EQ(a.frame.data[7], 0x8E);

  auto b = parse_ok("(0000000001.000002) vcan0 123#");
  EXPECT_FALSE(b.frame.extended);
  EXPECT_EQ(b.frame.id, 0x123u);
  EXPECT_EQ(b.frame.len, 0);
  EXPECT_EQ(b.t_us, 1000002);

  auto r = parse_ok("(0000000001.000000) can0 7FF#R3");
  EXPECT_TRUE(r.frame.remote);
  EXPECT_EQ(r.frame.len, 3);

  auto fd = parse_ok("(0000000001.000000) can0 18FEF100##3" + std::string(24, 'A'));
  EXPECT_TRUE(fd.frame.fd);
  EXPECT_TRUE(fd.frame.brs);
  EXPECT_TRUE(fd.frame.esi);
  EXPECT_EQ(fd.frame.len, 12);

  auto e = parse_ok("(0000000001.000000) can0 20000004#0004000000000000");
  EXPECT_TRUE(e.frame.error);
  EXPECT_EQ(e.frame.id, 0x4u);

  auto dots = parse_ok("(0000000001.000000) can0 123#11.22.33");  // cansend style separators
  EXPECT_EQ(dots.frame.len, 3);
  auto tx = parse_ok("(0000000001.000000) can0 123#11 T");  // candump -x direction marker
  EXPECT_EQ(tx.frame.len, 1);
}

TEST(Candump, FormatsExactlyLikeCandump) {
  TimedFrame f;
  f.t_us = 1626905042645596;
  f.iface = "can1";
  f.frame = make_frame(0x0CF00400, "507D8DD11200F48E", true);
  EXPECT_EQ(format_candump_line(f), "(1626905042.645596) can1 0CF00400#507D8DD11200F48E");
  f.t_us = 5;
  f.frame = make_frame(0x1, "");
  EXPECT_EQ(format_candump_line(f), "(0000000000.000005) can1 001#");
  f.frame.remote = true;
  f.frame.len = 8;
  EXPECT_EQ(format_candump_line(f), "(0000000000.000005) can1 001#R8");
  Frame fd;
  fd.id = 0x7A;
  fd.fd = true;
  fd.brs = true;
  fd.len = 2;
  fd.data[0] = 0xAB;
  fd.data[1] = 0x01;
  f.frame = fd;
  EXPECT_EQ(format_candump_line(f), "(0000000000.000005) can1 07A##5AB01");
  // More than 10 digits of seconds: printf's %010lld widens, so must the hand-written field.
  f.t_us = 123456789012345678;
  f.frame = make_frame(0x7FF, "00");
  EXPECT_EQ(format_candump_line(f), "(123456789012.345678) can1 7FF#00");
  // An error frame: the CAN_ERR_FLAG bit in the 8-digit id.
  f.t_us = 1000000;
  f.frame = make_frame(0x4, "0000000000000000");
  f.frame.error = true;
  EXPECT_EQ(format_candump_line(f), "(0000000001.000000) can1 20000004#0000000000000000");
  // Round trip of every kind.
  for (const char* line : {"(1543509533.000838) can0 10FDA300#FFFF07FFFFFFFFFF", "(0000000001.000000) can0 7FF#R",
                           "(0000000001.000000) can0 123##4", "(0000000001.000000) can0 20000080#0000000000000000"})
    EXPECT_EQ(format_candump_line(parse_ok(line)), line);
}

TEST(Candump, RejectsBadLinesWithColumn) {
  EXPECT_NE(parse_err("1626905042.645596) can1 123#00").find("'('"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.6455) can1 123#00").find("6 digits"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1 12#00").find("3 (standard) or 8"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1 800#00").find("0x7FF"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1 123#0G").find("column 31"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1 123#001").find("odd"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1 123#000000000000000000").find("more than 8"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1").find("frame"), std::string::npos);
  EXPECT_NE(parse_err("(1626905042.645596) can1 123#00 junk").find("unexpected"), std::string::npos);
  EXPECT_NE(parse_err("(1.000000) can0 123##0" + std::string(18, '0')).find("FD length"), std::string::npos);
}

TEST(Candump, ParserHandlesTornChunksAndCountsErrors) {
  const std::string log =
      "(0000000001.000000) can0 100#01\n"
      "garbage line\n"
      "\n"
      "(0000000001.000100) can0 101#0203\r\n"
      "(0000000001.000200) can0 102#04";  // no newline: truncated
  for (size_t chunk : {1u, 2u, 7u, 1000u}) {
    std::vector<TimedFrame> frames;
    std::vector<CandumpError> errors;
    CandumpParser p([&](const TimedFrame& f, uint64_t) { frames.push_back(f); },
                    [&](const CandumpError& e) { errors.push_back(e); });
    for (size_t i = 0; i < log.size(); i += chunk) p.feed(std::string_view(log).substr(i, chunk));
    EXPECT_TRUE(p.finish()) << "chunk " << chunk;
    ASSERT_EQ(frames.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(frames[1].frame.id, 0x101u);
    EXPECT_EQ(frames[1].frame.len, 2);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].line, 2u);
    EXPECT_EQ(errors[0].offset, 32u);
  }
}

TEST(Candump, OverlongLineIsOneErrorAndBoundsMemory) {
  std::vector<CandumpError> errors;
  int frames = 0;
  CandumpParser p([&](const TimedFrame&, uint64_t) { ++frames; }, [&](const CandumpError& e) { errors.push_back(e); });
  p.feed(std::string(100000, 'x'));
  p.feed("\n(0000000001.000000) can0 100#01\n");
  EXPECT_FALSE(p.finish());
  EXPECT_EQ(frames, 1);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].reason.find("longer"), std::string::npos);
}
