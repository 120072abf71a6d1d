// candump -l log format (can-utils lib.c / log2asc / asc2log), one record per line:
//   (1626905042.645596) can1 0CF00400#507D8DD11200F48E      classic data, 8-digit id = extended
//   (0000000001.000000) can0 123#R  /  123#R4               remote frame (optional DLC digit)
//   (0000000001.000000) can0 123##3DEADBEEF                 CAN FD; digit = flags (1 BRS, 2 ESI)
//   (0000000001.000000) can0 20000080#0000000000000000      error frame: extended id with the
//                                                            CAN_ERR_FLAG bit (0x20000000) set
// The seconds field is %010lu and the fraction %06lu; data bytes are two upper-case hex digits
// (we accept lower case and the '.' separators candump -L never writes but cansend accepts).
// Classic frames with a DLC > 8 ("_" DLC suffix, can-utils 2021+) are parsed: 123#1122_A.
//
// CandumpParser is a pure feed(bytes) class: no I/O, no clock; it reassembles lines across
// arbitrary chunk boundaries and reports every malformed line with its line number and the
// reason. Writers format exactly what candump -l writes, so log2asc/log2long accept it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "netrec/can/frame.h"

namespace netrec::can {

struct CandumpError {
  uint64_t line = 0;      // 1-based line number in the stream
  uint64_t offset = 0;    // byte offset of the line start
  std::string reason;     // e.g. "bad hex digit in data at column 31"
};

// Parses one line (without the newline). Returns the frame or sets `reason`.
std::optional<TimedFrame> parse_candump_line(std::string_view line, std::string& reason);

// Formats one record exactly as `candump -l` does (no trailing newline).
std::string format_candump_line(const TimedFrame& f);

class CandumpParser {
 public:
  // Called for every good record / every malformed line, in stream order.
  using FrameFn = std::function<void(const TimedFrame&, uint64_t line)>;
  using ErrorFn = std::function<void(const CandumpError&)>;

  CandumpParser(FrameFn on_frame, ErrorFn on_error);

  // Feeds the next bytes of the stream (any chunking).
  void feed(std::string_view bytes);
  // End of stream: returns true when the stream ended inside a record (bytes after the last
  // newline: a truncated write); that partial record is dropped, not parsed.
  bool finish();

  uint64_t lines() const { return line_; }
  uint64_t frames() const { return frames_; }
  uint64_t errors() const { return errors_; }

  // Lines longer than this are errors (a candump FD line is < 200 chars); bounds memory on garbage.
  static constexpr size_t kMaxLine = 4096;

 private:
  void handle_line(std::string_view line);
  FrameFn on_frame_;
  ErrorFn on_error_;
  std::string partial_;
  bool overlong_ = false;
  uint64_t line_ = 0, offset_ = 0, line_start_ = 0, frames_ = 0, errors_ = 0;
};

// Reads a whole file. Returns false (and sets error) only when the file cannot be opened.
struct CandumpFile {
  std::vector<TimedFrame> frames;
  std::vector<uint64_t> frame_lines;
  std::vector<CandumpError> errors;
  bool truncated = false;
  uint64_t lines = 0;
};
bool read_candump_file(const std::string& path, CandumpFile& out, std::string& error);

}  // namespace netrec::can
