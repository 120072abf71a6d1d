// TEST/BENCH helper: what the convergence contract compares for one catch (docs/SIMULATOR.md,
// "Convergence"): the peak wire tension raw and after the load cell's anti-alias path (the
// ADC's conversion average over 1 / rate_sps, then the node firmware's FIR, fw::Decimator), the
// impulse on the net, and the steady vertical tension per wire once the swing has settled
// (two consecutive 2 s windows within 0.5 %, and the hung load's mean vertical acceleration
// between them below 0.5 % of g: the wires then carry its weight to 0.5 %, not a slow climb's
// or sink's share of it), with whether it settled. Also the peak of the
// ARREST alone (the first snap), raw and filtered, apart from the whole run's peak, which after
// the arrest can be a later snap of the aircraft thrown about in the net (docs/SIMULATOR.md
// "Convergence"); the window is production's, sim::ArrestWindow (netrec/sim/arrest_window.h),
// the one netrec-hil's summary.json reports. And the net's reach: how far the aircraft got through
// the formation before the net went taut.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "catch_fixture.h"
#include "netrec/fw/decimator.h"
#include "netrec/sim/arrest_window.h"
#include "netrec/sim/world.h"

namespace netrec::sim::test {

struct CatchMetrics {
  bool caught = false;
  bool finite = true;
  double peak_tension_n[2] = {0, 0};           // raw truth, every physics step
  double peak_tension_filtered_n[2] = {0, 0};  // after the load cell's conversion + firmware FIR
  double arrest_peak_tension_n[2] = {0, 0};           // raw, during the arrest (first snap)
  double arrest_peak_tension_filtered_n[2] = {0, 0};  // filtered, during the arrest
  double arrest_end_s = -1;                           // after the first hook; -1 = not arrested
  // How far the aircraft advanced through the formation, along the runway, from the first hook
  // until the wires together first carried kTautN: the net's reach before it went taut, set by
  // how much twine the hooks leave free (-1 = never taut).
  double taut_reach_m = -1;
  double net_impulse_ns = 0;                   // |simulated m_n (v_n+ - v_n-)| (truth.impact)
  double model_impulse_ns = 0;                 // eq. 25 at the simulated dt
  double impact_dt_s = 0;
  double steady_vertical_n[2] = {0, 0};
  // Where the aircraft rests between the two multirotors at the last window's end, across the
  // formation: 1 under multirotor 1, 0 under multirotor 2 (the lever rule of the steady split: a
  // chaotic catch can leave it off centre, and then the wires share its weight unequally).
  double aircraft_share_mr1 = 0.5;
  double net_share_mr1 = 0.5;  // the same for the net's centre of mass (a lossy net can hang askew)
  bool settled = false;
  double settled_t_s = 0;
  double sim_s = 0;
};

class CatchMeter {
 public:
  explicit CatchMeter(const SimConfig& cfg)
      : lc_rate_sps_(cfg.sensors.load_cell.rate_sps),
        course_rad_(cfg.aircraft.course_deg * kDegToRad),
        aircraft_mass_kg_(cfg.aircraft.enabled ? cfg.aircraft.mass_kg : 0.0),
        net_mass_kg_(cfg.net_mass_kg()),
        gravity_mps2_(cfg.world.gravity_mps2) {}

  // After every World::step() (one physics step).
  void observe(const Truth& t) {
    m_.finite &= t.finite;
    observe_reach(t);
    const bool in_arrest = arrest_.observe(t, course_rad_);
    m_.arrest_end_s = arrest_.end_s();
    for (int i = 0; i < 2; ++i) {
      m_.peak_tension_n[i] = std::max(m_.peak_tension_n[i], t.wires[i].tension_n);
      m_.arrest_peak_tension_n[i] = arrest_.peak_tension_n()[static_cast<std::size_t>(i)];
      conv_sum_[i] += t.wires[i].tension_n;
    }
    ++conv_n_;
    if (t.t_s + 1e-9 >= static_cast<double>(conv_done_ + 1) / lc_rate_sps_) {
      ++conv_done_;
      for (int i = 0; i < 2; ++i) {
        // The FIR works on integers like the node's ADC codes: feed milli-newtons.
        std::int32_t out = 0;
        const auto mn = static_cast<std::int32_t>(std::lround(1000.0 * conv_sum_[i] / conv_n_));
        if (fir_[i].push(mn, false, out) && !fir_[i].settling()) {
          m_.peak_tension_filtered_n[i] = std::max(m_.peak_tension_filtered_n[i], 1e-3 * out);
          if (in_arrest) m_.arrest_peak_tension_filtered_n[i] = std::max(m_.arrest_peak_tension_filtered_n[i], 1e-3 * out);
        }
        conv_sum_[i] = 0;
      }
      conv_n_ = 0;
    }
    if (t.impact.ended) {
      const auto& a = t.impact.net_impulse_ns;
      const auto& b = t.impact.model.net_impulse_ns;
      m_.net_impulse_ns = std::hypot(a[0], a[1], a[2]);
      m_.model_impulse_ns = std::hypot(b[0], b[1], b[2]);
      m_.impact_dt_s = t.impact.dt_s;
    }
    // Steady state: 2 s window means of the vertical force, after the impact.
    if (t.first_hook_t_s >= 0) {
      for (int i = 0; i < 2; ++i) win_sum_[i] += t.wires[i].force_ned_n[2];
      win_vz_sum_ += load_vz_mps(t);
      ++win_n_;
      if (t.t_s - win_start_s_ >= kWindowS) {
        std::array<double, 2> mean{win_sum_[0] / win_n_, win_sum_[1] / win_n_};
        const double mean_vz = win_vz_sum_ / win_n_;
        if (have_prev_ && !m_.settled) {
          bool ok = std::abs(mean_vz - prev_vz_) / kWindowS <= kSettleTolerance * gravity_mps2_;
          for (int i = 0; i < 2; ++i) ok &= std::abs(mean[i] - prev_[i]) <= kSettleTolerance * std::abs(mean[i]);
          if (ok) {
            m_.settled = true;
            m_.settled_t_s = t.t_s;
          }
        }
        for (int i = 0; i < 2; ++i) m_.steady_vertical_n[i] = mean[i];
        m_.aircraft_share_mr1 = share_across(t, t.aircraft.position_ned_m);
        m_.net_share_mr1 = share_across(t, t.net_centroid_ned_m);
        prev_ = mean;
        prev_vz_ = mean_vz;
        have_prev_ = true;
        win_sum_ = {0, 0};
        win_vz_sum_ = 0;
        win_n_ = 0;
        win_start_s_ = t.t_s;
      }
    } else {
      win_start_s_ = t.t_s;
    }
    m_.caught = t.state == CatchState::kCaught;
    m_.sim_s = t.t_s;
  }

  const CatchMetrics& metrics() const { return m_; }

  static constexpr double kWindowS = 2.0;
  static constexpr double kSettleTolerance = 0.005;
  static constexpr double kTautN = 100.0;  // ~3 x the hung weight: the snap, not the drag before it

 private:
  // The aircraft's position along the runway, ahead of the multirotors' midpoint.
  double along_formation_m(const Truth& t) const {
    const auto& a = t.aircraft.position_ned_m;
    const auto& p1 = t.multirotors[0].position_ned_m;
    const auto& p2 = t.multirotors[1].position_ned_m;
    return (a[0] - 0.5 * (p1[0] + p2[0])) * std::cos(course_rad_) + (a[1] - 0.5 * (p1[1] + p2[1])) * std::sin(course_rad_);
  }

  void observe_reach(const Truth& t) {
    if (t.first_hook_t_s < 0 || m_.taut_reach_m >= 0) return;
    if (!hook_start_m_) hook_start_m_ = along_formation_m(t);
    if (t.wires[0].tension_n + t.wires[1].tension_n >= kTautN) m_.taut_reach_m = along_formation_m(t) - *hook_start_m_;
  }

  static constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

  // The vertical velocity of the hung load's centre of mass (aircraft + net).
  double load_vz_mps(const Truth& t) const {
    const double m = aircraft_mass_kg_ + net_mass_kg_;
    return (aircraft_mass_kg_ * t.aircraft.velocity_ned_mps[2] + net_mass_kg_ * t.net_velocity_ned_mps[2]) / m;
  }

  // A horizontal position projected on the line from multirotor 2 to 1, as a fraction.
  static double share_across(const Truth& t, const std::array<double, 3>& pa) {
    const auto& p1 = t.multirotors[0].position_ned_m;
    const auto& p2 = t.multirotors[1].position_ned_m;
    const double ux = p1[0] - p2[0], uy = p1[1] - p2[1], len2 = ux * ux + uy * uy;
    return len2 > 0 ? ((pa[0] - p2[0]) * ux + (pa[1] - p2[1]) * uy) / len2 : 0.5;
  }

  double lc_rate_sps_;
  double course_rad_;  // the runway's (the aircraft's planned course)
  double aircraft_mass_kg_, net_mass_kg_, gravity_mps2_;
  sim::ArrestWindow arrest_;
  CatchMetrics m_;
  fw::Decimator fir_[2]{fw::Decimator(2), fw::Decimator(2)};  // the node default (node_config.h)
  double conv_sum_[2] = {0, 0};
  int conv_n_ = 0;
  std::uint64_t conv_done_ = 0;
  std::array<double, 2> win_sum_{0, 0}, prev_{0, 0};
  int win_n_ = 0;
  double win_start_s_ = 0;
  double win_vz_sum_ = 0, prev_vz_ = 0;
  bool have_prev_ = false;
  std::optional<double> hook_start_m_;  // along_formation_m at the first hooked truth
};

// The paper's catch flown by the test fixture until the swing has settled (or max_s), metered.
// on_step (optional) sees the world after every physics step (the bench's --trace).
inline CatchMetrics fly_metered_catch(const SimConfig& cfg, std::uint64_t seed, double max_s = 90.0,
                                      const std::function<void(const World&)>& on_step = {}) {
  World w(cfg, seed);
  TestFormationController ctl(cfg, 1.0, 6.0);
  CatchMeter meter(cfg);
  const int divider = std::max(1, static_cast<int>(std::lround(cfg.world.physics_rate_hz / 100.0)));
  int k = 0;
  while (w.time_s() < max_s - 1e-9) {
    if (k++ % divider == 0) ctl.update(w);
    w.step();
    (void)w.take_sensor_output();
    meter.observe(w.truth());
    if (on_step) on_step(w);
    const auto& m = meter.metrics();
    if (m.settled || !m.finite || w.truth().state == CatchState::kMissed || w.truth().state == CatchState::kTornFree) break;
  }
  return meter.metrics();
}

}  // namespace netrec::sim::test
