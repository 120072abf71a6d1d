// Appends events to an LCM log file that lcm-logplayer, lcm-logger's readers and our parser read.
//
// Durability contract ("a recorder never loses what it acknowledged"):
// - append() returns only after the whole event is in the kernel (one write(2) of header +
//   channel + data, retried on EINTR/short writes). A process killed after append() returned —
//   SIGTERM, SIGKILL, a crash — leaves the event on disk; at most the event being written when
//   the process died is cut short, and readers report it as truncated.
// - sync() additionally fdatasync()s, so acknowledged events survive a power loss; the policy
//   fsync_every_events does that automatically. close()/the destructor sync.
// - Group commit (policy group_commit, for lockstep runs): append() only queues the event, and
//   the events are acknowledged together when commit() returns (one write(2) for all of them).
//   A lockstep runner commits at the end of every controller tick: a killed run keeps every
//   tick before the one it was simulating, and the same seed reproduces that one bit for bit.
//   One write(2) per ~300 events instead of one per event: the per-event system call was 15-20 %
//   of the whole lockstep loop (docs/PERFORMANCE.md, "HIL runner"). sync() and close() commit
//   first.
// - Write-behind (policy write_behind, with group commit): commit() hands the queued events to
//   that thread (write_behind.h) instead of writing them, and they are acknowledged when its
//   drain() returns; sync() and close() drain it before fdatasync(). A write error is thrown by
//   the next commit(), sync() or close().
// Event numbers are assigned 0, 1, 2 ... in append order (as lcm-logger does).
// Not thread-safe: one writer per file, driven by one thread (write-behind: the writes run on
// the WriteBehind's thread, everything else on the caller's).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace netrec::lcmlog {

class WriteBehind;

struct LcmLogWriterPolicy {
  // 0 = fdatasync only on sync()/close(); N = also after every N events.
  uint64_t fsync_every_events = 0;
  // Queue events until commit() (see above); false: every append() is its own commit.
  bool group_commit = false;
  // With group_commit: the thread that writes each commit (it must outlive the writer); null:
  // commit() writes before it returns.
  WriteBehind* write_behind = nullptr;
};

class LcmLogWriter {
 public:
  // Creates/truncates `path`. Throws std::runtime_error naming the path on failure.
  explicit LcmLogWriter(const std::string& path, LcmLogWriterPolicy policy = {});
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;

  // Writes one event (queues it, with group_commit); returns its event number. Throws
  // std::runtime_error on an I/O error.
  int64_t append(const std::string& channel, std::span<const uint8_t> data, int64_t timestamp_us);
  // Writes the queued events (group_commit); they are acknowledged when it returns.
  void commit();
  void sync();
  void close();
  uint64_t events_written() const { return static_cast<uint64_t>(next_event_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  LcmLogWriterPolicy policy_;
  int fd_ = -1;
  int64_t next_event_ = 0;
  uint64_t since_sync_ = 0;
  std::uint64_t committed_bytes_ = 0;  // the file's length once every commit so far is written
  std::vector<uint8_t> pending_;       // encoded events not yet written
};

}  // namespace netrec::lcmlog
