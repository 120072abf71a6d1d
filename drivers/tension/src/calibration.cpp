#include "netrec/tension/calibration.h"

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace netrec::tension {

double code_to_mv_per_v(int32_t code, int pga_gain) {
  return static_cast<double>(code) / 8388608.0 * 1000.0 / static_cast<double>(pga_gain);
}

int32_t mv_per_v_to_code(double mv_per_v, int pga_gain) {
  const double c = std::round(mv_per_v / 1000.0 * pga_gain * 8388608.0);
  if (!(c < 8388607.0)) return 8388607;
  if (c < -8388608.0) return -8388608;
  return static_cast<int32_t>(c);
}

double LoadCellCalibration::force_n(double x) const {
  double f = 0.0;
  for (size_t k = coefficients.size(); k-- > 0;) f = f * x + coefficients[k];  // Horner
  return f;
}

static double derivative(const std::vector<double>& c, double x) {
  double d = 0.0;
  for (size_t k = c.size(); k-- > 1;) d = d * x + static_cast<double>(k) * c[k];
  return d;
}

double LoadCellCalibration::offset_mv_per_v() const {
  if (!valid() || coefficients[1] == 0.0) return 0.0;
  double x = -coefficients[0] / coefficients[1];
  for (int i = 0; i < 20; ++i) {
    const double d = derivative(coefficients, x);
    if (d == 0.0) break;
    const double step = force_n(x) / d;
    x -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return x;
}

double LoadCellCalibration::gain_n_per_mv_per_v() const {
  return valid() ? derivative(coefficients, offset_mv_per_v()) : 0.0;
}

std::optional<LoadCellCalibration> fit_calibration(std::vector<CalibrationPoint> points, int degree,
                                                   const LoadCellCalibration& meta, std::string& error) {
  if (degree < 1 || degree > 5) {
    error = "calibration: polynomial degree must be 1..5, got " + std::to_string(degree);
    return std::nullopt;
  }
  std::set<double> distinct;
  for (const auto& p : points) {
    if (!std::isfinite(p.mv_per_v) || !std::isfinite(p.reference_kg)) {
      error = "calibration: non-finite point";
      return std::nullopt;
    }
    distinct.insert(p.mv_per_v);
  }
  if (static_cast<int>(distinct.size()) < degree + 1) {
    error = "calibration: degree " + std::to_string(degree) + " needs >= " + std::to_string(degree + 1) +
            " distinct readings, got " + std::to_string(distinct.size());
    return std::nullopt;
  }
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd a(n, degree + 1);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    auto& p = points[static_cast<size_t>(i)];
    p.reference_n = p.reference_kg * meta.gravity_mps2;
    double xp = 1.0;
    for (int k = 0; k <= degree; ++k, xp *= p.mv_per_v) a(i, k) = xp;
    b(i) = p.reference_n;
  }
  // Householder QR: well conditioned for mV/V in 0..3 and degree <= 5.
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  LoadCellCalibration cal = meta;
  cal.coefficients.assign(c.data(), c.data() + c.size());
  double ss = 0.0, mx = 0.0;
  for (auto& p : points) {
    p.fitted_n = cal.force_n(p.mv_per_v);
    p.residual_n = p.fitted_n - p.reference_n;
    ss += p.residual_n * p.residual_n;
    mx = std::max(mx, std::abs(p.residual_n));
  }
  cal.points = std::move(points);
  cal.residual_rms_n = std::sqrt(ss / static_cast<double>(n));
  cal.residual_max_abs_n = mx;
  return cal;
}

std::string calibration_to_json(const LoadCellCalibration& c) {
  nlohmann::ordered_json j;
  j["format"] = "netrec-loadcell-calibration/1";
  j["sensor"] = c.sensor;
  j["serial"] = c.serial;
  j["date"] = c.date;
  j["adc"] = {{"part", c.adc}, {"pga_gain", c.pga_gain}};
  j["gravity_mps2"] = c.gravity_mps2;
  j["capacity_n"] = c.capacity_n;
  j["overload_n"] = c.overload_n;
  j["model"] = {{"kind", "polynomial"},
                {"input", "bridge mV/V"},
                {"coefficients", c.coefficients},
                {"offset_mv_per_v", c.offset_mv_per_v()},
                {"gain_n_per_mv_per_v", c.gain_n_per_mv_per_v()}};
  nlohmann::ordered_json pts = nlohmann::ordered_json::array();
  for (const auto& p : c.points)
    pts.push_back({{"reference_kg", p.reference_kg},
                   {"reference_n", p.reference_n},
                   {"mv_per_v", p.mv_per_v},
                   {"fitted_n", p.fitted_n},
                   {"residual_n", p.residual_n}});
  j["points"] = pts;
  j["residual_rms_n"] = c.residual_rms_n;
  j["residual_max_abs_n"] = c.residual_max_abs_n;
  return j.dump(2) + "\n";
}

std::optional<LoadCellCalibration> calibration_from_json(const std::string& text, const std::string& src,
                                                         std::string& error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    error = src + ": not JSON at byte " + std::to_string(e.byte) + ": " + e.what();
    return std::nullopt;
  }
  LoadCellCalibration c;
  std::string field;
  try {
    field = "format";
    if (j.at("format").get<std::string>() != "netrec-loadcell-calibration/1") {
      error = src + ": field 'format' must be \"netrec-loadcell-calibration/1\"";
      return std::nullopt;
    }
    field = "sensor"; c.sensor = j.value("sensor", c.sensor);
    field = "serial"; c.serial = j.value("serial", "");
    field = "date"; c.date = j.at("date").get<std::string>();
    field = "adc.part"; c.adc = j.at("adc").value("part", c.adc);
    field = "adc.pga_gain"; c.pga_gain = j.at("adc").at("pga_gain").get<int>();
    field = "gravity_mps2"; c.gravity_mps2 = j.value("gravity_mps2", kStandardGravity_mps2);
    field = "capacity_n"; c.capacity_n = j.at("capacity_n").get<double>();
    field = "overload_n"; c.overload_n = j.value("overload_n", c.capacity_n);
    field = "model.coefficients"; c.coefficients = j.at("model").at("coefficients").get<std::vector<double>>();
    field = "points";
    if (j.contains("points"))
      for (const auto& p : j.at("points")) {
        CalibrationPoint cp;
        cp.reference_kg = p.at("reference_kg").get<double>();
        cp.reference_n = p.value("reference_n", cp.reference_kg * c.gravity_mps2);
        cp.mv_per_v = p.at("mv_per_v").get<double>();
        cp.fitted_n = p.value("fitted_n", 0.0);
        cp.residual_n = p.value("residual_n", 0.0);
        c.points.push_back(cp);
      }
    field = "residual_rms_n"; c.residual_rms_n = j.value("residual_rms_n", 0.0);
    field = "residual_max_abs_n"; c.residual_max_abs_n = j.value("residual_max_abs_n", 0.0);
  } catch (const nlohmann::json::exception& e) {
    error = src + ": field '" + field + "': " + e.what();
    return std::nullopt;
  }
  const int g = c.pga_gain;
  if (g != 1 && g != 2 && g != 4 && g != 8 && g != 16 && g != 32 && g != 64 && g != 128) {
    error = src + ": field 'adc.pga_gain' must be 1,2,4..128, got " + std::to_string(g);
    return std::nullopt;
  }
  if (c.coefficients.size() < 2 || c.coefficients.size() > 6) {
    error = src + ": field 'model.coefficients' needs 2..6 numbers";
    return std::nullopt;
  }
  for (double v : c.coefficients)
    if (!std::isfinite(v)) {
      error = src + ": field 'model.coefficients' has a non-finite value";
      return std::nullopt;
    }
  if (!(c.capacity_n > 0) || !(c.overload_n > 0)) {
    error = src + ": fields 'capacity_n'/'overload_n' must be > 0";
    return std::nullopt;
  }
  return c;
}

std::optional<LoadCellCalibration> load_calibration(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return calibration_from_json(ss.str(), path, error);
}

bool save_calibration(const LoadCellCalibration& cal, const std::string& path, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot open for writing";
    return false;
  }
  out << calibration_to_json(cal);
  out.flush();
  if (!out) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

ForceReading LoadCellChannel::convert(int32_t code, bool node_tared, std::optional<int32_t> node_tare_code,
                                      bool node_overload, bool node_saturated) const {
  ForceReading r;
  r.mv_per_v = code_to_mv_per_v(code, cal_.pga_gain);
  r.saturated = node_saturated || code >= 8388607 || code <= -8388608;
  if (!cal_.valid()) {
    r.overload = node_overload;
    return r;
  }
  double f_abs;  // absolute load on the cell (for overload), f_out what is reported
  if (node_tared) {
    // The node subtracted its tare code: x_abs = x + x_tare. Without the ack's tare code the
    // zero-load reading of the calibration stands in (exact for a linear cell).
    const double x0 = node_tare_code ? code_to_mv_per_v(*node_tare_code, cal_.pga_gain) : cal_.offset_mv_per_v();
    f_abs = cal_.force_n(r.mv_per_v + x0);
    r.force_n = f_abs - cal_.force_n(x0);
  } else {
    f_abs = cal_.force_n(r.mv_per_v);
    r.force_n = f_abs;
  }
  r.force_n -= host_tare_n_;
  r.overload = node_overload || std::abs(f_abs) > cal_.overload_n;
  return r;
}

}  // namespace netrec::tension
