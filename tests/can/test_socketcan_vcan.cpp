// SocketCAN backend against a real kernel CAN stack (label `vm`: run through scripts/vcan-vm,
// which provides vcan0 = CAN FD capable (MTU 72) and vcan1 = classic). Exercises the transport
// only through the url factory and the Transport interface.
#include <gtest/gtest.h>
#include <sys/time.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "netrec/can/open.h"

using namespace netrec::can;

namespace {
std::unique_ptr<Transport> open_or_fail(const std::string& url) {
  std::string err;
  auto t = open_transport(url, err);
  EXPECT_TRUE(t) << err;
  return t;
}
int64_t wall_us() {
  struct timeval tv;
  gettimeofday(&tv, nullptr);
  return static_cast<int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
}
}  // namespace

TEST(SocketCanVcan, SendReceiveWithKernelTimestampsAndCounts) {
  auto tx = open_or_fail("socketcan://vcan1");
  auto rx = open_or_fail("socketcan://vcan1?rcvbuf=4194304");
  ASSERT_TRUE(tx && rx);
  const int n = 5000;
  const int64_t before = wall_us();
  for (int i = 0; i < n; ++i) {
    TimedFrame f;
    f.frame = make_frame(static_cast<uint32_t>(i % 0x800), "");
    f.frame.len = 8;
    for (int k = 0; k < 8; ++k) f.frame.data[k] = static_cast<uint8_t>(i >> (k % 4 * 8));
    if (i % 3 == 0) {
      f.frame.extended = true;
      f.frame.id = 0x18FEF100u + static_cast<uint32_t>(i % 256);
    }
    Status st = tx->send(f);
    for (int retry = 0; !st.ok() && retry < 1000; ++retry) {  // ENOBUFS: the tx queue is full
      std::this_thread::sleep_for(std::chrono::microseconds(50));
      st = tx->send(f);
    }
    ASSERT_TRUE(st.ok()) << st.message;
  }
  int got = 0;
  int64_t last_t = 0;
  TimedFrame r;
  while (got < n && rx->receive(r, 1000).ok()) {
    EXPECT_EQ(r.iface, "vcan1");
    EXPECT_GE(r.t_us, last_t);  // kernel timestamps are monotonic on one socket
    EXPECT_GE(r.t_us, before - 1000000);
    last_t = r.t_us;
    EXPECT_EQ(r.frame.extended, got % 3 == 0) << got;
    EXPECT_EQ(r.frame.len, 8);
    ++got;
  }
  // Real SocketCAN may drop when the reader is slow: the transport reports how many.
  EXPECT_EQ(static_cast<uint64_t>(got) + rx->counters().drops, static_cast<uint64_t>(n));
  EXPECT_EQ(rx->counters().received, static_cast<uint64_t>(got));
  EXPECT_EQ(tx->receive(r, 0).code, Status::Code::kTimeout);  // no own frames by default
  EXPECT_LE(last_t, wall_us() + 1000000);
}

TEST(SocketCanVcan, FiltersSelectIdsAndFrameKinds) {
  auto tx = open_or_fail("socketcan://vcan1");
  auto rx = open_or_fail("socketcan://vcan1?filter=100:7F0,18FEF100:1FFFFF00");
  ASSERT_TRUE(tx && rx);
  const uint32_t ids[] = {0x101, 0x10F, 0x110, 0x7FF};
  for (uint32_t id : ids) tx->send(TimedFrame{make_frame(id, "01"), 0, ""});
  tx->send(TimedFrame{make_frame(0x18FEF1AB, "02", true), 0, ""});
  tx->send(TimedFrame{make_frame(0x18FEF200, "03", true), 0, ""});
  tx->send(TimedFrame{make_frame(0x00000101, "04", true), 0, ""});  // extended 0x101 != standard 0x101
  Frame rtr = make_frame(0x105, "");
  rtr.remote = true;
  rtr.len = 2;
  tx->send(TimedFrame{rtr, 0, ""});
  std::vector<Frame> got;
  TimedFrame r;
  while (rx->receive(r, 200).ok()) got.push_back(r.frame);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].id, 0x101u);
  EXPECT_EQ(got[1].id, 0x10Fu);
  EXPECT_TRUE(got[2].extended);
  EXPECT_EQ(got[2].id, 0x18FEF1ABu);
  EXPECT_TRUE(got[3].remote);
  EXPECT_EQ(got[3].len, 2);
}

TEST(SocketCanVcan, CanFdOnAnFdInterface) {
  auto tx = open_or_fail("socketcan://vcan0?fd=1");
  auto rx = open_or_fail("socketcan://vcan0?fd=1");
  auto classic = open_or_fail("socketcan://vcan0");
  ASSERT_TRUE(tx && rx && classic);
  Frame f;
  f.id = 0x123;
  f.fd = true;
  f.brs = true;
  f.len = 48;
  for (int i = 0; i < 48; ++i) f.data[i] = static_cast<uint8_t>(i);
  ASSERT_TRUE(tx->send(TimedFrame{f, 0, ""}).ok());
  ASSERT_TRUE(tx->send(TimedFrame{make_frame(0x124, "AABB"), 0, ""}).ok());
  TimedFrame r;
  ASSERT_TRUE(rx->receive(r, 1000).ok());
  EXPECT_EQ(r.frame, f);
  ASSERT_TRUE(rx->receive(r, 1000).ok());
  EXPECT_FALSE(r.frame.fd);
  EXPECT_EQ(r.frame.id, 0x124u);
  // A socket without fd=1 never sees the FD frame (the kernel filters it) and cannot send one.
  ASSERT_TRUE(classic->receive(r, 1000).ok());
  EXPECT_EQ(r.frame.id, 0x124u);
  EXPECT_EQ(classic->send(TimedFrame{f, 0, ""}).code, Status::Code::kInvalid);
}

TEST(SocketCanVcan, OwnMessagesAndMissingInterface) {
  auto own = open_or_fail("socketcan://vcan1?own=1");
  ASSERT_TRUE(own);
  ASSERT_TRUE(own->send(TimedFrame{make_frame(0x42, "42"), 0, ""}).ok());
  TimedFrame r;
  ASSERT_TRUE(own->receive(r, 1000).ok());
  EXPECT_EQ(r.frame.id, 0x42u);
  std::string err;
  EXPECT_FALSE(open_transport("socketcan://nosuchcan7", err));
  EXPECT_NE(err.find("no such interface"), std::string::npos) << err;
}
