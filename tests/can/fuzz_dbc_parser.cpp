// Fuzz target: DBC text parser, then decoding a few frames with whatever database it accepted.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "netrec/can/dbc.h"

using namespace netrec::can;

static volatile double g_sink = 0;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string err;
  auto db = DbcDatabase::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.dbc", err);
  if (!db) {
    if (err.empty()) std::abort();  // a rejection always says why
    return 0;
  }
  std::vector<DecodedSignal> sig;
  for (const auto& m : db->messages()) {
    Frame f;
    f.id = m.id;
    f.extended = m.extended;
    f.len = m.dlc > 8 ? 8 : m.dlc;
    for (int i = 0; i < f.len; ++i) f.data[i] = static_cast<uint8_t>(0xA5 ^ i);
    const DbcMessage* got = nullptr;
    db->decode(f, got, sig);
    if (got != &m) std::abort();  // every parsed message is found by its own id
    for (const auto& s : sig) g_sink = g_sink + s.value;
  }
  return 0;
}
