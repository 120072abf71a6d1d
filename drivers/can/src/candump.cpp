#include "netrec/can/candump.h"

#include <cstdio>
#include <fstream>

namespace netrec::can {
namespace {

constexpr uint32_t kErrFlag = 0x20000000u;

int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string col(const char* what, size_t column) {
  return std::string(what) + " at column " + std::to_string(column + 1);
}

// Parses the frame token (after the interface), can-utils parse_canframe() semantics.
bool parse_frame_token(std::string_view s, size_t base, Frame& f, std::string& reason) {
  const size_t hash = s.find('#');
  if (hash == std::string_view::npos) {
    reason = col("missing '#' in frame", base);
    return false;
  }
  if (hash != 3 && hash != 8) {
    reason = col("id must have 3 (standard) or 8 (extended) hex digits", base);
    return false;
  }
  uint32_t id = 0;
  for (size_t i = 0; i < hash; ++i) {
    const int v = hexval(s[i]);
    if (v < 0) {
      reason = col("bad hex digit in id", base + i);
      return false;
    }
    id = id << 4 | static_cast<uint32_t>(v);
  }
  if (hash == 3) {
    if (id > kStdIdMask) {
      reason = col("standard id exceeds 0x7FF", base);
      return false;
    }
    f.id = id;
  } else {
    if (id & kErrFlag) {
      f.error = true;
      f.id = id & ~kErrFlag & kExtIdMask;
    } else {
      f.extended = true;
      f.id = id & kExtIdMask;
    }
    if (id & 0xC0000000u) {  // EFF/RTR flag bits are never written into the id field
      reason = col("id has flag bits above 29 bits", base);
      return false;
    }
  }
  size_t i = hash + 1;
  size_t max_len = kMaxClassicLen;
  if (i < s.size() && s[i] == '#') {  // CAN FD: '##' + flags nibble
    ++i;
    if (i >= s.size()) {
      reason = col("missing CAN FD flags digit", base + i);
      return false;
    }
    const int fl = hexval(s[i]);
    if (fl < 0) {
      reason = col("bad CAN FD flags digit", base + i);
      return false;
    }
    f.fd = true;
    f.brs = (fl & 1) != 0;
    f.esi = (fl & 2) != 0;
    max_len = kMaxFdLen;
    ++i;
  } else if (i < s.size() && (s[i] == 'R' || s[i] == 'r')) {
    f.remote = true;
    ++i;
    if (i < s.size()) {
      const int d = hexval(s[i]);
      if (d < 0 || d > 8 || i + 1 != s.size()) {
        reason = col("bad remote frame DLC", base + i);
        return false;
      }
      f.len = static_cast<uint8_t>(d);
    }
    return true;
  }
  while (i < s.size()) {
    if (s[i] == '.') {
      ++i;
      continue;
    }
    if (s[i] == '_' && !f.fd) {  // len8_dlc suffix: 8 data bytes then _<dlc 9..F>
      if (f.len != 8 || i + 2 != s.size() || hexval(s[i + 1]) < 9) {
        reason = col("bad '_' DLC suffix", base + i);
        return false;
      }
      return true;  // the raw DLC > 8 is not kept: payload is 8 bytes
    }
    if (i + 1 >= s.size()) {
      reason = col("odd number of hex digits in data", base + i);
      return false;
    }
    const int hi = hexval(s[i]), lo = hexval(s[i + 1]);
    if (hi < 0 || lo < 0) {
      reason = col("bad hex digit in data", base + i + (hi < 0 ? 0 : 1));
      return false;
    }
    if (f.len >= max_len) {
      reason = col(f.fd ? "more than 64 data bytes" : "more than 8 data bytes in a classic frame", base + i);
      return false;
    }
    f.data[f.len++] = static_cast<uint8_t>(hi << 4 | lo);
    i += 2;
  }
  if (f.fd && !is_valid_fd_len(f.len)) {
    reason = "invalid CAN FD length " + std::to_string(f.len);
    return false;
  }
  return true;
}

}  // namespace

std::optional<TimedFrame> parse_candump_line(std::string_view line, std::string& reason) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  if (i >= line.size() || line[i] != '(') {
    reason = col("expected '(' starting the timestamp", i);
    return std::nullopt;
  }
  ++i;
  uint64_t sec = 0, usec = 0;
  size_t nd = 0;
  for (; i < line.size() && line[i] >= '0' && line[i] <= '9'; ++i, ++nd) {
    if (nd >= 12) {
      reason = col("timestamp seconds too long", i);
      return std::nullopt;
    }
    sec = sec * 10 + static_cast<uint64_t>(line[i] - '0');
  }
  if (nd == 0 || i >= line.size() || line[i] != '.') {
    reason = col("expected seconds '.' microseconds in the timestamp", i);
    return std::nullopt;
  }
  ++i;
  nd = 0;
  for (; i < line.size() && line[i] >= '0' && line[i] <= '9'; ++i, ++nd)
    usec = usec * 10 + static_cast<uint64_t>(line[i] - '0');
  if (nd != 6) {
    reason = col("timestamp fraction must have 6 digits (microseconds)", i);
    return std::nullopt;
  }
  if (i >= line.size() || line[i] != ')') {
    reason = col("expected ')' closing the timestamp", i);
    return std::nullopt;
  }
  ++i;
  TimedFrame out;
  out.t_us = static_cast<int64_t>(sec * 1000000ull + usec);
  size_t j = i;
  while (j < line.size() && is_space(line[j])) ++j;
  if (j == i || j >= line.size()) {
    reason = col("expected the interface name", j);
    return std::nullopt;
  }
  size_t k = j;
  while (k < line.size() && !is_space(line[k])) ++k;
  out.iface = std::string(line.substr(j, k - j));
  size_t m = k;
  while (m < line.size() && is_space(line[m])) ++m;
  if (m >= line.size()) {
    reason = col("expected the frame after the interface", m);
    return std::nullopt;
  }
  size_t e = m;
  while (e < line.size() && !is_space(line[e])) ++e;
  if (!parse_frame_token(line.substr(m, e - m), m, out.frame, reason)) return std::nullopt;
  // Optional direction marker written by `candump -x` ("T"/"R"); nothing else may follow.
  size_t r = e;
  while (r < line.size() && is_space(line[r])) ++r;
  if (r < line.size()) {
    const std::string_view rest = line.substr(r);
    if (!(rest == "T" || rest == "R")) {
      reason = col("unexpected text after the frame", r);
      return std::nullopt;
    }
  }
  return out;
}

namespace {
// v in decimal, zero-padded to at least `width` digits (printf's "%0*llu").
void append_zero_padded(std::string& s, uint64_t v, int width) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  for (int i = n; i < width; ++i) s += '0';
  while (n > 0) s += digits[--n];
}
}  // namespace

std::string format_candump_line(const TimedFrame& tf) {
  const Frame& f = tf.frame;
  const int64_t t = tf.t_us < 0 ? 0 : tf.t_us;
  std::string s;
  s.reserve(40 + 2 * static_cast<std::size_t>(f.len));  // one allocation for the whole line
  // "(%010lld.%06lld) " by hand: printf's parsing was most of the cost of a run's CAN log.
  s += '(';
  append_zero_padded(s, static_cast<uint64_t>(t / 1000000), 10);
  s += '.';
  append_zero_padded(s, static_cast<uint64_t>(t % 1000000), 6);
  s += ") ";
  s += tf.iface.empty() ? "can0" : tf.iface;
  s += ' ';
  s += format_id(f);
  s += '#';
  static const char* hex = "0123456789ABCDEF";
  if (f.fd) {
    // Flags nibble as candump writes it: since Linux 6.0 the kernel sets CANFD_FDF (0x4) on
    // every CAN FD frame it delivers and can-utils prints the flags as received, so a BRS frame
    // is "##5". The reader accepts any nibble (older logs say "##1").
    s += '#';
    s += hex[4 | (f.brs ? 1 : 0) | (f.esi ? 2 : 0)];
  } else if (f.remote) {
    s += 'R';
    if (f.len > 0 && f.len <= 8) s += hex[f.len];
    return s;
  }
  const uint8_t n = f.len > kMaxFdLen ? kMaxFdLen : f.len;
  for (uint8_t i = 0; i < n; ++i) {
    s += hex[f.data[i] >> 4];
    s += hex[f.data[i] & 0xF];
  }
  return s;
}

CandumpParser::CandumpParser(FrameFn on_frame, ErrorFn on_error)
    : on_frame_(std::move(on_frame)), on_error_(std::move(on_error)) {}

void CandumpParser::handle_line(std::string_view line) {
  ++line_;
  if (overlong_) {
    ++errors_;
    if (on_error_) on_error_({line_, line_start_, "line longer than " + std::to_string(kMaxLine) + " bytes"});
    overlong_ = false;
    return;
  }
  std::string_view t = line;
  while (!t.empty() && (t.back() == '\r' || is_space(t.back()))) t.remove_suffix(1);
  if (t.empty()) return;  // blank lines are not records
  std::string reason;
  auto f = parse_candump_line(t, reason);
  if (f) {
    ++frames_;
    if (on_frame_) on_frame_(*f, line_);
  } else {
    ++errors_;
    if (on_error_) on_error_({line_, line_start_, reason});
  }
}

void CandumpParser::feed(std::string_view bytes) {
  while (!bytes.empty()) {
    const size_t nl = bytes.find('\n');
    const std::string_view chunk = bytes.substr(0, nl);
    if (!overlong_) {
      if (partial_.size() + chunk.size() > kMaxLine) {
        overlong_ = true;
        partial_.clear();
      } else {
        partial_.append(chunk);
      }
    }
    if (nl == std::string_view::npos) {
      offset_ += bytes.size();
      return;
    }
    offset_ += nl + 1;
    handle_line(partial_);
    partial_.clear();
    line_start_ = offset_;
    bytes.remove_prefix(nl + 1);
  }
}

bool CandumpParser::finish() {
  // A record is whole only when its newline was written: an unterminated last line is a
  // truncated record (a writer killed mid-line), neither counted as a frame nor as an error,
  // because a cut-off "123#DEADBE" would otherwise parse as a shorter, wrong frame.
  const bool truncated = !partial_.empty() || overlong_;
  partial_.clear();
  overlong_ = false;
  return truncated;
}

bool read_candump_file(const std::string& path, CandumpFile& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  out = CandumpFile{};
  CandumpParser p(
      [&](const TimedFrame& f, uint64_t line) {
        out.frames.push_back(f);
        out.frame_lines.push_back(line);
      },
      [&](const CandumpError& e) { out.errors.push_back(e); });
  std::string buf(1 << 16, '\0');
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    p.feed(std::string_view(buf.data(), static_cast<size_t>(in.gcount())));
  }
  if (in.bad()) {
    error = path + ": read error";
    return false;
  }
  out.truncated = p.finish();
  out.lines = p.lines();
  return true;
}

}  // namespace netrec::can
