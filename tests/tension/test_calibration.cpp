// LSB200 calibration: least-squares fit from synthetic known weights with noise (gain within
// 0.1 %), residual report, JSON file round trip, clear errors for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "netrec/tension/calibration.h"

using namespace netrec::tension;

namespace {
// "True" cell: 2 mV/V at 222.4 N rated (LSB200 50 lb), zero offset 0.0123 mV/V.
constexpr double kRatedN = 222.4, kRatedMvPerV = 2.0, kZero = 0.0123;
constexpr double kGainTrue = kRatedN / kRatedMvPerV;  // N per mV/V
double true_mv(double force_n, double nonlin = 0.0) {
  const double x = force_n / kGainTrue;
  return kZero + x + nonlin * x * x;
}
std::vector<CalibrationPoint> points(double noise_mv, double nonlin, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_mv);
  std::vector<CalibrationPoint> v;
  for (double kg : {0.0, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0})
    for (int rep = 0; rep < 3; ++rep) {
      CalibrationPoint p;
      p.reference_kg = kg;
      p.mv_per_v = true_mv(kg * kStandardGravity_mps2, nonlin) + n(rng);
      v.push_back(p);
    }
  return v;
}
}  // namespace

TEST(Calibration, CodeToMvPerVIsRatiometric) {
  EXPECT_DOUBLE_EQ(code_to_mv_per_v(8388608 / 128, 128), 1000.0 / 128 / 128);
  EXPECT_DOUBLE_EQ(code_to_mv_per_v(-8388608, 128), -1000.0 / 128);
  EXPECT_EQ(mv_per_v_to_code(2.0, 128), 2147484);  // 2 mV/V * 128 * 2^23 / 1000
  EXPECT_EQ(mv_per_v_to_code(100.0, 128), 8388607);
  EXPECT_EQ(mv_per_v_to_code(-100.0, 128), -8388608);
}

TEST(Calibration, LinearFitWithin0p1PercentAndResidualReport) {
  // Noise 20 nV/V: about 10x the ADS1220 noise at 2000 SPS, gain 128, after 64-sample averaging.
  std::string err;
  auto cal = fit_calibration(points(2e-5, 0.0, 7), 1, LoadCellCalibration{}, err);
  ASSERT_TRUE(cal) << err;
  EXPECT_NEAR(cal->gain_n_per_mv_per_v() / kGainTrue, 1.0, 1e-3);
  EXPECT_NEAR(cal->offset_mv_per_v(), kZero, 1e-4);
  // Residuals are fitted - reference at every point, and the summary is their rms / max.
  double ss = 0, mx = 0;
  for (const auto& p : cal->points) {
    EXPECT_DOUBLE_EQ(p.reference_n, p.reference_kg * kStandardGravity_mps2);
    EXPECT_DOUBLE_EQ(p.fitted_n, cal->force_n(p.mv_per_v));
    EXPECT_DOUBLE_EQ(p.residual_n, p.fitted_n - p.reference_n);
    ss += p.residual_n * p.residual_n;
    mx = std::max(mx, std::abs(p.residual_n));
  }
  EXPECT_DOUBLE_EQ(cal->residual_rms_n, std::sqrt(ss / static_cast<double>(cal->points.size())));
  EXPECT_DOUBLE_EQ(cal->residual_max_abs_n, mx);
  // rms residual ~ noise * gain = 2e-5 * 111.2 = 2.2 mN
  EXPECT_GT(cal->residual_rms_n, 0.5e-3);
  EXPECT_LT(cal->residual_rms_n, 5e-3);
  // A reading of 15 kg converts within 0.1 %.
  const double f15 = 15.0 * kStandardGravity_mps2;
  EXPECT_NEAR(cal->force_n(true_mv(f15)) / f15, 1.0, 1e-3);
}

TEST(Calibration, QuadraticFitCapturesNonlinearityTheLinearOneCannot) {
  std::string err;
  const auto pts = points(1e-5, 0.004, 11);  // 0.4 % of full scale bow at rated load
  auto lin = fit_calibration(pts, 1, LoadCellCalibration{}, err);
  auto quad = fit_calibration(pts, 2, LoadCellCalibration{}, err);
  ASSERT_TRUE(lin && quad) << err;
  EXPECT_LT(quad->residual_rms_n, lin->residual_rms_n / 5);
  const double f20 = 20.0 * kStandardGravity_mps2;
  EXPECT_NEAR(quad->force_n(true_mv(f20, 0.004)) / f20, 1.0, 1e-3);
}

TEST(Calibration, RejectsTooFewPointsAndBadDegree) {
  std::string err;
  std::vector<CalibrationPoint> one{{0.0, 0, 0.01, 0, 0}, {0.0, 0, 0.01, 0, 0}};
  EXPECT_FALSE(fit_calibration(one, 1, LoadCellCalibration{}, err));
  EXPECT_NE(err.find("distinct"), std::string::npos);
  EXPECT_FALSE(fit_calibration(points(1e-9, 0, 1), 9, LoadCellCalibration{}, err));
}

TEST(Calibration, JsonFileRoundTripAndFieldErrors) {
  std::string err;
  LoadCellCalibration meta;
  meta.serial = "FSH04121";
  meta.date = "2026-12-12";
  auto cal = fit_calibration(points(2e-5, 0.0, 3), 1, meta, err);
  ASSERT_TRUE(cal) << err;
  const auto path = std::filesystem::temp_directory_path() / ("netrec_cal_" + std::to_string(::getpid()) + ".json");
  ASSERT_TRUE(save_calibration(*cal, path.string(), err)) << err;
  auto back = load_calibration(path.string(), err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->serial, "FSH04121");
  EXPECT_EQ(back->date, "2026-12-12");
  EXPECT_EQ(back->coefficients, cal->coefficients);
  ASSERT_EQ(back->points.size(), cal->points.size());
  EXPECT_EQ(back->points[5].residual_n, cal->points[5].residual_n);
  EXPECT_EQ(back->residual_rms_n, cal->residual_rms_n);
  std::filesystem::remove(path);

  auto bad = [&](const std::string& text) {
    EXPECT_FALSE(calibration_from_json(text, "cal.json", err)) << text;
    return err;
  };
  EXPECT_NE(bad("{").find("not JSON"), std::string::npos);
  EXPECT_NE(bad(R"({"format":"netrec-loadcell-calibration/1"})").find("'date'"), std::string::npos);
  EXPECT_NE(bad(R"({"format":"netrec-loadcell-calibration/1","date":"x","adc":{"pga_gain":3},"capacity_n":1,)"
                R"("model":{"coefficients":[0,1]}})")
                .find("pga_gain"),
            std::string::npos);
  EXPECT_NE(bad(R"({"format":"netrec-loadcell-calibration/1","date":"x","adc":{"pga_gain":128},"capacity_n":1,)"
                R"("model":{"coefficients":[0]}})")
                .find("coefficients"),
            std::string::npos);
  EXPECT_NE(bad(R"({"format":"other"})").find("'format'"), std::string::npos);
}

TEST(LoadCellChannel, OverloadTareAndSaturation) {
  LoadCellCalibration cal;
  cal.coefficients = {-kZero * kGainTrue, kGainTrue};
  cal.overload_n = 222.4;
  LoadCellChannel ch(cal);
  const int32_t at_100n = mv_per_v_to_code(true_mv(100.0), 128);
  auto r = ch.convert(at_100n, false, std::nullopt, false, false);
  EXPECT_NEAR(r.force_n, 100.0, 0.01);
  EXPECT_FALSE(r.overload);
  r = ch.convert(mv_per_v_to_code(true_mv(230.0), 128), false, std::nullopt, false, false);
  EXPECT_TRUE(r.overload);
  r = ch.convert(8388607, false, std::nullopt, false, false);
  EXPECT_TRUE(r.saturated && r.overload);
  // Node tare at 40 N (rigging weight): frames carry code - tare_code.
  const int32_t tare = mv_per_v_to_code(true_mv(40.0), 128);
  r = ch.convert(at_100n - tare, true, tare, false, false);
  EXPECT_NEAR(r.force_n, 60.0, 0.01);
  r = ch.convert(at_100n - tare, true, std::nullopt, false, false);  // ack missed: calibration zero
  EXPECT_NEAR(r.force_n, 60.0, 0.01);
  // Overload judges the absolute load, not the tared one.
  r = ch.convert(mv_per_v_to_code(true_mv(230.0), 128) - tare, true, tare, false, false);
  EXPECT_TRUE(r.overload);
  // Host tare.
  ch.tare_here(ch.convert(at_100n, false, std::nullopt, false, false));
  EXPECT_NEAR(ch.convert(at_100n, false, std::nullopt, false, false).force_n, 0.0, 1e-9);
}
