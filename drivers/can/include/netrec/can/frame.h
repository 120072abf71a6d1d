// CAN frame value types shared by every transport, the candump log codec and the DBC codec.
//
// A Frame is a plain value (no heap): classic CAN (len <= 8) or CAN FD (len <= 64, one of the
// FD lengths), standard (11-bit) or extended (29-bit) id, remote request or SocketCAN error frame.
// A TimedFrame adds the receive/sample time in microseconds on the *source's* clock (kernel
// SO_TIMESTAMP for SocketCAN, the log's timestamp for candump files, the caller's simulation
// time for the in-process bus) and the interface name as candump writes it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace netrec::can {

inline constexpr uint32_t kStdIdMask = 0x7FFu;
inline constexpr uint32_t kExtIdMask = 0x1FFFFFFFu;
inline constexpr uint8_t kMaxClassicLen = 8;
inline constexpr uint8_t kMaxFdLen = 64;

struct Frame {
  uint32_t id = 0;        // 11 or 29 bits (no flag bits); for error frames the CAN_ERR_* class bits
  uint8_t len = 0;        // payload bytes; for a remote frame the requested DLC
  bool extended = false;  // 29-bit id
  bool remote = false;    // RTR (classic only)
  bool fd = false;        // CAN FD frame
  bool brs = false;       // FD bit-rate switch
  bool esi = false;       // FD error state indicator
  bool error = false;     // SocketCAN error frame (CAN_ERR_FLAG); data = error details
  std::array<uint8_t, kMaxFdLen> data{};

  // Only the first `len` data bytes take part in equality (remote frames: none).
  friend bool operator==(const Frame& a, const Frame& b) {
    if (a.id != b.id || a.len != b.len || a.extended != b.extended || a.remote != b.remote ||
        a.fd != b.fd || a.brs != b.brs || a.esi != b.esi || a.error != b.error)
      return false;
    if (a.remote) return true;
    for (uint8_t i = 0; i < a.len && i < kMaxFdLen; ++i)
      if (a.data[i] != b.data[i]) return false;
    return true;
  }
  friend bool operator!=(const Frame& a, const Frame& b) { return !(a == b); }
};

struct TimedFrame {
  Frame frame;
  int64_t t_us = 0;   // sample/receive time on the source's clock (see header comment)
  std::string iface;  // "can0", "vcan1", "inproc:bus"...; empty when unknown
};

// Valid CAN FD payload lengths are 0..8,12,16,20,24,32,48,64.
bool is_valid_fd_len(uint8_t len);
// Checks id range, len and flag combinations; returns an empty string or the reason.
std::string validate(const Frame& f);

// Id formatted as candump writes it: 3 hex digits (standard) or 8 (extended), upper case.
std::string format_id(const Frame& f);

// Convenience constructor for classic data frames (len clipped to 8).
Frame make_frame(uint32_t id, std::string_view bytes_hex_or_empty = {}, bool extended = false);

}  // namespace netrec::can
