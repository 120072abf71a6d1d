#include "netrec/campaign/criteria.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace netrec::campaign {

namespace {

std::optional<double> num(const nlohmann::json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

// peak_tension_n (and arrest_peak_tension_n) may be a number, an array per wire, or an object per
// wire.
std::optional<double> max_of(const nlohmann::json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) return std::nullopt;
  std::optional<double> best;
  auto take = [&](const nlohmann::json& v) {
    if (v.is_number() && std::isfinite(v.get<double>())) best = std::max(best.value_or(-1e300), v.get<double>());
  };
  if (it->is_number()) take(*it);
  if (it->is_array() || it->is_object()) {
    for (const auto& v : *it) take(v);
  }
  return best;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

RunMetrics extract_metrics(const nlohmann::json& s) {
  RunMetrics m;
  if (!s.is_object()) return m;
  if (auto it = s.find("caught"); it != s.end() && it->is_boolean()) m.caught = it->get<bool>();
  m.impact_relative_speed_mps = num(s, "impact_relative_speed_mps");
  m.net_speed_at_impact_mps = num(s, "net_speed_at_impact_mps");
  m.miss_distance_m = num(s, "miss_distance_m");
  m.peak_tension_n = max_of(s, "peak_tension_n");
  m.arrest_peak_tension_n = max_of(s, "arrest_peak_tension_n");
  m.min_vehicle_separation_m = num(s, "min_vehicle_separation_m");
  m.sim_time_s = num(s, "sim_time_s");
  m.wall_time_s = num(s, "wall_time_s");
  m.real_time_factor = num(s, "real_time_factor");
  if (auto it = s.find("hit_after_abort"); it != s.end() && it->is_boolean()) m.hit_after_abort = it->get<bool>();
  if (auto it = s.find("state_at_impact"); it != s.end() && it->is_string()) m.state_at_impact = it->get<std::string>();
  if (auto it = s.find("supervisor_states"); it != s.end() && it->is_array()) {
    for (const auto& e : *it) {
      std::string state, reason;
      if (e.is_array() && e.size() >= 2 && e[1].is_string()) {
        state = e[1].get<std::string>();
        if (e.size() >= 3 && e[2].is_string()) reason = e[2].get<std::string>();
      } else if (e.is_object()) {
        state = e.value("state", "");
        reason = e.value("reason", "");
      }
      if (state.empty()) continue;
      m.final_state = state;
      if (state == "ABORT" && !m.aborted) {
        m.aborted = true;
        m.abort_reason = reason;
      }
    }
  }
  return m;
}

Verdict judge(const RunMetrics& m, const Criteria& c) {
  Verdict v;
  auto& f = v.failures;
  if (c.caught) {
    if (!m.caught) f.push_back("caught: summary.json has no boolean 'caught'");
    else if (*m.caught != *c.caught) f.push_back(std::string("caught: expected ") + (*c.caught ? "true" : "false") + ", got " + (*m.caught ? "true" : "false"));
  }
  // Impact speed exists only for a catch.
  if (c.max_impact_relative_speed_mps && m.caught.value_or(false)) {
    if (!m.impact_relative_speed_mps) f.push_back("impact_relative_speed_mps: missing in summary.json");
    else if (*m.impact_relative_speed_mps > *c.max_impact_relative_speed_mps)
      f.push_back("impact_relative_speed_mps: " + fmt(*m.impact_relative_speed_mps) + " > max " + fmt(*c.max_impact_relative_speed_mps));
  }
  if (c.max_peak_tension_n) {
    if (!m.peak_tension_n) f.push_back("peak_tension_n: missing in summary.json");
    else if (*m.peak_tension_n > *c.max_peak_tension_n)
      f.push_back("peak_tension_n: " + fmt(*m.peak_tension_n) + " N > max " + fmt(*c.max_peak_tension_n) + " N");
  }
  // The arrest exists only for a catch (no hook: no arrest_peak_tension_n).
  if (c.max_arrest_peak_tension_n && m.caught.value_or(false)) {
    if (!m.arrest_peak_tension_n) f.push_back("arrest_peak_tension_n: missing in summary.json");
    else if (*m.arrest_peak_tension_n > *c.max_arrest_peak_tension_n)
      f.push_back("arrest_peak_tension_n: " + fmt(*m.arrest_peak_tension_n) + " N > max " + fmt(*c.max_arrest_peak_tension_n) + " N");
  }
  if (c.min_vehicle_separation_m) {
    if (!m.min_vehicle_separation_m) f.push_back("min_vehicle_separation_m: missing in summary.json");
    else if (*m.min_vehicle_separation_m < *c.min_vehicle_separation_m)
      f.push_back("min_vehicle_separation_m: " + fmt(*m.min_vehicle_separation_m) + " m < min " + fmt(*c.min_vehicle_separation_m) + " m");
  }
  // The miss distance is the aim of a catch: judged only where a catch is expected (an ABORT
  // family leaves the aircraft wherever the abort left it).
  if (c.max_miss_distance_m && c.caught.value_or(false)) {
    if (!m.miss_distance_m) f.push_back("miss_distance_m: missing in summary.json");
    else if (*m.miss_distance_m > *c.max_miss_distance_m)
      f.push_back("miss_distance_m: " + fmt(*m.miss_distance_m) + " m > max " + fmt(*c.max_miss_distance_m) + " m");
  }
  if (c.expect_abort) {
    if (!m.aborted) f.push_back("ABORT expected, none in supervisor_states (final state " + (m.final_state.empty() ? std::string("unknown") : m.final_state) + ")");
    else if (!c.abort_reason_contains.empty() && m.abort_reason.find(c.abort_reason_contains) == std::string::npos)
      f.push_back("ABORT reason '" + m.abort_reason + "' does not contain '" + c.abort_reason_contains + "'");
  } else if (m.aborted) {
    f.push_back("unexpected ABORT: " + m.abort_reason);
  }
  // A catch must be a controlled one. state_at_impact is the supervisor state of the last
  // controller step before the first truth with a hook (runner::Scorer). For a catch the
  // along-track profile flew that is START: the supervisor enters CATCH (from START only) once the
  // aircraft's centre of mass has crossed the net plane (catch_rule "net_area";
  // "net_area_and_tension" then also waits for the wires' tension rise), and the nose hook, 0.38 m
  // ahead of it (sim HookConfig), has reached the net before; were CATCH entered in the step the hook
  // shows, the state recorded is still the one before that step (the 6 caught runs of smoke.toml:
  // START). A hook in STANDBY, APPROACH or INIT is an aircraft flying into a net that was held, not
  // driven, however fine its speeds. A hook in ABORT/STOP is hit_after_abort's failure below, not
  // reported twice.
  if (c.caught.value_or(false) && m.caught.value_or(false) && !m.hit_after_abort) {
    if (m.state_at_impact.empty()) f.push_back("state_at_impact: missing in summary.json");
    else if (m.state_at_impact != "START")
      f.push_back("state_at_impact: the aircraft hit the net in " + m.state_at_impact + ", not in START (an uncontrolled catch)");
  }
  // Always judged: an aborted attempt must never end with the aircraft in the net.
  if (m.hit_after_abort) f.push_back("hit_after_abort: the aircraft hit the net in " + m.state_at_impact);
  v.pass = f.empty();
  return v;
}

double severity(const RunMetrics& m, const Criteria& c, bool passed) {
  double r = 0.0;
  auto ratio = [&](const std::optional<double>& val, const std::optional<double>& lim) {
    if (val && lim && *lim > 0) r = std::max(r, *val / *lim);
  };
  ratio(m.impact_relative_speed_mps, c.max_impact_relative_speed_mps);
  ratio(m.peak_tension_n, c.max_peak_tension_n);
  ratio(m.miss_distance_m, c.max_miss_distance_m);
  if (m.min_vehicle_separation_m && c.min_vehicle_separation_m && *m.min_vehicle_separation_m > 0)
    r = std::max(r, *c.min_vehicle_separation_m / *m.min_vehicle_separation_m);
  // Failed runs always rank above passed ones; keep the margin order inside each group.
  return passed ? std::min(r, 0.999) : 1.0 + r;
}

}  // namespace netrec::campaign
