// Judges one run's summary.json against its pass criteria. Pure: JSON in, verdict out.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "netrec/campaign/campaign_spec.h"

namespace netrec::campaign {

// The figures a campaign compares across runs, pulled out of a summary (absent = nullopt).
struct RunMetrics {
  std::optional<bool> caught;
  std::optional<double> impact_relative_speed_mps;
  std::optional<double> net_speed_at_impact_mps;
  std::optional<double> miss_distance_m;
  std::optional<double> peak_tension_n;  // max over the wires
  // The arrest's (first snap's) peak, max over the wires; absent in summaries from before it
  // existed and when the aircraft never hooked (summary null).
  std::optional<double> arrest_peak_tension_n;
  std::optional<double> min_vehicle_separation_m;
  std::optional<double> sim_time_s, wall_time_s, real_time_factor;
  bool aborted = false;
  bool hit_after_abort = false;  // the aircraft hit the net while the supervisor was in ABORT/STOP
  std::string state_at_impact;  // supervisor state at the first hook ("" = absent or null)
  std::string abort_reason;
  std::string final_state;
};

// Throws nothing; malformed fields are treated as absent (and then fail the criterion that needs
// them, with a message naming the field).
RunMetrics extract_metrics(const nlohmann::json& summary);

struct Verdict {
  bool pass = false;
  std::vector<std::string> failures;  // one line per failed criterion, human readable
};

Verdict judge(const RunMetrics& m, const Criteria& c);

// Severity for ordering the worst cases: > 1 failed; within failed/passed, how close the run came
// to (or how far it went past) its limits, as the largest ratio value/limit.
double severity(const RunMetrics& m, const Criteria& c, bool passed);

}  // namespace netrec::campaign
