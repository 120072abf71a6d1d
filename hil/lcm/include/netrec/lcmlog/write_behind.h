// A lockstep run's recording off the simulation's critical path: one thread that runs posted jobs
// (the recorders' writes, the flight-log bundle's encoding) one at a time, in post order.
//
// Why: in lockstep nothing waits for a record but the end of the run, yet writing them (write(2)
// per file and tick, the bundle's DataFlash/candump/telemetry encoding) was ~15 % of the loop
// (docs/PERFORMANCE.md, "Both targets met at the default 11×7"). The machine has a second core;
// the loop keeps the first.
//
// Contract:
// - One caller thread (the loop's) posts, flushes and drains. post() stages a job there without a
//   lock; flush() hands every staged job to the thread as one unit (one lock and one wake-up per
//   lockstep tick, not per file); drain() flushes too.
// - Jobs run one at a time, in the order posted, on the one thread, so state that only jobs touch
//   needs no lock, and a file written by jobs is byte-identical to one written in line.
// - flush() blocks while max_queued units are waiting: the queue's memory is bounded, and a killed
//   run loses at most the records of the units still queued (docs/HIL.md, "Replay of a killed run").
// - A job that throws stops the queue: every later job is dropped (a file stays a prefix of what
//   was posted, never a file with a hole) and the error is thrown again by the next flush() or
//   drain(), on the caller's thread.
// - drain() returns when every job posted before it has run: writes posted before it are then
//   acknowledged. The destructor drains (and swallows the error; call drain() to see it).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace netrec::lcmlog {

// The one write loop of the recorders: all of `bytes` to fd, retrying EINTR and short writes.
// Returns 0, or the errno of the failed write(2); `written` is how much reached the kernel.
int write_all(int fd, std::span<const uint8_t> bytes, std::size_t& written);

class WriteBehind;

// The one commit of a group-committing writer (LcmLogWriter, runner::AppendFile): its queued
// bytes go to `behind`'s thread whole (errors then come from its flush() / drain()), or, with no
// thread, to fd now, keeping what did not reach the kernel queued (never written twice) and
// throwing failure() + ": " + strerror. committed_bytes (the file's length once every commit is
// written) advances by what was handed over or written. failure() is called only for an error or a
// hand-over: a per-record commit builds no message.
void commit_queue(int fd, std::vector<uint8_t>& queue, std::uint64_t& committed_bytes, WriteBehind* behind,
                  const std::function<std::string()>& failure);

class WriteBehind {
 public:
  explicit WriteBehind(std::size_t max_queued_units = 8);
  ~WriteBehind();
  WriteBehind(const WriteBehind&) = delete;
  WriteBehind& operator=(const WriteBehind&) = delete;

  void post(std::function<void()> job);
  // The recorders' job (commit_queue): write `bytes` to fd, which has `offset_bytes` before them,
  // throwing `failure` + ": " + strerror on an error; each time the file passes a multiple of
  // kWritebackChunkBytes the kernel is told to start writing that chunk to disk, so the
  // fdatasync() at close waits for the last chunk only, not the whole run.
  void post_write(int fd, std::uint64_t offset_bytes, std::vector<uint8_t> bytes, std::string failure);
  static constexpr std::uint64_t kWritebackChunkBytes = 4u << 20;
  void flush();
  void drain();
  // CPU time the jobs took so far (s): the loop's work this thread took over.
  double busy_s() const;

 private:
  void run();
  void rethrow_locked(std::unique_lock<std::mutex>& lock);

  const std::size_t max_queued_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  using Unit = std::vector<std::function<void()>>;
  Unit staged_;            // the caller's, until flush()
  std::deque<Unit> queue_;
  bool running_job_ = false;
  bool stopping_ = false;
  std::exception_ptr error_;
  bool error_reported_ = false;
  double busy_s_ = 0.0;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace netrec::lcmlog
