// The flying wing's planform and its snag points (sim/world/include/netrec/sim/airframe_outline.h)
// against the X8 planform worked by hand: span 2.12 m, root chord 0.70 m, 30 deg sweep.
#include <gtest/gtest.h>

#include <cmath>

#include "netrec/sim/airframe_outline.h"
#include "netrec/sim/sim_config.h"

using namespace netrec::sim;

namespace {

// Distance of (x, y) behind the trailing edge's line, from the root to the tip (positive = aft).
double aft_of_trailing_edge_m(const Planform& p, double x, double y) {
  const double f = std::abs(y) / p.half_span_m;
  return p.x_root_te_m + f * (p.x_tip_te_m - p.x_root_te_m) - x;
}

}  // namespace

TEST(AirframeOutline, PlanformOfTheX8) {
  const Planform p = planform_of(AircraftConfig{});
  EXPECT_DOUBLE_EQ(p.half_span_m, 1.06);
  EXPECT_DOUBLE_EQ(p.x_nose_m, 0.35);
  EXPECT_DOUBLE_EQ(p.x_root_te_m, -0.35);
  EXPECT_NEAR(p.x_tip_le_m, 0.35 - 1.06 / std::sqrt(3.0), 1e-12);  // tan 30 deg = 1/sqrt 3
  EXPECT_NEAR(p.x_tip_te_m, p.x_tip_le_m - 0.45 * 0.70, 1e-12);
}

TEST(AirframeOutline, SnagPointsRunAlongTheTrailingEdgeAndTheTips) {
  const Planform p = planform_of(AircraftConfig{});
  const double standoff = 0.03;
  const auto pts = snag_points_body_m(p, 0.30, standoff);
  // ceil(1.06 / 0.30) = 4 per side, the root's, and the two tip leading edges.
  ASSERT_EQ(pts.size(), 1u + 2u * 4u + 2u);
  EXPECT_NEAR(pts[0][0], -0.35 - standoff, 1e-12);
  EXPECT_EQ(pts[0][1], 0.0);
  double last_y = 0.0;
  for (std::size_t i = 1; i + 2 < pts.size(); i += 2) {
    // Mirrored pairs, each standing off behind the trailing edge, no more than 0.30 m apart.
    EXPECT_EQ(pts[i][0], pts[i + 1][0]);
    EXPECT_EQ(pts[i][1], -pts[i + 1][1]);
    EXPECT_EQ(pts[i][2], 0.0);
    EXPECT_NEAR(aft_of_trailing_edge_m(p, pts[i][0], std::min(pts[i][1], p.half_span_m)), standoff, 1e-12);
    EXPECT_LE(std::min(pts[i][1], p.half_span_m) - last_y, 0.30 + 1e-12);
    last_y = pts[i][1];
  }
  // The tip's trailing corner stands off outboard too; then the tips' leading corners.
  EXPECT_NEAR(pts[pts.size() - 3][1], -(p.half_span_m + standoff), 1e-12);
  EXPECT_NEAR(pts[pts.size() - 2][0], p.x_tip_le_m, 1e-12);
  EXPECT_NEAR(pts[pts.size() - 2][1], p.half_span_m + standoff, 1e-12);
  EXPECT_NEAR(pts[pts.size() - 1][1], -(p.half_span_m + standoff), 1e-12);
}

TEST(AirframeOutline, SpacingSetsTheCountAndZeroTurnsSnagsOff) {
  const Planform p = planform_of(AircraftConfig{});
  EXPECT_TRUE(snag_points_body_m(p, 0.0, 0.03).empty());
  EXPECT_EQ(snag_points_body_m(p, 1.06, 0.03).size(), 1u + 2u + 2u);      // exactly one per side
  EXPECT_EQ(snag_points_body_m(p, 0.15, 0.03).size(), 1u + 2u * 8u + 2u);  // ceil(7.07) = 8
  EXPECT_EQ(snag_points_body_m(p, 5.0, 0.03).size(), 1u + 2u + 2u);
}
