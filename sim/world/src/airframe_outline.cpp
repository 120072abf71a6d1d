// The flying wing's planform and its snag points (airframe_outline.h).
#include "netrec/sim/airframe_outline.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace netrec::sim {

Planform planform_of(const AircraftConfig& aircraft) {
  Planform p;
  p.half_span_m = 0.5 * aircraft.span_m;
  p.x_nose_m = 0.5 * aircraft.root_chord_m;
  p.x_root_te_m = p.x_nose_m - aircraft.root_chord_m;
  p.x_tip_le_m = p.x_nose_m - std::tan(aircraft.sweep_deg * (std::numbers::pi / 180.0)) * p.half_span_m;
  p.x_tip_te_m = p.x_tip_le_m - kTipChordRatio * aircraft.root_chord_m;
  return p;
}

std::vector<Vec3> snag_points_body_m(const Planform& p, double spacing_m, double standoff_m) {
  std::vector<Vec3> points;
  if (!(spacing_m > 0.0)) return points;
  // ceil, less a hair so that a span that divides exactly (1.06 / 0.53) is not bumped up by rounding.
  const int per_side = std::max(1, static_cast<int>(std::ceil(p.half_span_m / spacing_m - 1e-9)));
  points.push_back({p.x_root_te_m - standoff_m, 0.0, 0.0});
  for (int i = 1; i <= per_side; ++i) {
    const double f = static_cast<double>(i) / per_side;
    const double x = p.x_root_te_m + f * (p.x_tip_te_m - p.x_root_te_m) - standoff_m;
    // The tip's trailing corner stands off outward too, like the tip's leading corner below.
    const double y = f * p.half_span_m + (i == per_side ? standoff_m : 0.0);
    points.push_back({x, y, 0.0});
    points.push_back({x, -y, 0.0});
  }
  for (double side : {1.0, -1.0}) points.push_back({p.x_tip_le_m, side * (p.half_span_m + standoff_m), 0.0});
  return points;
}

}  // namespace netrec::sim
