// Futek LSB200 load-cell channel: ADC code -> bridge mV/V -> force in N.
//
//   mV/V  = code / 2^23 * 1000 / pga_gain        (ADS1220, ratiometric reference = excitation)
//   F [N] = b0 + b1 x + b2 x^2 + ...             x = mV/V, coefficients from a least-squares fit
// Derived for people: offset_mv_per_v (x where F = 0) and gain_n_per_mv_per_v (dF/dx there).
// Calibration files (JSON) keep the date, the reference weights, the fit and its residuals, so
// a bench engineer can see how good a calibration is before flying it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace netrec::tension {

inline constexpr double kStandardGravity_mps2 = 9.80665;

// ADS1220 code -> mV/V at a PGA gain (ratiometric).
double code_to_mv_per_v(int32_t code, int pga_gain);
int32_t mv_per_v_to_code(double mv_per_v, int pga_gain);  // clamped to the 24-bit range

struct CalibrationPoint {
  double reference_kg = 0.0;  // the known mass hung on the cell (0 = unloaded)
  double reference_n = 0.0;   // reference_kg * gravity (filled by fit_calibration)
  double mv_per_v = 0.0;      // averaged bridge reading for that mass
  double fitted_n = 0.0;      // model output at mv_per_v (filled by fit_calibration)
  double residual_n = 0.0;    // fitted_n - reference_n
};

struct LoadCellCalibration {
  std::string sensor = "Futek LSB200";
  std::string serial;
  std::string date;                // ISO 8601 date of the calibration
  std::string adc = "TI ADS1220";
  int pga_gain = 128;
  double gravity_mps2 = kStandardGravity_mps2;  // local g used for the reference weights
  double capacity_n = 222.4;       // rated capacity (LSB200 50 lb)
  double overload_n = 222.4;       // |F| above this is reported as overload
  std::vector<double> coefficients;  // b0, b1, ... (N, N/(mV/V), N/(mV/V)^2 ...)
  std::vector<CalibrationPoint> points;
  double residual_rms_n = 0.0;
  double residual_max_abs_n = 0.0;

  bool valid() const { return coefficients.size() >= 2; }
  double force_n(double mv_per_v) const;  // polynomial
  double offset_mv_per_v() const;         // F(x) = 0 (Newton from the linear estimate)
  double gain_n_per_mv_per_v() const;     // dF/dx at the offset
};

// Least-squares fit of a polynomial of `degree` (1 = offset + gain) through the points
// (reference_kg, mv_per_v). Needs >= degree + 1 distinct points; fills reference_n, fitted_n,
// residual_n and the residual summary. Returns nullopt with `error` set otherwise.
std::optional<LoadCellCalibration> fit_calibration(std::vector<CalibrationPoint> points, int degree,
                                                   const LoadCellCalibration& meta, std::string& error);

// JSON calibration file. load() validates every field and names the bad one.
std::optional<LoadCellCalibration> load_calibration(const std::string& path, std::string& error);
bool save_calibration(const LoadCellCalibration& cal, const std::string& path, std::string& error);
std::string calibration_to_json(const LoadCellCalibration& cal);
std::optional<LoadCellCalibration> calibration_from_json(const std::string& text, const std::string& source,
                                                         std::string& error);

struct ForceReading {
  double mv_per_v = 0.0;
  double force_n = 0.0;
  bool overload = false;   // |force| > overload_n, or the node's overload bit
  bool saturated = false;  // the ADC was at a rail: the true force is unknown (>= shown)
};

// One load-cell channel: calibration + tare. Tare is either the node's (the frame's code
// already has the tare code subtracted; pass tared = true and, if known from the tare ack, the
// tare code) or the host's (tare_here() at the current reading).
class LoadCellChannel {
 public:
  explicit LoadCellChannel(LoadCellCalibration cal) : cal_(std::move(cal)) {}
  ForceReading convert(int32_t code, bool node_tared, std::optional<int32_t> node_tare_code,
                       bool node_overload, bool node_saturated) const;
  // Host-side tare: from now on forces are relative to `reading` (0 N at that load).
  void tare_here(const ForceReading& reading) { host_tare_n_ = reading.force_n; }
  void clear_tare() { host_tare_n_ = 0.0; }
  const LoadCellCalibration& calibration() const { return cal_; }

 private:
  LoadCellCalibration cal_;
  double host_tare_n_ = 0.0;
};

}  // namespace netrec::tension
