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
  char buf[16];
  if (f.error)
    std::snprintf(buf, sizeof buf, "%08X", static_cast<unsigned>((f.id & kExtIdMask) | 0x20000000u));
  else if (f.extended)
    std::snprintf(buf, sizeof buf, "%08X", static_cast<unsigned>(f.id & kExtIdMask));
  else
    std::snprintf(buf, sizeof buf, "%03X", static_cast<unsigned>(f.id & kStdIdMask));
  return buf;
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
