// Fuzz target: the LCM log parser must never crash, loop or over-read on arbitrary bytes, and
// whole-buffer and chunked feeding must agree.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "netrec/lcmlog/lcm_log_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using netrec::lcmlog::LcmLogEvent;
  using netrec::lcmlog::LcmLogParser;
  std::vector<LcmLogEvent> a, b;
  LcmLogParser whole;
  whole.feed(std::span<const uint8_t>(data, size), a);
  whole.finish();
  LcmLogParser chunked;
  const size_t step = size > 0 ? 1 + data[0] % 61 : 1;
  for (size_t off = 0; off < size; off += step) {
    chunked.feed(std::span<const uint8_t>(data + off, std::min(step, size - off)), b);
  }
  chunked.finish();
  if (a.size() != b.size() || whole.stats().skipped_bytes != chunked.stats().skipped_bytes) std::abort();
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].data != b[i].data || a[i].channel != b[i].channel || a[i].file_offset != b[i].file_offset) std::abort();
  }
  return 0;
}
