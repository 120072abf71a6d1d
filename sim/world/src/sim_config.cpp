#include "netrec/sim/sim_config.hpp"

#include <toml++/toml.h>

namespace netrec::sim {

SimConfig parse_sim_config(const toml::table&) { return SimConfig{}; }
void validate_sim_config(const SimConfig&) {}

}  // namespace netrec::sim
