#include "netrec/replay/compare.h"

#include <cmath>
#include <limits>

#include "netrec/io/channels.h"
#include "netrec/lcmlog/message_bus.h"
#include "netrec/setpoint_t.hpp"
#include "netrec/supervisor_state_t.hpp"

namespace netrec::replay {
namespace {

template <typename T>
std::map<int64_t, T> by_time(const std::vector<lcmlog::LcmLogEvent>& log, const std::string& channel) {
  std::map<int64_t, T> out;
  for (const auto& e : log) {
    if (e.channel != channel) continue;
    T m;
    if (lcmlog::decode(e.data, m)) out[m.header.t_us] = m;
  }
  return out;
}

double setpoint_error(const netrec::setpoint_t& a, const netrec::setpoint_t& b) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) {
    e = std::max(e, std::abs(a.force_ned_n[i] - b.force_ned_n[i]));
    e = std::max(e, std::abs(a.accel_ned_mps2[i] - b.accel_ned_mps2[i]));
    e = std::max(e, std::abs(a.velocity_ned_mps[i] - b.velocity_ned_mps[i]));
  }
  if (a.active != b.active) e = std::max(e, 1.0);
  if (a.saturated != b.saturated) e = std::max(e, 1.0);
  if (std::isnan(e)) e = INFINITY;
  return e;
}

template <typename T, typename Err>
ChannelComparison compare_channel(const std::map<int64_t, T>& rec, const std::map<int64_t, T>& rep, double tol, Err err) {
  ChannelComparison c;
  auto diverge = [&](int64_t t) {
    if (!c.first_divergence_t_us || t < *c.first_divergence_t_us) c.first_divergence_t_us = t;
  };
  for (const auto& [t, r] : rec) {
    auto it = rep.find(t);
    if (it == rep.end()) {
      ++c.missing;
      diverge(t);
      continue;
    }
    ++c.compared;
    const double e = err(r, it->second);
    if (e > c.max_abs_error || !c.max_error_t_us) {
      if (e >= c.max_abs_error) {
        c.max_abs_error = e;
        c.max_error_t_us = t;
      }
    }
    if (e > tol) {
      ++c.mismatches;
      diverge(t);
    }
  }
  for (const auto& [t, r] : rep) {
    (void)r;
    if (rec.count(t) == 0) {
      ++c.extra;
      diverge(t);
    }
  }
  return c;
}

}  // namespace

Comparison compare_outputs(const std::vector<lcmlog::LcmLogEvent>& recorded,
                           const std::vector<lcmlog::LcmLogEvent>& replayed, double tolerance,
                           const std::string& prefix) {
  Comparison cmp;
  // A log cut short (killed run) may hold setpoints of a last tick whose SUPERVISOR_STATE
  // marker was never written: compare only up to the last whole tick.
  int64_t last_tick = std::numeric_limits<int64_t>::max();
  {
    const auto marks = by_time<netrec::supervisor_state_t>(recorded, io::kSupervisorStateChannel);
    if (!marks.empty()) last_tick = marks.rbegin()->first;
  }
  auto cut = [last_tick](auto m) {
    for (auto it = m.begin(); it != m.end();) it = it->first > last_tick ? m.erase(it) : std::next(it);
    return m;
  };
  for (int i = 0; i < 2; ++i) {
    const std::string ch = io::setpoint_channel(i);
    const auto rec = cut(by_time<netrec::setpoint_t>(recorded, ch));
    const auto rep = by_time<netrec::setpoint_t>(replayed, prefix + ch);
    cmp.channels[ch] = compare_channel(rec, rep, tolerance, setpoint_error);
  }
  const auto rec = by_time<netrec::supervisor_state_t>(recorded, io::kSupervisorStateChannel);
  const auto rep = by_time<netrec::supervisor_state_t>(replayed, prefix + io::kSupervisorStateChannel);
  cmp.channels[io::kSupervisorStateChannel] =
      compare_channel(rec, rep, 0.5, [](const netrec::supervisor_state_t& a, const netrec::supervisor_state_t& b) {
        return (a.state != b.state || a.reason != b.reason || a.attempt != b.attempt) ? 1.0 : 0.0;
      });
  return cmp;
}

bool Comparison::within_tolerance(double) const {
  for (const auto& [ch, c] : channels) {
    if (c.mismatches > 0 || c.missing > 0 || c.extra > 0) return false;
  }
  return !channels.empty();
}

nlohmann::json Comparison::to_json(double tol) const {
  nlohmann::json j;
  j["tolerance"] = tol;
  j["within_tolerance"] = within_tolerance(tol);
  auto t_s = [](const std::optional<int64_t>& t) { return t ? nlohmann::json(*t * 1e-6) : nlohmann::json(nullptr); };
  for (const auto& [ch, c] : channels) {
    j["channels"][ch] = {{"compared", c.compared}, {"missing", c.missing}, {"extra", c.extra},
                         {"mismatches", c.mismatches}, {"max_abs_error", c.max_abs_error},
                         {"max_error_t_s", t_s(c.max_error_t_us)}, {"first_divergence_t_s", t_s(c.first_divergence_t_us)}};
  }
  return j;
}

}  // namespace netrec::replay
