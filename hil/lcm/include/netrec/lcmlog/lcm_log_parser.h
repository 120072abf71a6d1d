// Streaming parser of LCM log bytes: a pure class fed with chunks of any size, no I/O.
//
// Inputs: bytes in file order through feed(); finish() at end of input.
// Outputs: whole events (returned by feed/finish, in order); diagnostics in stats().
// Corruption handling: a header whose sync word, channel length or data length is implausible
// is skipped byte by byte until the next sync word (resync); each skip is counted and the first
// offsets are kept. An event cut off by the end of input is reported as `truncated` (the usual
// state of a log whose writer was killed), never returned.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "netrec/lcmlog/lcm_log_event.h"

namespace netrec::lcmlog {

struct LcmLogParseStats {
  uint64_t events = 0;
  uint64_t bytes_consumed = 0;
  // Bytes skipped while hunting for a sync word (garbage, corrupt headers).
  uint64_t skipped_bytes = 0;
  uint64_t resyncs = 0;
  // True when the input ended inside an event; truncated_offset is where that event started.
  bool truncated = false;
  uint64_t truncated_offset = 0;
  // Human-readable descriptions "offset N: reason" of the first few problems.
  std::vector<std::string> error_samples;
};

class LcmLogParser {
 public:
  // Appends every event completed by `bytes` to `out`.
  void feed(std::span<const uint8_t> bytes, std::vector<LcmLogEvent>& out);
  // Marks end of input: anything left buffered is a truncated event or trailing garbage.
  void finish();
  const LcmLogParseStats& stats() const { return stats_; }

 private:
  void note_error(uint64_t offset, const std::string& what);
  std::vector<uint8_t> buf_;
  size_t pos_ = 0;            // parse position in buf_
  uint64_t buf_offset_ = 0;   // file offset of buf_[0]
  bool skipping_ = false;     // inside a resync run (counted once per run)
  LcmLogParseStats stats_;
};

// Reads a whole file. Throws std::runtime_error naming the path when it cannot be opened.
struct LcmLogFile {
  std::vector<LcmLogEvent> events;
  LcmLogParseStats stats;
};
LcmLogFile read_lcm_log(const std::string& path);

}  // namespace netrec::lcmlog
