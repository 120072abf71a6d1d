// Fuzz target: the bench stimulus script parser (TOML) and the sim: URL query must reject any
// input with an error message, never crash. Corpus: tests/bench_tool/data/*.toml.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stimulus.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  auto s = netrec::bench::parse_stimulus(text, "fuzz.toml", error);
  if (s) {
    // A parsed script is usable: generate its first samples (bounded).
    netrec::bench::StimulusGenerator g(*s, 0.0005, 0.475);
    for (int i = 0; i < 64 && !g.done(); ++i) g.next();
  } else if (error.empty()) {
    __builtin_trap();  // rejected without saying why
  }
  return 0;
}
