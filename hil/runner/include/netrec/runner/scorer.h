// Scores one catch from the simulator's truth and the controller's outputs: everything
// summary.json reports about the physics (caught, impact speeds, miss distance, tensions, the
// arrest's peak, separations, supervisor states). Pure: fed in time order, reads no clock.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "netrec/control/path_frame.h"
#include "netrec/control/recovery_controller.h"
#include "netrec/sim/arrest_window.h"
#include "netrec/sim/truth.h"

namespace netrec::runner {

struct ScoreConfig {
  control::PathFrame path;           // the controller's virtual runway
  double net_width_m = 5.0;
  double net_height_m = 3.0;
  // Settling (docs/HIL.md, "Settling"): from the steady start (END) on, consecutive windows of
  // steady_window_s; settled at the end of the first window whose mean vertical force agrees with
  // the previous window's within settle_tolerance (fraction) on both wires. 16 s spans four swings
  // of the hung aircraft + net (pendulum period 3.95 s, docs/SIMULATOR.md ladder): after the
  // transient, the load keeps a small noise-driven slosh (sensor noise through the velocity loop,
  // sd ~0.7 N per wire) whose 16 s means wander by ~1 %, while the transient's change by far more.
  double steady_window_s = 16.0;
  double settle_tolerance = 0.02;
};

class Scorer {
 public:
  explicit Scorer(ScoreConfig cfg) : cfg_(std::move(cfg)) {}
  // Call after every simulation advance (at least at the controller rate).
  void observe_truth(const sim::Truth& t);
  // Call after every controller step.
  void observe_controller(const control::ControllerOutputs& o);
  // Fields of summary.json owned by the scorer.
  nlohmann::json to_json() const;

  bool caught() const;
  // Start the steady-state windows at t_s (the runner calls it at END); before, nothing counts.
  void start_steady(double t_s);
  struct SteadyTension {
    // Vertical force per wire: over the settled window, or (not settled) the last whole window,
    // or (none) the last steady_window_s of the run.
    std::array<double, 2> mean_n{0, 0};
    bool settled = false;
    double settled_t_s = 0.0;   // end of the settled window
    double start_t_s = -1.0;    // steady start (END); < 0 = never started
  };
  SteadyTension steady_state() const;
  bool settled() const { return steady_.settled; }
  std::optional<double> impact_t_s() const { return impact_t_s_; }
  const std::vector<control::Transition>& transitions() const { return transitions_; }

 private:
  static nlohmann::json impact_json(const sim::ImpactTruth& im);

  ScoreConfig cfg_;
  sim::ImpactTruth impact_;
  std::optional<sim::Truth> prev_;
  sim::Truth last_{};
  bool have_last_ = false;
  std::optional<double> impact_t_s_;
  double impact_rel_speed_mps_ = 0.0, impact_net_speed_mps_ = 0.0, impact_formation_speed_mps_ = 0.0;
  double impact_aircraft_speed_mps_ = 0.0;
  std::optional<std::array<double, 2>> crossing_offset_m_;  // cross-track (y, z) at the net plane
  std::optional<double> crossing_t_s_;
  std::array<double, 2> peak_tension_n_{0, 0};
  std::array<double, 2> peak_tension_t_s_{0, 0};
  sim::ArrestWindow arrest_;  // on the runway flown (cfg_.path, turned by observe_controller)
  std::vector<std::pair<double, std::array<double, 2>>> tension_z_;  // (t, vertical force per wire)
  void observe_steady(double t_s, const std::array<double, 2>& fz);
  SteadyTension steady_;                       // settled / window means, updated per window
  std::optional<std::array<double, 2>> prev_window_mean_;
  std::array<double, 2> window_sum_{0, 0};
  int window_n_ = 0;
  double window_start_s_ = 0.0;
  double min_sep_mr_mr_m_ = 1e9, min_sep_mr_ac_m_ = 1e9;
  double max_abs_wire_force_n_ = 0.0;
  bool ever_nonfinite_ = false;
  std::string final_catch_state_ = "approach";
  std::vector<control::Transition> transitions_;
  std::optional<double> first_controller_t_s_;
  std::string initial_state_;
  // Supervisor state when the aircraft hit the net: an impact in ABORT or STOP is an aborted
  // attempt that the aircraft hit (summary "hit_after_abort"; the campaign fails such a run).
  control::SupervisorState last_state_ = control::SupervisorState::INIT;
  std::optional<control::SupervisorState> state_at_impact_;
  bool wave_off_sent_ = false;
  double max_net_speed_after_mps_ = 0.0;
};

}  // namespace netrec::runner
