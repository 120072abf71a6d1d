// Fuzz target: the DataFlash parser and the vehicle extractor never crash on arbitrary bytes
// (FMT messages in the input redefine types, so the fuzzer also explores bogus formats), and
// whole-buffer and chunked feeding agree.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "netrec/dataflash/dataflash_parser.h"
#include "netrec/dataflash/dataflash_vehicle.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace netrec::dataflash;
  DataFlashParser whole;
  std::vector<Message> a;
  whole.feed(std::span<const uint8_t>(data, size), a);
  whole.finish();
  DataFlashParser chunked;
  std::vector<Message> b;
  const size_t half = size / 2;
  chunked.feed(std::span<const uint8_t>(data, half), b);
  chunked.feed(std::span<const uint8_t>(data + half, size - half), b);
  chunked.finish();
  if (a.size() != b.size()) std::abort();
  DataFlashVehicleExtractor ex(VehicleExtractConfig{});
  for (const auto& m : a) ex.push(m);
  (void)ex.take();
  return 0;
}
