// LCM log reader/writer against the real LCM library (liblcm's own lcm::LogFile) and a log
// written by LCM's example writer; truncation, garbage and kill-safety.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <functional>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "netrec/lcmlog/lcm_log_parser.h"
#include "netrec/lcmlog/lcm_log_writer.h"

#include "lcmlog_test_util.h"

namespace fs = std::filesystem;
using namespace netrec::lcmlog;
using namespace netrec::lcmlog::test_util;

TEST(LcmLog, ReadsLcmProjectExampleLog) {
  const char* root = std::getenv("NETREC_TEST_DATA");
  if (root == nullptr) GTEST_SKIP() << "NETREC_TEST_DATA not set";
  const fs::path p = fs::path(root) / "lcm/example.lcmlog";
  if (!fs::exists(p)) GTEST_SKIP() << "missing " << p;
  const auto f = read_lcm_log(p.string());
  ASSERT_EQ(f.events.size(), 10u);
  EXPECT_EQ(f.stats.skipped_bytes, 0u);
  EXPECT_FALSE(f.stats.truncated);
  for (size_t i = 0; i < f.events.size(); ++i) {
    EXPECT_EQ(f.events[i].event_number, static_cast<int64_t>(i));
    EXPECT_EQ(f.events[i].channel, "JOINT_TEST");
    // LCM fingerprint of pronto.joint_state_t (MANIFEST: 3e377b4cebc593a4) opens every message.
    ASSERT_GE(f.events[i].data.size(), 8u);
    const uint8_t fp[8] = {0x3e, 0x37, 0x7b, 0x4c, 0xeb, 0xc5, 0x93, 0xa4};
    EXPECT_TRUE(std::equal(fp, fp + 8, f.events[i].data.begin())) << "event " << i;
  }
  const double span_ms = (f.events.back().timestamp_us - f.events.front().timestamp_us) / 1000.0;
  EXPECT_NEAR(span_ms, 10.7, 0.1);
  // Our reader agrees with liblcm's reader on every event.
  lcm::LogFile ref(p.string(), "r");
  ASSERT_TRUE(ref.good());
  size_t n = 0;
  while (const lcm::LogEvent* e = ref.readNextEvent()) {
    ASSERT_LT(n, f.events.size());
    EXPECT_EQ(e->timestamp, f.events[n].timestamp_us);
    EXPECT_EQ(static_cast<size_t>(e->datalen), f.events[n].data.size());
    EXPECT_EQ(0, std::memcmp(e->data, f.events[n].data.data(), f.events[n].data.size()));
    ++n;
  }
  EXPECT_EQ(n, 10u);
}

TEST(LcmLog, WriterOutputIsReadByLiblcm) {
  const auto p = temp_path("ours.lcmlog");
  {
    LcmLogWriter w(p.string());
    for (int i = 0; i < 50; ++i) {
      const auto d = payload(i);
      EXPECT_EQ(w.append(i % 2 ? "SETPOINT_MR1" : "STATE_FW", d, 1000 * i + 7), i);
    }
  }
  lcm::LogFile ref(p.string(), "r");
  ASSERT_TRUE(ref.good());
  int n = 0;
  while (const lcm::LogEvent* e = ref.readNextEvent()) {
    const auto d = payload(n);
    EXPECT_EQ(e->eventnum, n);
    EXPECT_EQ(e->timestamp, 1000 * n + 7);
    EXPECT_EQ(e->channel, n % 2 ? "SETPOINT_MR1" : "STATE_FW");
    ASSERT_EQ(static_cast<size_t>(e->datalen), d.size());
    EXPECT_EQ(0, std::memcmp(e->data, d.data(), d.size()));
    ++n;
  }
  EXPECT_EQ(n, 50);
}

TEST(LcmLog, ReadsWhatLiblcmWrites) {
  const auto p = temp_path("theirs.lcmlog");
  {
    lcm::LogFile w(p.string(), "w");
    for (int i = 0; i < 20; ++i) {
      auto d = payload(i);
      lcm::LogEvent e;
      e.eventnum = i;
      e.timestamp = 5'000'000 + i;
      e.channel = "CH" + std::to_string(i);
      e.datalen = static_cast<int32_t>(d.size());
      e.data = d.data();
      ASSERT_EQ(w.writeEvent(&e), 0);
    }
  }
  const auto f = read_lcm_log(p.string());
  ASSERT_EQ(f.events.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(f.events[static_cast<size_t>(i)].channel, "CH" + std::to_string(i));
    EXPECT_EQ(f.events[static_cast<size_t>(i)].data, payload(i));
    EXPECT_EQ(f.events[static_cast<size_t>(i)].timestamp_us, 5'000'000 + i);
  }
}

TEST(LcmLog, EveryTruncationPointKeepsWholeEvents) {
  const auto p = temp_path("trunc.lcmlog");
  std::vector<size_t> ends;
  {
    LcmLogWriter w(p.string());
    for (int i = 0; i < 4; ++i) {
      w.append("CH", payload(i), i);
      w.sync();
      ends.push_back(fs::file_size(p));
    }
  }
  const auto bytes = slurp(p);
  for (size_t cut = 0; cut <= bytes.size(); ++cut) {
    LcmLogParser parser;
    std::vector<LcmLogEvent> ev;
    parser.feed(std::span<const uint8_t>(bytes.data(), cut), ev);
    parser.finish();
    size_t whole = 0;
    while (whole < ends.size() && ends[whole] <= cut) ++whole;
    ASSERT_EQ(ev.size(), whole) << "cut at " << cut;
    const bool at_boundary = cut == 0 || (whole > 0 && ends[whole - 1] == cut);
    EXPECT_EQ(parser.stats().truncated, !at_boundary)
        << "cut at " << cut;
  }
}

TEST(LcmLog, ResyncsAfterGarbageAndCorruptHeaders) {
  const auto p = temp_path("clean.lcmlog");
  {
    LcmLogWriter w(p.string());
    for (int i = 0; i < 3; ++i) w.append("CH", payload(i), i);
  }
  auto bytes = slurp(p);
  const size_t second = 28 + 2 + payload(0).size();
  std::vector<uint8_t> junk = {1, 2, 3, 0xED, 0xA1, 0xDA, 0x02, 9, 9};
  std::vector<uint8_t> corrupt(junk);
  corrupt.insert(corrupt.end(), bytes.begin(), bytes.begin() + static_cast<long>(second));
  // A second copy of event 1 whose channel length is absurd: must be skipped, not swallowed.
  std::vector<uint8_t> bad(bytes.begin() + static_cast<long>(second), bytes.end());
  bad[20] = 0xFF;
  corrupt.insert(corrupt.end(), bad.begin(), bad.begin() + 28);
  corrupt.insert(corrupt.end(), bytes.begin() + static_cast<long>(second), bytes.end());
  LcmLogParser parser;
  std::vector<LcmLogEvent> ev;
  parser.feed(corrupt, ev);
  parser.finish();
  ASSERT_EQ(ev.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ev[static_cast<size_t>(i)].data, payload(i));
  EXPECT_EQ(parser.stats().skipped_bytes, junk.size() + 28);
  EXPECT_EQ(parser.stats().resyncs, 2u);
  ASSERT_FALSE(parser.stats().error_samples.empty());
  EXPECT_NE(parser.stats().error_samples[0].find("offset 0"), std::string::npos);
  // Chunked feeding (1..13 bytes at a time) finds exactly the same events.
  for (size_t step = 1; step < 14; ++step) {
    LcmLogParser cp;
    std::vector<LcmLogEvent> ce;
    for (size_t off = 0; off < corrupt.size(); off += step) {
      cp.feed(std::span<const uint8_t>(corrupt.data() + off, std::min(step, corrupt.size() - off)), ce);
    }
    cp.finish();
    ASSERT_EQ(ce.size(), 3u) << "step " << step;
    EXPECT_EQ(ce[2].file_offset, ev[2].file_offset);
  }
}

namespace {

// A writer process that reports each acknowledgement as one byte on a pipe, then waits to be
// killed: the parent reads the bytes until the child's end closes or `until` arrives, SIGKILLs
// it and returns the bytes it read. The body returns non-zero on failure (the child's exit code);
// it must leave its writer open (allocated, never deleted), or its destructor commits and syncs.
std::string run_writer_then_sigkill(const std::function<int(int ack_fd)>& body, int& status) {
  int pipefd[2];
  if (::pipe(pipefd) != 0) return "pipe failed";
  const pid_t child = ::fork();
  if (child < 0) return "fork failed";
  if (child == 0) {
    ::close(pipefd[0]);
    const int rc = body(pipefd[1]);
    if (rc != 0) ::_exit(rc);
    const char done = 'q';
    if (::write(pipefd[1], &done, 1) != 1) ::_exit(3);
    ::pause();  // never closes or syncs: only the kernel has the data
    ::_exit(0);
  }
  ::close(pipefd[1]);
  std::string acks;
  char c = 0;
  while (::read(pipefd[0], &c, 1) == 1 && c != 'q') acks += c;
  if (c == 'q') acks += c;
  ::kill(child, SIGKILL);
  ::waitpid(child, &status, 0);
  ::close(pipefd[0]);
  return acks;
}

bool ack(int fd, char c) { return ::write(fd, &c, 1) == 1; }

}  // namespace

TEST(LcmLog, AcknowledgedEventsSurviveSigkill) {
  const auto p = temp_path("killed.lcmlog");
  int st = 0;
  const std::string acks = run_writer_then_sigkill(
      [&](int fd) {
        auto* w = new LcmLogWriter(p.string());  // never closed: the child is killed
        for (int i = 0; i < 100; ++i) {
          w->append("CH", payload(i % 5), i);
          if (!ack(fd, 'a')) return 3;  // acknowledge event i to the parent
        }
        return 0;
      },
      st);
  const auto f = read_lcm_log(p.string());
  const auto acked = static_cast<int>(std::count(acks.begin(), acks.end(), 'a'));
  EXPECT_EQ(static_cast<int>(f.events.size()), acked);
  EXPECT_EQ(acked, 100);
  EXPECT_FALSE(f.stats.truncated);
}

// Group commit (lockstep runs): events are acknowledged when commit() returns, not before. A
// child commits "ticks" of 7 events and reports each commit; SIGKILLed after the 10th with a
// part tick queued, the file holds exactly the 70 committed events, whole, and nothing queued.
TEST(LcmLog, GroupCommitAcknowledgesAtCommitAndSurvivesSigkill) {
  const auto p = temp_path("group.lcmlog");
  int st = 0;
  const std::string acks = run_writer_then_sigkill(
      [&](int fd) {
        auto* w = new LcmLogWriter(p.string(), {.group_commit = true});  // never closed: killed
        int64_t t = 0;
        for (int tick = 0; tick < 10; ++tick) {
          for (int i = 0; i < 7; ++i) w->append("CH", payload(i), t++);
          if (tick == 0 && fs::file_size(p) != 0) return 4;  // queued, not written
          w->commit();
          if (!ack(fd, 'c')) return 3;
        }
        for (int i = 0; i < 3; ++i) w->append("CH", payload(i), t++);  // queued, never committed
        return 0;
      },
      st);
  ASSERT_TRUE(WIFSIGNALED(st)) << "child exited with " << WEXITSTATUS(st) << " (4: the queue was written early)";
  EXPECT_EQ(acks, std::string(10, 'c') + "q");
  const auto f = read_lcm_log(p.string());
  ASSERT_EQ(f.events.size(), 70u);
  EXPECT_FALSE(f.stats.truncated);
  for (std::size_t i = 0; i < f.events.size(); ++i) {
    EXPECT_EQ(f.events[i].event_number, static_cast<int64_t>(i));
    EXPECT_EQ(f.events[i].timestamp_us, static_cast<int64_t>(i));
  }
}

TEST(LcmLog, ErrorsNameTheFile) {
  try {
    read_lcm_log("/nonexistent/x.lcmlog");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.lcmlog"), std::string::npos);
  }
  EXPECT_THROW(LcmLogWriter("/nonexistent/dir/y.lcmlog"), std::runtime_error);
}
