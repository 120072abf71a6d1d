// WireTension -> netrec::wire_tension_t (the LCM message the HIL publishes). Separate from the
// frontend so drivers that never publish do not pull in LCM. Target netrec_tension_lcm.
#pragma once

#include <string>

#include "netrec/tension/frontend.h"
#include "netrec/wire_tension_t.hpp"

namespace netrec::tension {

netrec::wire_tension_t to_lcm(const WireTension& w, int8_t vehicle_id, const std::string& source_id, int64_t seq);

}  // namespace netrec::tension
