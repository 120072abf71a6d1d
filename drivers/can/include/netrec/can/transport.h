// The ONE narrow interface every CAN transport implements (Drake-style live / log / mock):
//   - SocketCAN  (live, Linux raw socket)          url "socketcan://can0[?options]"
//   - candump -l log file (replay or record)       url "candump:FILE" / "candump:FILE?mode=write"
//   - in-process bus (lockstep sim / HIL / tests)   url "inproc://name"
// Code that sends or receives frames takes a Transport& and never knows which one it has; the
// choice is made in main() or configuration through open_transport(url) (see open.h).
//
// Threading: a Transport object is used by one thread at a time (the in-process bus itself is
// thread-safe, so two threads may each own a transport on the same bus).
// Errors: no exceptions cross this interface; calls return a Status whose message names the
// transport, file/line or errno.
#pragma once

#include <cstdint>
#include <string>

#include "netrec/can/frame.h"

namespace netrec::can {

struct Status {
  enum class Code {
    kOk = 0,
    kTimeout,      // receive: nothing arrived within the timeout (or poll found nothing)
    kEndOfStream,  // receive: a log reader reached the end of its file (or the bus was closed)
    kUnsupported,  // e.g. send() on a read-only log, socketcan on a kernel without AF_CAN
    kInvalid,      // the frame or the url/options are invalid
    kIo,           // OS error (errno text in message) or a malformed log record
  };
  Code code = Code::kOk;
  std::string message;  // empty when ok

  bool ok() const { return code == Code::kOk; }
  static Status Ok() { return {}; }
  static Status Error(Code c, std::string msg) { return Status{c, std::move(msg)}; }
};

class Transport {
 public:
  virtual ~Transport() = default;

  // Sends one frame. `f.t_us` is the sender's time: written to the log by the candump writer,
  // delivered as the receive time by the in-process bus, ignored by SocketCAN (the kernel
  // stamps it). `f.iface` is ignored (the transport knows its interface).
  virtual Status send(const TimedFrame& f) = 0;

  // Receives the next frame into `out`. timeout_ms = 0 polls, < 0 blocks. Log readers and the
  // in-process bus never block on wall time: they return kTimeout / kEndOfStream at once when
  // nothing is queued. Malformed log records are skipped and counted (see stats()), never fatal.
  virtual Status receive(TimedFrame& out, int timeout_ms) = 0;

  // A short human-readable description, e.g. "socketcan://can0", "candump:/tmp/x.log".
  virtual std::string describe() const = 0;

  // Counters since open (drops = frames the transport knows it lost: kernel rx queue overflow,
  // in-process queue overflow, malformed log records).
  struct Counters {
    uint64_t sent = 0;
    uint64_t received = 0;
    uint64_t drops = 0;
    uint64_t errors = 0;  // error frames received (SocketCAN) or records that failed to parse
  };
  virtual Counters counters() const = 0;
};

}  // namespace netrec::can
