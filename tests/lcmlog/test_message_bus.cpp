// Message bus: in-process delivery order (deterministic), regex subscriptions, seeded loss,
// and the recorder writing what the bus carried.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "netrec/lcmlog/lcm_log_parser.h"
#include "netrec/lcmlog/message_bus.h"
#include "netrec/lcmlog/recorder.h"

using namespace netrec::lcmlog;

TEST(MessageBus, InprocDeliversInPublishOrderIncludingHandlerPublications) {
  InprocBus bus;
  std::vector<std::string> seen;
  bus.subscribe("A|B", [&](const BusMessage& m) {
    seen.push_back(m.channel + "@" + std::to_string(m.t_us));
    if (m.channel == "A") bus.publish("C", std::vector<uint8_t>{1}, m.t_us + 1);
  });
  bus.subscribe("C", [&](const BusMessage& m) { seen.push_back(m.channel + "@" + std::to_string(m.t_us)); });
  bus.publish("A", std::vector<uint8_t>{1}, 10);
  bus.publish("B", std::vector<uint8_t>{2}, 20);
  bus.publish("D", std::vector<uint8_t>{3}, 30);  // nobody listens
  EXPECT_TRUE(seen.empty());                       // nothing before dispatch
  EXPECT_EQ(bus.dispatch(0), 4);
  const std::vector<std::string> want = {"A@10", "B@20", "C@11"};
  EXPECT_EQ(seen, want);
  EXPECT_EQ(bus.dispatch(0), 0);
}

TEST(MessageBus, RegexIsAFullMatch) {
  InprocBus bus;
  int n = 0;
  bus.subscribe("STATE_.*", [&](const BusMessage&) { ++n; });
  for (const char* c : {"STATE_FW", "STATE_MR1", "XSTATE_FW", "STATE"}) bus.publish(c, std::vector<uint8_t>{}, 0);
  bus.dispatch(0);
  EXPECT_EQ(n, 2);
}

TEST(MessageBus, LossIsSeededAndOnlyOnMatchingChannels) {
  auto count = [](uint64_t seed) {
    InprocBus bus;
    LossyBus lossy(bus, 0.05, seed, "IN_.*");
    std::vector<int> got;
    bus.subscribe(".*", [&](const BusMessage& m) { got.push_back(m.data[0] + 256 * m.data[1]); });
    for (int i = 0; i < 20000; ++i) {
      const std::vector<uint8_t> d = {static_cast<uint8_t>(i & 0xFF), static_cast<uint8_t>(i >> 8)};
      lossy.publish(i % 2 ? "IN_X" : "OUT_X", d, i);
    }
    bus.dispatch(0);
    EXPECT_EQ(lossy.dropped() + lossy.passed(), 20000u);
    return std::make_pair(got, lossy.dropped());
  };
  const auto [a, da] = count(7);
  const auto [b, db] = count(7);
  const auto [c, dc] = count(8);
  EXPECT_EQ(a, b);  // same seed, same losses
  EXPECT_NE(a, c);
  EXPECT_NEAR(static_cast<double>(da) / 10000.0, 0.05, 0.01);  // 5 % of the 10000 IN_ messages
  size_t out_seen = 0;
  for (int v : a) out_seen += (v % 2 == 0);
  EXPECT_EQ(out_seen, 10000u);  // OUT_ channels never lose
}

TEST(MessageBus, RecorderWritesWhatTheBusCarried) {
  const auto p = std::filesystem::temp_directory_path() / ("netrec_bus_rec_" + std::to_string(::getpid()) + ".lcmlog");
  {
    InprocBus bus;
    LcmLogWriter w(p.string());
    Recorder rec(bus, w);
    for (int i = 0; i < 5; ++i) bus.publish("CH" + std::to_string(i % 2), std::vector<uint8_t>(static_cast<size_t>(i), 7), 1000 + i);
    bus.dispatch(0);
    EXPECT_EQ(rec.events(), 5u);
    EXPECT_EQ(rec.by_channel().at("CH0"), 3u);
  }
  const auto f = read_lcm_log(p.string());
  ASSERT_EQ(f.events.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(f.events[static_cast<size_t>(i)].timestamp_us, 1000 + i);
    EXPECT_EQ(f.events[static_cast<size_t>(i)].data.size(), static_cast<size_t>(i));
  }
}

TEST(MessageBus, BadLcmUrlIsReported) {
  EXPECT_THROW(open_bus("nosuchprovider://x"), std::runtime_error);
}
