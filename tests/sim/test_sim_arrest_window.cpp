// sim::ArrestWindow fed synthetic truths at 1 kHz: the window opens at the first hook, closes
// kGraceS after the aircraft's along-course speed first drops to the formation's, counts nothing
// outside it, and follows the course it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "netrec/sim/arrest_window.h"

using netrec::sim::ArrestWindow;
using netrec::sim::Truth;

namespace {

constexpr int kHookStep = 1000;  // the first hook at t = 1 s

// One truth per ms, step k. The aircraft flies at 15 m/s along `along` (a unit vector north/east)
// until the hook, then slows by 0.04 m/s per ms: 7.0 m/s at k = 1200, 0.2 s after the hook, just
// below the formation's 7.02 m/s (the mean of 6.92 and 7.12). `cross` is added to the aircraft's
// velocity (a component the course must ignore). tension_n(k) is both wires' tension.
Truth truth_at(int k, bool hook, std::array<double, 2> along, std::array<double, 2> cross,
               const std::function<double(int)>& tension_n) {
  Truth t;
  t.t_s = 0.001 * k;
  t.first_hook_t_s = hook && k >= kHookStep ? 1.0 : -1.0;
  const double v_mps = hook && k >= kHookStep ? 15.0 - 0.04 * (k - kHookStep) : 15.0;
  t.aircraft.velocity_ned_mps = {v_mps * along[0] + cross[0], v_mps * along[1] + cross[1], 0.0};
  t.multirotors[0].velocity_ned_mps = {6.92 * along[0], 6.92 * along[1], 0.0};
  t.multirotors[1].velocity_ned_mps = {7.12 * along[0], 7.12 * along[1], 0.0};
  for (auto& w : t.wires) w.tension_n = tension_n(k);
  return t;
}

// 200 N before the hook (not the arrest), 150 N at the arrest's height, a later 400 N snap.
double tension_profile_n(int k) {
  if (k == 500) return 200.0;
  if (k == 1100) return 150.0;
  if (k == 1300) return 400.0;
  return k >= kHookStep ? 50.0 : 10.0;
}

}  // namespace

TEST(ArrestWindow, OpensAtTheHookAndClosesTheGraceAfterTheAircraftStops) {
  ArrestWindow w;
  for (int k = 1; k <= 2000; ++k) {
    const bool in = w.observe(truth_at(k, true, {1, 0}, {0, 0}, tension_profile_n), 0.0);
    if (k < kHookStep) {
      EXPECT_FALSE(in) << k;
    }
    if (k >= kHookStep && k <= 1219) {
      EXPECT_TRUE(in) << k;  // until 0.2 s + kGraceS after the hook
    }
    if (k >= 1221) {
      EXPECT_FALSE(in) << k;
    }
    if (k == 1199) {
      EXPECT_FALSE(w.arrested());  // 7.04 m/s: still ahead of the formation
    }
  }
  ASSERT_TRUE(w.arrested());
  EXPECT_TRUE(w.hooked());
  EXPECT_NEAR(w.end_s(), 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(ArrestWindow::kGraceS, 0.02);
}

TEST(ArrestWindow, CountsTheArrestsPeakNotAnEarlierOrLaterOne) {
  ArrestWindow w;
  for (int k = 1; k <= 2000; ++k) w.observe(truth_at(k, true, {1, 0}, {0, 0}, tension_profile_n), 0.0);
  // The 200 N before the hook and the 400 N snap 0.3 s after it are outside the window.
  EXPECT_DOUBLE_EQ(w.peak_tension_n()[0], 150.0);
  EXPECT_DOUBLE_EQ(w.peak_tension_n()[1], 150.0);
}

TEST(ArrestWindow, WithoutAHookNothingIsArrested) {
  ArrestWindow w;
  for (int k = 1; k <= 2000; ++k) EXPECT_FALSE(w.observe(truth_at(k, false, {1, 0}, {0, 0}, tension_profile_n), 0.0));
  EXPECT_FALSE(w.hooked());
  EXPECT_FALSE(w.arrested());
  EXPECT_EQ(w.end_s(), -1.0);
  EXPECT_EQ(w.peak_tension_n()[0], 0.0);
  EXPECT_EQ(w.peak_tension_n()[1], 0.0);
}

TEST(ArrestWindow, AlongCourseIsTheRunwaysCourse) {
  // Flying east with 50 m/s northward on top: on an east runway (course pi/2) the northward
  // part is cross-course and the arrest ends at 0.2 s; on a north runway the aircraft never
  // slows to the formation (which then has no along-course speed at all).
  ArrestWindow east, north;
  for (int k = 1; k <= 2000; ++k) {
    const Truth t = truth_at(k, true, {0, 1}, {50, 0}, tension_profile_n);
    east.observe(t, M_PI / 2);
    north.observe(t, 0.0);
  }
  ASSERT_TRUE(east.arrested());
  EXPECT_NEAR(east.end_s(), 0.2, 1e-9);
  EXPECT_FALSE(north.arrested());
  EXPECT_TRUE(north.hooked());
  EXPECT_DOUBLE_EQ(north.peak_tension_n()[0], 400.0);  // still open: the later snap is inside
}
