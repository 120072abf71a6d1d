// The write-behind thread of the lockstep recorders (netrec/lcmlog/write_behind.h): jobs in post
// order on one thread, handed over per flush(), a bounded queue, an error that stops the queue and reaches the caller
// once, and an LCM log written behind that is byte for byte the one written in line, acknowledged
// at drain() (SIGKILL right after keeps it), with a write error that names the file.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <future>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "netrec/lcmlog/lcm_log_parser.h"
#include "netrec/lcmlog/lcm_log_writer.h"
#include "netrec/lcmlog/write_behind.h"

#include "lcmlog_test_util.h"

namespace fs = std::filesystem;
using namespace netrec::lcmlog;
using namespace netrec::lcmlog::test_util;

namespace {
// Ticks of a lockstep-like run: a varying number of events per tick, then a commit.
void write_ticks(LcmLogWriter& w, int ticks) {
  int64_t t = 0;
  for (int tick = 0; tick < ticks; ++tick) {
    for (int i = 0; i < 1 + tick % 9; ++i) w.append(i % 2 ? "SETPOINT_MR1" : "TENSION", payload(tick + i), t++);
    w.commit();
  }
}
}  // namespace

TEST(WriteBehind, RunsJobsInPostOrderOnOneOtherThread) {
  std::vector<int> order;  // touched by the jobs only, until drain()
  std::vector<std::thread::id> ran_on;
  {
    WriteBehind wb(3);
    for (int i = 0; i < 500; ++i) {
      wb.post([&order, &ran_on, i] {
        order.push_back(i);
        ran_on.push_back(std::this_thread::get_id());
      });
      if (i % 7 == 0) wb.flush();  // units of 1 to 7 jobs
    }
    wb.drain();
    ASSERT_EQ(order.size(), 500u);
  }
  for (int i = 0; i < 500; ++i) EXPECT_EQ(order[static_cast<size_t>(i)], i);
  for (const auto id : ran_on) {
    EXPECT_EQ(id, ran_on.front());
    EXPECT_NE(id, std::this_thread::get_id());
  }
}

// max_queued_units bounds the memory: with the thread held in a unit and two units waiting, a
// third flush() must wait until the thread moves on; a job only staged does not run.
TEST(WriteBehind, FlushWaitsWhileTheQueueIsFull) {
  WriteBehind wb(2);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> started;
  std::atomic<bool> staged_ran{false};
  wb.post([released, &started] {
    started.set_value();
    released.wait();
  });
  wb.flush();
  started.get_future().wait();  // the thread holds unit 0; the queue is empty
  for (int i = 0; i < 2; ++i) {
    wb.post([] {});
    wb.flush();
  }  // queue full (2)
  std::atomic<bool> third_flushed{false};
  std::thread flusher([&] {
    wb.post([&staged_ran] { staged_ran = true; });
    wb.flush();
    third_flushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(third_flushed.load()) << "flush() did not wait for room in a full queue";
  release.set_value();
  flusher.join();
  EXPECT_TRUE(third_flushed.load());
  wb.drain();
  EXPECT_TRUE(staged_ran.load());
  std::atomic<bool> never_flushed{false};
  wb.post([&never_flushed] { never_flushed = true; });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(never_flushed.load()) << "a staged job ran before flush()";
  wb.drain();
  EXPECT_TRUE(never_flushed.load());
}

// A failed job stops the queue (later jobs dropped: a file written by jobs stays a prefix) and
// its error reaches the caller once, from the next drain() or post().
TEST(WriteBehind, AnErrorStopsTheQueueAndReachesTheCallerOnce) {
  std::vector<std::string> done;
  WriteBehind wb(4);
  wb.post([&] { done.push_back("a"); });
  wb.flush();
  wb.post([] { throw std::runtime_error("disk on fire"); });
  wb.post([&] { done.push_back("b"); });  // the same unit, after the failure
  wb.flush();
  wb.post([&] { done.push_back("c"); });
  try {
    wb.drain();
    FAIL() << "drain() did not throw the job's error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk on fire");
  }
  EXPECT_NO_THROW(wb.drain());  // once
  wb.post([&] { done.push_back("d"); });
  wb.drain();
  EXPECT_EQ(done, std::vector<std::string>{"a"});
}

// busy_s() is the jobs' CPU time on the thread: a job that burns 20 ms of its own CPU time shows.
TEST(WriteBehind, BusyIsTheJobsCpuTime) {
  WriteBehind wb;
  EXPECT_EQ(wb.busy_s(), 0.0);
  wb.post([] {
    timespec t0{}, t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    do clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    while ((t.tv_sec - t0.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec - t0.tv_nsec) < 20e6);
  });
  wb.drain();
  EXPECT_GE(wb.busy_s(), 0.020);
}

TEST(WriteBehind, LcmLogWrittenBehindIsTheOneWrittenInLine) {
  const auto inline_path = temp_path("inline.lcmlog"), behind_path = temp_path("behind.lcmlog");
  {
    LcmLogWriter w(inline_path.string(), {.group_commit = true});
    write_ticks(w, 300);
  }
  {
    WriteBehind wb;
    LcmLogWriter w(behind_path.string(), {.group_commit = true, .write_behind = &wb});
    write_ticks(w, 300);
    wb.drain();  // acknowledged: in the file before close()
    const auto f = read_lcm_log(behind_path.string());
    std::size_t events = 0;
    for (int tick = 0; tick < 300; ++tick) events += static_cast<std::size_t>(1 + tick % 9);
    EXPECT_EQ(f.events.size(), events);
    EXPECT_FALSE(f.stats.truncated);
  }
  const auto a = slurp(inline_path), b = slurp(behind_path);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the log written behind differs from the one written in line";
  EXPECT_EQ(read_lcm_log(behind_path.string()).events.size(), read_lcm_log(inline_path.string()).events.size());
}

// Acknowledged at drain(): a child drains after every 10th tick and reports it, then is
// SIGKILLed; the file holds every event of the acknowledged ticks, whole.
TEST(WriteBehind, DrainedTicksSurviveSigkill) {
  const auto p = temp_path("killed.lcmlog");
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipefd[0]);
    auto* wb = new WriteBehind(8);  // never destroyed: the child is killed
    auto* w = new LcmLogWriter(p.string(), {.group_commit = true, .write_behind = wb});
    int64_t t = 0;
    for (int tick = 1; tick <= 50; ++tick) {
      for (int i = 0; i < 7; ++i) w->append("CH", payload(i), t++);
      w->commit();
      wb->flush();
      if (tick % 10 == 0) {
        // A slow disk: the thread is still busy when drain() is called, so only a drain that
        // waits acknowledges the tick's events.
        wb->post([] { std::this_thread::sleep_for(std::chrono::milliseconds(100)); });
        wb->flush();
        w->append("CH", payload(9), t++);
        w->commit();
        wb->drain();
        const char c = 'd';
        if (::write(pipefd[1], &c, 1) != 1) ::_exit(3);
      }
    }
    const char q = 'q';
    if (::write(pipefd[1], &q, 1) != 1) ::_exit(3);
    ::pause();
    ::_exit(0);
  }
  ::close(pipefd[1]);
  std::string acks;
  char c = 0;
  while (::read(pipefd[0], &c, 1) == 1 && c != 'q') acks += c;
  ::kill(child, SIGKILL);
  int st = 0;
  ::waitpid(child, &st, 0);
  ::close(pipefd[0]);
  ASSERT_TRUE(WIFSIGNALED(st));
  ASSERT_EQ(acks, "ddddd");
  const auto f = read_lcm_log(p.string());
  EXPECT_EQ(f.events.size(), 355u);  // the last drain acknowledged all 50 ticks (7 events + 1 per drain)
  EXPECT_FALSE(f.stats.truncated);
  for (std::size_t i = 0; i < f.events.size(); ++i) EXPECT_EQ(f.events[i].event_number, static_cast<int64_t>(i));
}

// /dev/full fails every write(2) with ENOSPC: the error names the file and the events, and the
// caller sees it from close() (which drains), not a silent short log.
TEST(WriteBehind, AWriteErrorNamesTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  WriteBehind wb;
  LcmLogWriter w("/dev/full", {.group_commit = true, .write_behind = &wb});
  w.append("CH", payload(1), 1);
  w.commit();  // posted: the error comes later
  try {
    w.close();
    FAIL() << "close() did not report the failed write";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/dev/full: write failed (events up to 1)"), std::string::npos) << what;
    EXPECT_NE(what.find("No space left"), std::string::npos) << what;
  }
}
