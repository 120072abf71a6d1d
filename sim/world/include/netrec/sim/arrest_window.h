// The arrest of a catch: the net's first snap, from the first hook until the aircraft's
// along-course velocity first drops to the formation's (the mean of the two multirotors'), i.e.
// the net's first maximum stretch, + kGraceS. Its peak wire tension is the well-posed one: the
// whole run's peak after the arrest can be a later snap of the aircraft thrown about in the net,
// which a 1 nm change of the start moves by 10-50 % (docs/SIMULATOR.md "Convergence" (e)).
//
//   sim::ArrestWindow arrest;
//   for (each truth t, in time order) {
//     const bool in_arrest = arrest.observe(t, runway_course_rad);   // e.g. gate a filtered peak
//   }
//   arrest.arrested(), arrest.end_s(), arrest.peak_tension_n()
//
// Inputs: the truths in time order, at any rate (netrec-sim-bench's meter feeds every physics
// step, netrec-hil's scorer every controller step: the window and the peak are those of the
// samples fed). Pure: no clock, no I/O; a value type, one per run.
#pragma once

#include <array>

#include "netrec/sim/truth.h"

namespace netrec::sim {

class ArrestWindow {
 public:
  // Kept open this long after the aircraft's first rest relative to the formation, so that a
  // peak seen through the load cell (the FIR's group delay, ~1 ms at 2 kSPS, and the ADC's
  // conversion average) still falls inside the window; with margin.
  static constexpr double kGraceS = 0.02;

  // Feeds one truth; course_rad = the runway's course at t (0 = north, pi/2 = east; it may turn
  // before the hook with controller.runway.course = "into_wind"), which defines "along-course".
  // Returns whether t lies in the arrest window (from the first hook to end_s() + kGraceS).
  bool observe(const Truth& t, double course_rad);

  // Whether the aircraft's along-course velocity has dropped to the formation's since the hook.
  bool arrested() const { return end_s_ >= 0.0; }
  // Seconds after the first hook when it did; -1 = not arrested (no hook yet, or still moving
  // ahead of the formation at the last truth fed).
  double end_s() const { return end_s_; }
  // Whether any truth fed had a hook engaged (the window opened).
  bool hooked() const { return hooked_; }
  // Raw wire tension's maximum over the truths inside the window, per wire [mr1, mr2]; 0 before
  // the first hook.
  const std::array<double, 2>& peak_tension_n() const { return peak_tension_n_; }

 private:
  bool in_window(const Truth& t, double course_rad);

  double end_s_ = -1.0;
  bool hooked_ = false;
  std::array<double, 2> peak_tension_n_{0.0, 0.0};
};

}  // namespace netrec::sim
