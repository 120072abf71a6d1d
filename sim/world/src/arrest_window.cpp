#include "netrec/sim/arrest_window.h"

#include <algorithm>
#include <cmath>

namespace netrec::sim {

bool ArrestWindow::observe(const Truth& t, double course_rad) {
  const bool in = in_window(t, course_rad);
  if (in) {
    for (std::size_t i = 0; i < 2; ++i) peak_tension_n_[i] = std::max(peak_tension_n_[i], t.wires[i].tension_n);
  }
  return in;
}

bool ArrestWindow::in_window(const Truth& t, double course_rad) {
  if (t.first_hook_t_s < 0.0) return false;
  hooked_ = true;
  const double since_hook_s = t.t_s - t.first_hook_t_s;
  if (end_s_ >= 0.0) return since_hook_s <= end_s_ + kGraceS;
  const double c = std::cos(course_rad), s = std::sin(course_rad);  // only until the arrest ends
  auto along = [&](const std::array<double, 3>& v) { return c * v[0] + s * v[1]; };
  const double formation_mps =
      0.5 * (along(t.multirotors[0].velocity_ned_mps) + along(t.multirotors[1].velocity_ned_mps));
  if (along(t.aircraft.velocity_ned_mps) <= formation_mps) end_s_ = since_hook_s;
  return true;
}

}  // namespace netrec::sim
