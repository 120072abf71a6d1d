// netrec's SocketCAN backend (drivers/can, opened through the URL factory) against a real
// kernel CAN stack: send/receive of every frame kind, loopback / own-message options, id
// filters, kernel timestamps, error frames, CAN FD, and the kernel's drop counter. Runs under
// scripts/vcan-vm (label vm): vcan0 is CAN FD capable (MTU 72), vcan1 classic (MTU 16).
#include <gtest/gtest.h>
#include <time.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "netrec/can/open.h"
#include "netrec/can/socketcan.h"

namespace can = netrec::can;

namespace {

std::unique_ptr<can::Transport> open(const std::string& url) {
  std::string err;
  auto t = can::open_transport(url, err);
  EXPECT_TRUE(t) << url << ": " << err;
  return t;
}

int64_t realtime_us() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

can::TimedFrame tf(const can::Frame& f) {
  can::TimedFrame t;
  t.frame = f;
  return t;
}

// Every classic frame kind: standard/extended ids at the edges, len 0..8, remote frames.
std::vector<can::Frame> classic_mix(int n) {
  std::vector<can::Frame> v;
  for (int i = 0; i < n; ++i) {
    can::Frame f;
    f.extended = i % 3 == 1;
    f.id = f.extended ? (0x1FFFFFFFu - static_cast<uint32_t>(i) * 7919u) & can::kExtIdMask
                      : static_cast<uint32_t>(i * 37) & can::kStdIdMask;
    f.remote = i % 17 == 5;
    f.len = static_cast<uint8_t>(i % 9);
    if (!f.remote)
      for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<uint8_t>(i * 31 + k);
    v.push_back(f);
  }
  return v;
}

bool receive_one(can::Transport& t, can::TimedFrame& out, int timeout_ms = 2000) {
  const can::Status s = t.receive(out, timeout_ms);
  return s.ok();
}

TEST(SocketCan, SendReceiveEveryClassicFrameKindInOrder) {
  auto tx = open("socketcan://vcan0"), rx = open("socketcan://vcan0?rcvbuf=4194304");
  ASSERT_TRUE(tx && rx);
  const auto frames = classic_mix(3000);
  for (const auto& f : frames) {
    const can::Status s = tx->send(tf(f));
    ASSERT_TRUE(s.ok()) << s.message;
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    can::TimedFrame g;
    ASSERT_TRUE(receive_one(*rx, g)) << "frame " << i << " of " << frames.size() << " missing; kernel drops "
                                     << rx->counters().drops;
    ASSERT_EQ(g.frame, frames[i]) << "frame " << i;
    EXPECT_EQ(g.iface, "vcan0");
  }
  can::TimedFrame extra;
  EXPECT_EQ(rx->receive(extra, 100).code, can::Status::Code::kTimeout);
  EXPECT_EQ(tx->counters().sent, frames.size());
  EXPECT_EQ(rx->counters().received, frames.size());
  EXPECT_EQ(rx->counters().drops, 0u);
}

TEST(SocketCan, LoopbackAndOwnMessageOptions) {
  const can::Frame f = can::make_frame(0x321, "CAFE");
  {
    auto a = open("socketcan://vcan0?own=1"), b = open("socketcan://vcan0");
    ASSERT_TRUE(a && b);
    ASSERT_TRUE(a->send(tf(f)).ok());
    can::TimedFrame g;
    ASSERT_TRUE(receive_one(*a, g)) << "own=1: the sender sees its own frame";
    EXPECT_EQ(g.frame, f);
    ASSERT_TRUE(receive_one(*b, g));
    EXPECT_EQ(g.frame, f);
  }
  {
    auto a = open("socketcan://vcan0?loopback=0"), b = open("socketcan://vcan0");
    ASSERT_TRUE(a && b);
    ASSERT_TRUE(a->send(tf(f)).ok());
    can::TimedFrame g;
    EXPECT_EQ(b->receive(g, 300).code, can::Status::Code::kTimeout)
        << "loopback=0: other local sockets do not see it (on vcan nothing else echoes it)";
  }
  {
    auto a = open("socketcan://vcan0"), b = open("socketcan://vcan1");
    ASSERT_TRUE(a && b);
    ASSERT_TRUE(a->send(tf(f)).ok());
    can::TimedFrame g;
    EXPECT_EQ(b->receive(g, 300).code, can::Status::Code::kTimeout) << "vcan1 is another bus";
  }
}

TEST(SocketCan, IdFiltersPassExactlyTheMatchingFrames) {
  // 0x100..0x10F standard, and one extended id exactly.
  auto rx = open("socketcan://vcan0?filter=100:7F0,18FEF100:1FFFFFFF");
  auto tx = open("socketcan://vcan0");
  ASSERT_TRUE(rx && tx);
  std::vector<can::Frame> sent, expect;
  auto add = [&](uint32_t id, bool ext, bool pass) {
    can::Frame f = can::make_frame(id, "01", ext);
    sent.push_back(f);
    if (pass) expect.push_back(f);
  };
  add(0x100, false, true);
  add(0x10F, false, true);
  add(0x110, false, false);
  add(0x0FF, false, false);
  add(0x105, true, false);  // same low bits, extended: a standard filter must not match it
  add(0x18FEF100, true, true);
  add(0x18FEF101, true, false);
  add(0x100, true, false);
  add(0x101, false, true);
  for (const auto& f : sent) ASSERT_TRUE(tx->send(tf(f)).ok());
  for (const auto& e : expect) {
    can::TimedFrame g;
    ASSERT_TRUE(receive_one(*rx, g));
    EXPECT_EQ(g.frame, e) << "got id " << std::hex << g.frame.id << (g.frame.extended ? " ext" : " std");
  }
  can::TimedFrame g;
  EXPECT_EQ(rx->receive(g, 300).code, can::Status::Code::kTimeout) << "a non-matching frame passed";
}

TEST(SocketCan, KernelTimestampsAreRealtimeAndOrdered) {
  auto tx = open("socketcan://vcan0"), rx = open("socketcan://vcan0");
  ASSERT_TRUE(tx && rx);
  int64_t prev = 0;
  for (int i = 0; i < 200; ++i) {
    const int64_t before = realtime_us();
    ASSERT_TRUE(tx->send(tf(can::make_frame(0x42, "00"))).ok());
    can::TimedFrame g;
    ASSERT_TRUE(receive_one(*rx, g));
    const int64_t after = realtime_us();
    // The kernel stamps the frame between our write and our read (SO_TIMESTAMP, CLOCK_REALTIME).
    EXPECT_GE(g.t_us, before) << i;
    EXPECT_LE(g.t_us, after) << i;
    EXPECT_GE(g.t_us, prev);
    prev = g.t_us;
    if (i % 50 == 0) {
      timespec ts{0, 2000000};  // 2 ms apart: the stamps must see it
      nanosleep(&ts, nullptr);
      const int64_t b2 = realtime_us();
      ASSERT_TRUE(tx->send(tf(can::make_frame(0x43, "00"))).ok());
      ASSERT_TRUE(receive_one(*rx, g));
      EXPECT_GE(g.t_us - prev, 2000);
      EXPECT_GE(g.t_us, b2);
      prev = g.t_us;
    }
  }
}

TEST(SocketCan, ErrorFramesFromTheBusAreReceivedAndClassified) {
  // vcan has no controller to raise errors; a peer injects one the way a CAN driver delivers it
  // (CAN_ERR_FLAG | CAN_ERR_CRTL, data[1] = CAN_ERR_CRTL_RX_WARNING) with can-utils cansend.
  auto rx = open("socketcan://vcan0"), quiet = open("socketcan://vcan0?err=0");
  ASSERT_TRUE(rx && quiet);
  ASSERT_EQ(0, std::system("cansend vcan0 20000004#0004000000000000"));
  can::TimedFrame g;
  ASSERT_TRUE(receive_one(*rx, g));
  EXPECT_TRUE(g.frame.error);
  EXPECT_EQ(g.frame.id, 0x004u) << "CAN_ERR_CRTL class bits, flags stripped";
  EXPECT_EQ(g.frame.len, 8);
  EXPECT_EQ(g.frame.data[1], 0x04);
  EXPECT_EQ(rx->counters().errors, 1u);
  EXPECT_EQ(quiet->receive(g, 300).code, can::Status::Code::kTimeout) << "err=0 must not deliver error frames";
  // Error frames cannot be sent by an application through the backend.
  can::Frame e;
  e.error = true;
  e.id = 0x004;
  e.len = 8;
  EXPECT_FALSE(rx->send(tf(e)).ok());
}

TEST(SocketCan, CanFdFramesRoundTripOnAnFdInterface) {
  auto tx = open("socketcan://vcan0?fd=1"), rx = open("socketcan://vcan0?fd=1"), classic_rx = open("socketcan://vcan0");
  ASSERT_TRUE(tx && rx && classic_rx);
  std::vector<can::Frame> frames;
  for (uint8_t len : {0, 1, 8, 12, 16, 20, 24, 32, 48, 64}) {
    can::Frame f;
    f.fd = true;
    f.brs = len % 16 == 0;
    f.esi = len == 12;
    f.extended = len > 20;
    f.id = f.extended ? 0x1ABCDE00u + len : 0x600u + len;
    f.len = len;
    for (int k = 0; k < len; ++k) f.data[k] = static_cast<uint8_t>(0xA0 ^ k);
    frames.push_back(f);
  }
  frames.push_back(can::make_frame(0x7FF, "0102030405060708"));  // classic on an FD socket
  for (const auto& f : frames) {
    const can::Status s = tx->send(tf(f));
    ASSERT_TRUE(s.ok()) << s.message;
  }
  for (const auto& f : frames) {
    can::TimedFrame g;
    ASSERT_TRUE(receive_one(*rx, g));
    EXPECT_EQ(g.frame, f) << "len " << int(f.len);
  }
  // A socket without fd=1 sees only the classic frame (the kernel filters FD frames out).
  can::TimedFrame g;
  ASSERT_TRUE(receive_one(*classic_rx, g));
  EXPECT_EQ(g.frame, frames.back());
  EXPECT_EQ(classic_rx->receive(g, 300).code, can::Status::Code::kTimeout);
  // Refused: an FD frame on a socket opened without fd=1, and on the classic-only vcan1.
  auto plain = open("socketcan://vcan0");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->send(tf(frames[3])).code, can::Status::Code::kInvalid);
  auto v1 = open("socketcan://vcan1?fd=1");
  ASSERT_TRUE(v1);
  EXPECT_FALSE(v1->send(tf(frames[3])).ok()) << "vcan1 has MTU 16: no CAN FD";
}

TEST(SocketCan, KernelDropsAreCountedExactlyWhenTheReaderIsTooSlow) {
  // Smallest receive buffer, nobody reading while 4000 frames arrive: the kernel drops frames
  // and reports them (SO_RXQ_OVFL); received + dropped must account for every frame sent.
  auto rx = open("socketcan://vcan0?rcvbuf=1");
  auto tx = open("socketcan://vcan0");
  ASSERT_TRUE(rx && tx);
  const int n = 4000;
  for (int i = 0; i < n; ++i) ASSERT_TRUE(tx->send(tf(can::make_frame(0x55, "0011223344556677"))).ok());
  uint64_t got = 0;
  can::TimedFrame g;
  while (rx->receive(g, 200).ok()) ++got;
  // The kernel attaches its drop count to the frames it queues (SO_RXQ_OVFL): drops after the
  // last queued frame become visible with the next one. One more frame carries the total.
  ASSERT_TRUE(tx->send(tf(can::make_frame(0x56, "FF"))).ok());
  ASSERT_TRUE(receive_one(*rx, g));
  EXPECT_EQ(g.frame.id, 0x56u);
  const auto c = rx->counters();
  EXPECT_GT(c.drops, 0u) << "a 1-byte buffer (kernel minimum) cannot hold 4000 frames";
  EXPECT_EQ(got + c.drops, static_cast<uint64_t>(n)) << "received " << got << " dropped " << c.drops;
}

TEST(SocketCan, OpenFailuresNameTheInterface) {
  std::string err;
  EXPECT_FALSE(can::open_transport("socketcan://nosuch0", err));
  EXPECT_NE(err.find("nosuch0"), std::string::npos) << err;
}

}  // namespace
