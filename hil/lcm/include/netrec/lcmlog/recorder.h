// Recorder: writes every message seen on a bus to an LCM log (lcm-logger's job, in-process).
//
// Event timestamps: the message's t_us as the bus reports it — the sample time on an InprocBus
// (so lockstep logs are byte-reproducible) and the receive wall time on an LcmBus (as
// lcm-logger does). Durability is the writer's (see lcm_log_writer.h): every event the
// recorder has handed to the writer is in the kernel when on_message() returns, or, with a
// group-commit writer (lockstep runs), when the writer's commit() returns.
#pragma once

#include <map>
#include <string>

#include "netrec/lcmlog/lcm_log_writer.h"
#include "netrec/lcmlog/message_bus.h"

namespace netrec::lcmlog {

class Recorder {
 public:
  // Subscribes to `channel_regex` on `bus`; `writer` must outlive the recorder.
  Recorder(MessageBus& bus, LcmLogWriter& writer, const std::string& channel_regex = ".*");
  void on_message(const BusMessage& m);
  uint64_t events() const { return events_; }
  const std::map<std::string, uint64_t>& by_channel() const { return by_channel_; }

 private:
  LcmLogWriter& writer_;
  uint64_t events_ = 0;
  std::map<std::string, uint64_t> by_channel_;
};

}  // namespace netrec::lcmlog
