// Appends events to an LCM log file that lcm-logplayer, lcm-logger's readers and our parser read.
//
// Durability contract ("a recorder never loses what it acknowledged"):
// - append() returns only after the whole event is in the kernel (one write(2) of header +
//   channel + data, retried on EINTR/short writes). A process killed after append() returned —
//   SIGTERM, SIGKILL, a crash — leaves the event on disk; at most the event being written when
//   the process died is cut short, and readers report it as truncated.
// - sync() additionally fdatasync()s, so acknowledged events survive a power loss; the policy
//   fsync_every_events does that automatically. close()/the destructor sync.
// Event numbers are assigned 0, 1, 2 ... in append order (as lcm-logger does).
// Not thread-safe: one writer per file, driven by one thread.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace netrec::lcmlog {

struct LcmLogWriterPolicy {
  // 0 = fdatasync only on sync()/close(); N = also after every N events.
  uint64_t fsync_every_events = 0;
};

class LcmLogWriter {
 public:
  // Creates/truncates `path`. Throws std::runtime_error naming the path on failure.
  explicit LcmLogWriter(const std::string& path, LcmLogWriterPolicy policy = {});
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;

  // Writes one event; returns its event number. Throws std::runtime_error on an I/O error.
  int64_t append(const std::string& channel, std::span<const uint8_t> data, int64_t timestamp_us);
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
};

}  // namespace netrec::lcmlog
