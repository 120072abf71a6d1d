// Campaign file (TOML) -> CampaignSpec. Format: docs/CAMPAIGN.md.
//
//   [campaign]  name, base_scenario (path relative to the campaign file), seed, timeout_s
//   [criteria]  default pass criteria          [report] envelope = ["x.key", "y.key"], worst = N
//   [base]      tables deep-merged into the base scenario before the overrides (e.g. to give
//               an array the base lacks: [base.wind] steady_ned_mps = [0.0, 0.0, 0.0])
//   [[family]]  name, samples, [family.set] fixed overrides, [family.grid] key = [values...]
//               (cartesian product), [family.random] key = {uniform=[a,b]} | {normal=[mu,sigma],
//               min=, max=} | {choice=[...]} | {int_uniform=[a,b]}, [family.criteria] overrides.
// Parsing is pure (no file reads besides the campaign file itself); errors name the file,
// line and key and are thrown as SpecError.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "netrec/config/config_error.h"

namespace netrec::campaign {

using SpecError = config::ConfigError;  // the one config error type

// A scalar scenario value, keeping its TOML type.
using Value = std::variant<bool, std::int64_t, double, std::string>;
std::string value_to_string(const Value& v);  // TOML literal: 4.0, 3, true, "x"

struct Distribution {
  enum class Kind { kUniform, kNormal, kChoice, kIntUniform } kind = Kind::kUniform;
  double a = 0.0, b = 0.0;                     // uniform [a,b], normal (mean a, sigma b), int [a,b]
  std::optional<double> min, max;              // clamp (normal)
  std::vector<Value> choices;                  // choice
};

// Pass criteria of a scenario; unset = not checked.
struct Criteria {
  std::optional<bool> caught;                  // expected `caught`
  bool caught_any = false;                     // `caught = "any"` given (clears an inherited value)
  std::optional<double> max_impact_relative_speed_mps;
  std::optional<double> max_peak_tension_n;    // over both wires, the whole run
  // Over both wires, the arrest alone (the net's first snap, summary.json arrest_peak_tension_n):
  // the load that converges with the net's resolution (docs/SIMULATOR.md "Convergence" (h));
  // judged only for a catch.
  std::optional<double> max_arrest_peak_tension_n;
  std::optional<double> min_vehicle_separation_m;
  std::optional<double> max_miss_distance_m;  // only judged when caught = true is expected
  bool expect_abort = false;                   // true: an ABORT must occur; false: none may
  std::string abort_reason_contains;           // with expect_abort: reason must contain this
  // Overlay: fields set in `over` replace those of this.
  Criteria merged(const Criteria& over, bool over_sets_abort) const;
};

struct Family {
  std::string name;
  int samples = 1;  // random draws per grid point
  std::vector<std::pair<std::string, Value>> set;
  std::vector<std::pair<std::string, std::vector<Value>>> grid;
  std::vector<std::pair<std::string, Distribution>> random;
  Criteria criteria;  // already merged with the campaign defaults
};

struct ReportSpec {
  std::string envelope_x, envelope_y;  // dotted keys for the success envelope map
  int worst = 6;                       // worst cases shown with snapshots and plots
};

struct CampaignSpec {
  std::string name;
  std::string file;           // the campaign file as given
  std::string base_scenario;  // resolved against the campaign file's folder
  std::string base_patch;     // TOML text of the [base] table ("" = none)
  std::uint64_t seed = 1;
  double timeout_s = 900.0;
  Criteria criteria;
  ReportSpec report;
  std::vector<Family> families;
};

// Parses TOML text; `file` is used in messages and to resolve base_scenario.
CampaignSpec parse_campaign(const std::string& toml_text, const std::string& file);
CampaignSpec load_campaign(const std::string& path);

}  // namespace netrec::campaign
