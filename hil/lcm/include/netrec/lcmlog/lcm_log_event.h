// One event of an LCM log file, and the on-disk format constants.
//
// Format (LCM's own, as written by lcm-logger and read by lcm-logplayer): every event is a
// 28-byte big-endian header  sync u32 0xEDA1DA01 | event number i64 | timestamp i64 (µs) |
// channel length u32 | data length u32  followed by the channel name (no NUL) and the data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace netrec::lcmlog {

inline constexpr uint32_t kSyncWord = 0xEDA1DA01u;
inline constexpr size_t kHeaderBytes = 28;
// LCM itself refuses channel names longer than 63 characters; a header claiming more is noise.
inline constexpr uint32_t kMaxChannelBytes = 255;
// Guards against a corrupt length swallowing the rest of the file as one event.
inline constexpr uint32_t kMaxDataBytes = 64u * 1024u * 1024u;

struct LcmLogEvent {
  int64_t event_number = 0;
  // Microseconds; lcm-logger writes wall time since the Unix epoch, netrec's lockstep runs
  // write simulation time (the message header's t_us) so logs are reproducible.
  int64_t timestamp_us = 0;
  std::string channel;
  std::vector<uint8_t> data;
  // Offset of the event's sync word in the file (diagnostics).
  uint64_t file_offset = 0;
};

}  // namespace netrec::lcmlog
