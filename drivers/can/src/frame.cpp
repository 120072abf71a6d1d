#include "netrec/can/frame.h"

#include <cstdio>

namespace netrec::can {

bool is_valid_fd_len(uint8_t len) {
  if (len <= 8) return true;
  switch (len) {
    case 12: case 16: case 20: case 24: case 32: case 48: case 64: return true;
    default: return false;
  }
}

std::string validate(const Frame& f) {
  if (f.error) return f.id > kExtIdMask ? "error frame class bits exceed 29 bits" : "";
  if (f.extended ? f.id > kExtIdMask : f.id > kStdIdMask)
    return f.extended ? "extended id exceeds 29 bits" : "standard id exceeds 11 bits";
  if (f.fd) {
    if (f.remote) return "CAN FD frames have no remote request";
    if (!is_valid_fd_len(f.len)) return "invalid CAN FD length " + std::to_string(f.len);
  } else {
    if (f.len > kMaxClassicLen) return "classic CAN length " + std::to_string(f.len) + " > 8";
    if (f.brs || f.esi) return "BRS/ESI flags on a classic frame";
  }
  return "";
}

std::string format_id(const Frame& f) {
  // By hand, not snprintf: every CAN frame a run logs is formatted (~2500 per simulated second),
  // and printf's parsing was most of it. Upper-case, zero-padded, as candump prints it.
  static constexpr char kHex[] = "0123456789ABCDEF";
  const bool wide = f.error || f.extended;
  const uint32_t v = f.error ? ((f.id & kExtIdMask) | 0x20000000u) : f.extended ? (f.id & kExtIdMask) : (f.id & kStdIdMask);
  std::string s(wide ? 8 : 3, '0');
  uint32_t x = v;
  for (auto it = s.rbegin(); it != s.rend(); ++it, x >>= 4) *it = kHex[x & 0xF];
  return s;
}

static int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Frame make_frame(uint32_t id, std::string_view hex, bool extended) {
  Frame f;
  f.id = id;
  f.extended = extended || id > kStdIdMask;
  for (size_t i = 0; i + 1 < hex.size() && f.len < kMaxClassicLen; i += 2) {
    const int hi = hexval(hex[i]), lo = hexval(hex[i + 1]);
    if (hi < 0 || lo < 0) break;
    f.data[f.len++] = static_cast<uint8_t>(hi << 4 | lo);
  }
  return f;
}

}  // namespace netrec::can
