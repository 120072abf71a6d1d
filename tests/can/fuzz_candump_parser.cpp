// Fuzz target: candump -l parser (chunked feed must equal whole feed; format(parse(x)) must
// re-parse to the same frame).
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "netrec/can/candump.h"

using namespace netrec::can;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  std::vector<TimedFrame> whole, torn;
  uint64_t e1 = 0, e2 = 0;
  CandumpParser a([&](const TimedFrame& f, uint64_t) { whole.push_back(f); }, [&](const CandumpError&) { ++e1; });
  a.feed(in);
  const bool t1 = a.finish();
  CandumpParser b([&](const TimedFrame& f, uint64_t) { torn.push_back(f); }, [&](const CandumpError&) { ++e2; });
  const size_t step = size % 13 + 1;
  for (size_t i = 0; i < size; i += step) b.feed(in.substr(i, step));
  const bool t2 = b.finish();
  if (whole.size() != torn.size() || e1 != e2 || t1 != t2) std::abort();
  for (const auto& f : whole) {
    if (!validate(f.frame).empty()) std::abort();  // the parser only yields valid frames
    std::string why;
    auto again = parse_candump_line(format_candump_line(f), why);
    if (!again || !(again->frame == f.frame) || again->t_us != f.t_us) std::abort();
  }
  return 0;
}
