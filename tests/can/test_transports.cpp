// Transports behind the one interface: in-process bus, candump log reader/writer, url factory,
// and SocketCAN's clean failure on a kernel without AF_CAN.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <thread>

#include "netrec/can/open.h"
#include "netrec/can/socketcan.h"

using namespace netrec::can;
namespace fs = std::filesystem;

TEST(Inproc, DeliversToOthersInOrderWithSenderTime) {
  std::string err;
  auto a = open_transport("inproc://t1", err);
  auto b = open_transport("inproc://t1", err);
  auto c = open_transport("inproc://t1", err);
  auto other = open_transport("inproc://t2", err);
  ASSERT_TRUE(a && b && c && other) << err;
  for (int i = 0; i < 100; ++i) {
    TimedFrame f;
    f.frame = make_frame(0x100 + static_cast<uint32_t>(i), "01");
    f.t_us = 1000 * i;
    ASSERT_TRUE(a->send(f).ok());
  }
  TimedFrame r;
  for (auto* t : {b.get(), c.get()})
    for (int i = 0; i < 100; ++i) {
      ASSERT_TRUE(t->receive(r, 0).ok());
      EXPECT_EQ(r.frame.id, 0x100u + static_cast<uint32_t>(i));
      EXPECT_EQ(r.t_us, 1000 * i);
      EXPECT_EQ(r.iface, "inproc:t1");
    }
  EXPECT_EQ(a->receive(r, 0).code, Status::Code::kTimeout);      // not its own frames
  EXPECT_EQ(other->receive(r, 0).code, Status::Code::kTimeout);  // another bus
  EXPECT_EQ(a->counters().sent, 100u);
  EXPECT_EQ(b->counters().received, 100u);
}

TEST(Inproc, BoundedQueueCountsDrops) {
  std::string err;
  auto a = open_transport("inproc://bounded", err);
  auto b = open_transport("inproc://bounded?queue=10", err);
  ASSERT_TRUE(a && b) << err;
  TimedFrame f;
  f.frame = make_frame(1, "");
  for (int i = 0; i < 25; ++i) a->send(f);
  EXPECT_EQ(b->counters().drops, 15u);
  Frame bad;
  bad.id = 0x800;  // > 11 bits without extended
  EXPECT_EQ(a->send(TimedFrame{bad, 0, ""}).code, Status::Code::kInvalid);
}

TEST(Inproc, BlockingReceiveWakesOnSend) {
  std::string err;
  auto a = open_transport("inproc://threads", err);
  auto b = open_transport("inproc://threads", err);
  std::thread t([&] {
    TimedFrame f;
    f.frame = make_frame(7, "07");
    a->send(f);
  });
  TimedFrame r;
  EXPECT_TRUE(b->receive(r, -1).ok());
  EXPECT_EQ(r.frame.id, 7u);
  t.join();
}

TEST(CandumpTransport, WriteThenReplay) {
  const fs::path p = fs::temp_directory_path() / ("netrec_tr_" + std::to_string(::getpid()) + ".log");
  std::string err;
  {
    auto w = open_transport("candump:" + p.string() + "?mode=write&iface=vcan3", err);
    ASSERT_TRUE(w) << err;
    TimedFrame f;
    for (int i = 0; i < 10; ++i) {
      f.frame = make_frame(0x18FEF100u + static_cast<uint32_t>(i), "DEADBEEF", true);
      f.t_us = 1'700'000'000'000'000 + i;
      ASSERT_TRUE(w->send(f).ok());
    }
    EXPECT_EQ(w->receive(f, 0).code, Status::Code::kUnsupported);
    f.t_us = -1;
    EXPECT_EQ(w->send(f).code, Status::Code::kInvalid);
  }
  {  // append a broken line: skipped and counted, not fatal
    std::ofstream o(p, std::ios::app);
    o << "(1700000000.000099) vcan3 XYZ#00\n";
  }
  auto r = open_transport("candump:" + p.string(), err);
  ASSERT_TRUE(r) << err;
  TimedFrame f;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(r->receive(f, 0).ok()) << i;
    EXPECT_EQ(f.frame.id, 0x18FEF100u + static_cast<uint32_t>(i));
    EXPECT_EQ(f.t_us, 1'700'000'000'000'000 + i);
    EXPECT_EQ(f.iface, "vcan3");
  }
  EXPECT_EQ(r->receive(f, 0).code, Status::Code::kEndOfStream);
  EXPECT_EQ(r->counters().errors, 1u);
  EXPECT_EQ(r->send(f).code, Status::Code::kUnsupported);
  fs::remove(p);
}

TEST(OpenTransport, ClearErrorsForBadUrls) {
  std::string err;
  EXPECT_FALSE(open_transport("serial:///dev/ttyS0", err));
  EXPECT_NE(err.find("unknown scheme"), std::string::npos);
  EXPECT_FALSE(open_transport("candump:", err));
  EXPECT_NE(err.find("missing file"), std::string::npos);
  EXPECT_FALSE(open_transport("candump:/nonexistent/x.log", err));
  EXPECT_NE(err.find("cannot open"), std::string::npos);
  EXPECT_FALSE(open_transport("candump:x.log?mode=append", err));
  EXPECT_FALSE(open_transport("inproc://x?queue=0", err));
  EXPECT_FALSE(open_transport("socketcan://can0?bogus=1", err));
  EXPECT_NE(err.find("bogus"), std::string::npos);
  EXPECT_FALSE(open_transport("socketcan://can0?filter=12G:7FF", err));
  EXPECT_NE(err.find("filter"), std::string::npos);
  EXPECT_FALSE(open_transport("socketcan://averyveryverylongname0", err));
  EXPECT_NE(err.find("interface name"), std::string::npos);
}

TEST(SocketCan, FailsCleanlyWithoutAfCan) {
  const int s = ::socket(PF_CAN, SOCK_RAW, 1);
  if (s >= 0) {
    ::close(s);
    GTEST_SKIP() << "this kernel has AF_CAN: the vm-labelled tests cover SocketCAN";
  }
  std::string err;
  auto t = open_transport("socketcan://vcan0?filter=100:7F0,18FEF100:1FFFFFFF&fd=1", err);
  EXPECT_FALSE(t);
  EXPECT_NE(err.find("socketcan://vcan0"), std::string::npos) << err;
  EXPECT_NE(err.find("errno 97"), std::string::npos) << err;
  EXPECT_NE(err.find("no AF_CAN"), std::string::npos) << err;
}
