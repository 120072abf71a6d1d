// Fuzz target: arbitrary frames through the DBC runtime decoder, the generated codec and the
// tension frontend (which must never crash and never report an invalid vector as valid with
// non-finite numbers). Input: [flags][id 4 bytes][len][data...], repeated.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "netrec/can/dbc.h"
#include "netrec/tension/frontend.h"

using namespace netrec;

namespace {
const can::DbcDatabase& db() {
  static const can::DbcDatabase d = [] {
    std::string err;
    auto x = can::DbcDatabase::load(NETREC_SOURCE_DIR "/firmware/dbc/netrec_sensor_node.dbc", err);
    if (!x) std::abort();
    return *x;
  }();
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tension::FrontendConfig cfg;
  cfg.calibration.coefficients = {0.0, 111.0};
  tension::TensionFrontend fe(cfg);
  fe.set_attitude(0, 0.1, -0.2, 1.0);
  size_t i = 0;
  int64_t t = 0;
  std::vector<can::DecodedSignal> sig;
  while (i + 6 <= size) {
    can::TimedFrame tf;
    const uint8_t flags = data[i];
    uint32_t id;
    std::memcpy(&id, data + i + 1, 4);
    tf.frame.extended = flags & 1;
    tf.frame.id = id & (tf.frame.extended ? can::kExtIdMask : (flags & 2 ? 0x1FFu : can::kStdIdMask));
    tf.frame.len = static_cast<uint8_t>(data[i + 5] % 9);
    i += 6;
    for (uint8_t k = 0; k < tf.frame.len && i < size; ++k) tf.frame.data[k] = data[i++];
    t += 100 + (flags >> 4) * 1000;
    tf.t_us = t;
    const can::DbcMessage* m = nullptr;
    db().decode(tf.frame, m, sig);
    for (const auto& s : sig)
      if (!std::isfinite(s.value)) std::abort();
    fe.feed(tf);
    const auto w = fe.sample(t);
    if (w.valid && (!std::isfinite(w.tension_n) || !w.force_ned_n.allFinite() || w.tension_n < 0)) std::abort();
  }
  return 0;
}
