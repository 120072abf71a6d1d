#include "netrec/runner/scorer.h"

#include <algorithm>
#include <cmath>

namespace netrec::runner {
namespace {
Eigen::Vector3d v3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) { return (v3(a) - v3(b)).norm(); }
}  // namespace

void Scorer::observe_truth(const sim::Truth& t) {
  if (!t.finite) ever_nonfinite_ = true;
  final_catch_state_ = sim::to_string(t.state);
  const auto& p = cfg_.path;
  // Impact: the first hook engagement; speeds from the last truth before it (pre-impact).
  if (!impact_t_s_ && t.first_hook_t_s >= 0.0) {
    impact_t_s_ = t.first_hook_t_s;
    state_at_impact_ = last_state_;
    const sim::Truth& pre = prev_ ? *prev_ : t;
    const Eigen::Vector3d va = p.vector_to_path(v3(pre.aircraft.velocity_ned_mps));
    const Eigen::Vector3d vn = p.vector_to_path(v3(pre.net_velocity_ned_mps));
    const Eigen::Vector3d vf = p.vector_to_path(0.5 * (v3(pre.multirotors[0].velocity_ned_mps) + v3(pre.multirotors[1].velocity_ned_mps)));
    impact_rel_speed_mps_ = (v3(pre.aircraft.velocity_ned_mps) - v3(pre.net_velocity_ned_mps)).norm();
    impact_net_speed_mps_ = vn.x();
    impact_formation_speed_mps_ = vf.x();
    impact_aircraft_speed_mps_ = va.x();
  }
  // Crossing of the net plane (aircraft along-track reaches the net centroid's): offset there.
  if (!crossing_offset_m_ && prev_) {
    const double d_prev = p.position_to_path(v3(prev_->aircraft.position_ned_m)).x() -
                          p.position_to_path(v3(prev_->net_centroid_ned_m)).x();
    const Eigen::Vector3d a = p.position_to_path(v3(t.aircraft.position_ned_m));
    const Eigen::Vector3d c = p.position_to_path(v3(t.net_centroid_ned_m));
    const double d_now = a.x() - c.x();
    if (d_prev < 0.0 && d_now >= 0.0) {
      // Interpolate to the crossing instant.
      const double f = d_prev / (d_prev - d_now);
      const Eigen::Vector3d ap = p.position_to_path(v3(prev_->aircraft.position_ned_m));
      const Eigen::Vector3d cp = p.position_to_path(v3(prev_->net_centroid_ned_m));
      const Eigen::Vector3d ai = ap + f * (a - ap), ci = cp + f * (c - cp);
      crossing_offset_m_ = std::array<double, 2>{ai.y() - ci.y(), ai.z() - ci.z()};
      crossing_t_s_ = prev_->t_s + f * (t.t_s - prev_->t_s);
    }
  }
  for (int i = 0; i < 2; ++i) {
    const auto& w = t.wires[i];
    if (w.tension_n > peak_tension_n_[static_cast<size_t>(i)]) {
      peak_tension_n_[static_cast<size_t>(i)] = w.tension_n;
      peak_tension_t_s_[static_cast<size_t>(i)] = t.t_s;
    }
    max_abs_wire_force_n_ = std::max(max_abs_wire_force_n_, v3(w.force_ned_n).norm());
  }
  arrest_.observe(t, p.course_rad());
  tension_z_.push_back({t.t_s, {t.wires[0].force_ned_n[2], t.wires[1].force_ned_n[2]}});
  observe_steady(t.t_s, tension_z_.back().second);
  impact_ = t.impact;
  // Separations before capture (after it the aircraft hangs in the net, close by design).
  if (!impact_t_s_) {
    min_sep_mr_mr_m_ = std::min(min_sep_mr_mr_m_, dist(t.multirotors[0].position_ned_m, t.multirotors[1].position_ned_m));
    for (const auto& m : t.multirotors) {
      min_sep_mr_ac_m_ = std::min(min_sep_mr_ac_m_, dist(m.position_ned_m, t.aircraft.position_ned_m));
    }
  }
  prev_ = t;
  last_ = t;
  have_last_ = true;
}

void Scorer::observe_controller(const control::ControllerOutputs& o) {
  if (!first_controller_t_s_) {
    first_controller_t_s_ = o.t_s;
    // The state before the first step's transition (if any) is the initial one.
    initial_state_ = o.transitions.empty() ? control::to_string(o.state) : control::to_string(o.transitions.front().from);
  }
  for (const auto& tr : o.transitions) transitions_.push_back(tr);
  last_state_ = o.state;
  wave_off_sent_ = wave_off_sent_ || o.aircraft_command.wave_off;
  // "into_wind" turns the runway: miss distance and speeds are measured on the one flown.
  if (o.runway_course_rad != cfg_.path.course_rad() || o.runway_origin_ned_m != cfg_.path.origin_ned_m()) {
    if (o.runway_ready && o.runway_origin_ned_m.allFinite()) cfg_.path = control::PathFrame(o.runway_origin_ned_m, o.runway_course_rad);
  }
}

void Scorer::start_steady(double t_s) {
  if (steady_.start_t_s >= 0.0) return;
  steady_.start_t_s = t_s;
  window_start_s_ = t_s;
}

void Scorer::observe_steady(double t_s, const std::array<double, 2>& fz) {
  if (steady_.start_t_s < 0.0 || steady_.settled || t_s <= steady_.start_t_s) return;
  window_sum_[0] += fz[0];
  window_sum_[1] += fz[1];
  ++window_n_;
  if (t_s - window_start_s_ < cfg_.steady_window_s - 1e-9) return;
  const std::array<double, 2> mean{window_sum_[0] / window_n_, window_sum_[1] / window_n_};
  if (prev_window_mean_) {
    bool ok = true;
    for (int i = 0; i < 2; ++i)
      ok &= std::abs(mean[i] - (*prev_window_mean_)[i]) <= cfg_.settle_tolerance * std::max(std::abs(mean[i]), 1e-6);
    if (ok) {
      steady_.settled = true;
      steady_.settled_t_s = t_s;
    }
  }
  steady_.mean_n = mean;
  prev_window_mean_ = mean;
  window_sum_ = {0, 0};
  window_n_ = 0;
  window_start_s_ = t_s;
}

Scorer::SteadyTension Scorer::steady_state() const {
  if (prev_window_mean_) return steady_;
  // No whole window after the steady start: the mean over the last window of the run.
  SteadyTension st = steady_;
  std::array<double, 2> s2{0, 0};
  int m = 0;
  const double t_end = tension_z_.empty() ? 0.0 : tension_z_.back().first;
  for (auto it = tension_z_.rbegin(); it != tension_z_.rend() && it->first >= t_end - cfg_.steady_window_s; ++it) {
    s2[0] += it->second[0];
    s2[1] += it->second[1];
    ++m;
  }
  st.mean_n = {m ? s2[0] / m : 0.0, m ? s2[1] / m : 0.0};
  return st;
}

nlohmann::json Scorer::impact_json(const sim::ImpactTruth& im) {
  if (!im.started) return nullptr;
  auto norm = [](const std::array<double, 3>& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); };
  nlohmann::json j;
  j["t_minus_s"] = im.t_minus_s;
  j["ended"] = im.ended;
  j["t_plus_s"] = im.ended ? nlohmann::json(im.t_plus_s) : nlohmann::json(nullptr);
  j["dt_s"] = im.ended ? nlohmann::json(im.dt_s) : nlohmann::json(nullptr);
  j["before"] = {{"aircraft_mass_kg", im.before.aircraft_mass_kg}, {"net_mass_kg", im.before.net_mass_kg},
                 {"aircraft_velocity_ned_mps", im.before.aircraft_velocity_mps},
                 {"net_velocity_ned_mps", im.before.net_velocity_mps}};
  j["simulated"] = {{"common_velocity_ned_mps", im.aircraft_velocity_plus_mps},
                    {"net_velocity_ned_mps", im.net_velocity_plus_mps},
                    {"net_impulse_ns", im.net_impulse_ns}, {"net_impulse_norm_ns", norm(im.net_impulse_ns)},
                    {"average_force_n", im.average_force_n}, {"average_force_norm_n", norm(im.average_force_n)},
                    {"angular_momentum_minus_kgm2ps", im.angular_momentum_minus_kgm2ps},
                    {"angular_momentum_plus_kgm2ps", im.angular_momentum_plus_kgm2ps}};
  const auto& m = im.model;
  j["model"] = {{"equations", "Klausen et al. eq. 21-26 (sim/world/src/impact_model.cpp)"},
                {"common_velocity_ned_mps", m.common_velocity_mps},
                {"common_rate_radps", m.common_rate_radps},
                {"angular_momentum_about_com_kgm2ps", m.angular_momentum_about_com_kgm2ps},
                {"common_rate_about_com_radps", m.common_rate_about_com_radps},
                {"net_impulse_ns", m.net_impulse_ns}, {"net_impulse_norm_ns", norm(m.net_impulse_ns)},
                {"average_force_n", m.average_force_n}, {"average_force_norm_n", norm(m.average_force_n)},
                {"average_force_as_printed_n", m.average_force_as_printed_n},
                {"average_force_as_printed_norm_n", norm(m.average_force_as_printed_n)}};
  return j;
}

bool Scorer::caught() const { return have_last_ && last_.state == sim::CatchState::kCaught; }

nlohmann::json Scorer::to_json() const {
  nlohmann::json j;
  j["caught"] = caught();
  j["catch_state"] = final_catch_state_;
  j["impact_t_s"] = impact_t_s_ ? nlohmann::json(*impact_t_s_) : nlohmann::json(nullptr);
  j["impact_relative_speed_mps"] = impact_t_s_ ? nlohmann::json(impact_rel_speed_mps_) : nlohmann::json(nullptr);
  j["net_speed_at_impact_mps"] = impact_t_s_ ? nlohmann::json(impact_net_speed_mps_) : nlohmann::json(nullptr);
  j["formation_speed_at_impact_mps"] = impact_t_s_ ? nlohmann::json(impact_formation_speed_mps_) : nlohmann::json(nullptr);
  j["aircraft_speed_at_impact_mps"] = impact_t_s_ ? nlohmann::json(impact_aircraft_speed_mps_) : nlohmann::json(nullptr);
  if (crossing_offset_m_) {
    j["miss_distance_m"] = std::hypot((*crossing_offset_m_)[0], (*crossing_offset_m_)[1]);
    j["impact_offset_m"] = {(*crossing_offset_m_)[0], (*crossing_offset_m_)[1]};
    j["crossing_t_s"] = *crossing_t_s_;
    j["within_net_area"] = std::abs((*crossing_offset_m_)[0]) <= 0.5 * cfg_.net_width_m &&
                           std::abs((*crossing_offset_m_)[1]) <= 0.5 * cfg_.net_height_m;
  } else {
    j["miss_distance_m"] = nullptr;
    j["impact_offset_m"] = nullptr;
    j["crossing_t_s"] = nullptr;
    j["within_net_area"] = false;
  }
  j["peak_tension_n"] = {peak_tension_n_[0], peak_tension_n_[1]};
  j["peak_tension_t_s"] = {peak_tension_t_s_[0], peak_tension_t_s_[1]};
  // The arrest alone (the net's first snap, sim::ArrestWindow): its peak is well posed where the
  // whole run's, often a later snap, is chaotic (docs/SIMULATOR.md "Convergence" (e)).
  j["arrest_peak_tension_n"] = arrest_.hooked() ? nlohmann::json{arrest_.peak_tension_n()[0], arrest_.peak_tension_n()[1]}
                                                : nlohmann::json(nullptr);
  j["arrest_end_s"] = arrest_.arrested() ? nlohmann::json(arrest_.end_s()) : nlohmann::json(nullptr);
  // Steady vertical tension (paper Fig. 10): the mean vertical wire force over the settled window
  // after END, and whether and when the swing settled (steady_state(), docs/HIL.md "Settling").
  const SteadyTension st = steady_state();
  j["steady_tension_z_n"] = {st.mean_n[0], st.mean_n[1]};
  j["steady_window_s"] = cfg_.steady_window_s;
  j["steady_settle_tolerance"] = cfg_.settle_tolerance;
  j["steady_start_t_s"] = st.start_t_s >= 0.0 ? nlohmann::json(st.start_t_s) : nlohmann::json(nullptr);
  j["steady_settled"] = st.settled;
  j["steady_settled_t_s"] = st.settled ? nlohmann::json(st.settled_t_s) : nlohmann::json(nullptr);
  j["impact"] = impact_json(impact_);
  j["min_vehicle_separation_m"] = std::min(min_sep_mr_mr_m_, min_sep_mr_ac_m_);
  j["min_multirotor_separation_m"] = min_sep_mr_mr_m_;
  j["min_aircraft_multirotor_distance_m"] = min_sep_mr_ac_m_;
  j["finite"] = !ever_nonfinite_;
  j["state_at_impact"] = state_at_impact_ ? nlohmann::json(control::to_string(*state_at_impact_)) : nlohmann::json(nullptr);
  j["hit_after_abort"] = state_at_impact_ && (*state_at_impact_ == control::SupervisorState::ABORT ||
                                              *state_at_impact_ == control::SupervisorState::STOP);
  j["wave_off_sent"] = wave_off_sent_;
  j["runway_course_deg"] = cfg_.path.course_rad() * 180.0 / M_PI;
  nlohmann::json states = nlohmann::json::array();
  if (first_controller_t_s_) states.push_back({*first_controller_t_s_, initial_state_, "start"});
  for (const auto& tr : transitions_) states.push_back({tr.t_s, control::to_string(tr.to), tr.reason});
  j["supervisor_states"] = states;
  j["final_supervisor_state"] = transitions_.empty() ? initial_state_ : control::to_string(transitions_.back().to);
  return j;
}

}  // namespace netrec::runner
