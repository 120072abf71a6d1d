// Compares replayed controller outputs with recorded ones, tick by tick (matched by the
// message header time t_us), channel by channel.
//   SETPOINT_MR1/2:   max |difference| over force_ned_n, accel_ned_mps2, velocity_ned_mps
//                     (and active/saturated as 0/1), first tick beyond tolerance.
//   SUPERVISOR_STATE: state and reason equal; first tick where they differ.
// A recorded tick the replay did not produce (or the reverse) counts as `missing` / `extra`
// and as a divergence.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "netrec/lcmlog/lcm_log_event.h"

namespace netrec::replay {

struct ChannelComparison {
  uint64_t compared = 0;
  uint64_t missing = 0;   // recorded, not replayed
  uint64_t extra = 0;     // replayed, not recorded
  double max_abs_error = 0.0;
  std::optional<int64_t> max_error_t_us;
  std::optional<int64_t> first_divergence_t_us;
  uint64_t mismatches = 0;  // ticks beyond tolerance / with a different state
};

struct Comparison {
  std::map<std::string, ChannelComparison> channels;
  bool within_tolerance(double tol) const;
  nlohmann::json to_json(double tol) const;
};

// `recorded` and `replayed` are whole logs (any channels); `replay_prefix` is the prefix of the
// replayed output channels ("" when they use the plain names).
Comparison compare_outputs(const std::vector<lcmlog::LcmLogEvent>& recorded,
                           const std::vector<lcmlog::LcmLogEvent>& replayed, double tolerance,
                           const std::string& replay_prefix = "");

}  // namespace netrec::replay
