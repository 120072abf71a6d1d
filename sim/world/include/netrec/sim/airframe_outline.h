// The flying wing's planform, one geometry for its collision hull and for the points where it
// snags the net (pure math, body frame: x forward, y right, z down, origin at the CoM).
//
// Snags: the paper's catch is perfectly inelastic — the aircraft and the net stick together
// (§IV-B, eq. 21–24). The hooks on the nose and leading edges (hooks.points_body_m) hold the
// front only; with them alone the captured aircraft pitches up 90–180° and flies as a kite in the
// slack net, and falls back into it (docs/SIMULATOR.md "Convergence" (b), (i)). A mesh closing
// behind the aircraft wraps the wing and catches on its trailing edge, the elevons and the tips
// (a net has no contact with the hull here, so the net passing the outline is where it would
// have wrapped it). Those snag points sit on the trailing edge and the tips, `standoff_m`
// outside the outline like the hooks, at most `spacing_m` apart along the span. With them the
// aircraft still climbs after the arrest (a netted wing keeps its lift here), but net and
// aircraft fall back together and the peak is the arrest's (Convergence (i)).
#pragma once

#include <vector>

#include "netrec/sim/sim_config.h"

namespace netrec::sim {

struct Planform {
  double half_span_m = 0.0;
  double x_nose_m = 0.0;     // leading edge at the root
  double x_root_te_m = 0.0;  // trailing edge at the root
  double x_tip_le_m = 0.0;   // leading edge at the tips
  double x_tip_te_m = 0.0;   // trailing edge at the tips
};

// The X8-class planform of `aircraft`: the root chord centred on the CoM, the leading edge swept
// by sweep_deg, the tip chord kTipChordRatio of the root chord.
inline constexpr double kTipChordRatio = 0.45;
// How far the hooks of the default hooks.points_body_m, and the snag points, stand off the hull's edge.
inline constexpr double kHookStandoffM = 0.03;
Planform planform_of(const AircraftConfig& aircraft);

// The snag points: the root trailing edge, ceil(half_span / spacing_m) points per side along the
// trailing edge to the tip, and the two tip leading edges. spacing_m <= 0: none.
std::vector<Vec3> snag_points_body_m(const Planform& planform, double spacing_m, double standoff_m);

}  // namespace netrec::sim
