#include "netrec/runner/bundle_writer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>

#include "netrec/bundle/time_alignment.h"
#include "netrec/can/candump.h"
#include "netrec/dataflash/dataflash_writer.h"
#include "netrec/geodesy/wgs84.h"
#include "netrec/gnss/gnss_decoder.h"
#include "netrec/runner/output_files.h"
#ifdef NETREC_HAVE_MAVLINK
#include "netrec/mavlink/frame.h"
#include "netrec/mavlink/messages.h"
#include "netrec/mavlink/tlog.h"
#endif

namespace netrec::runner {
namespace {
namespace fs = std::filesystem;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kG = 9.80665;
constexpr uint32_t kNodeIdMask = 0x00F;  // sensor-node DBC: the low id bits carry the node id
constexpr double kPosPeriodS = 0.1, kRcouPeriodS = 0.1;
constexpr double kSystemTimePeriodS = 1.0;  // SYSTEM_TIME and HEARTBEAT, as ArduPilot streams them

// ArduPilot GPS status from the receiver's solution (AP_GPS::GPS_Status).
int ardupilot_gps_status(const gnss::NavPvt& p) {
  if (!p.gnssFixOk() || p.fixType < 2) return 1;
  if (p.carrSoln() == 2) return 6;
  if (p.carrSoln() == 1) return 5;
  if (p.diffSoln()) return 4;
  return p.fixType >= 3 ? 3 : 2;
}

std::string toml_num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.9f", v);
  return b;
}

struct Vehicle {
  int id = 0;
  std::string role;
  DeviceClock autopilot, logger;
  dataflash::DataFlashWriter df;
  std::unique_ptr<AppendFile> df_file, can_file, gnss_file;
  gnss::GnssDecoder decoder;
  double next_pos_s = 0, next_rcou_s = 0;
#ifdef NETREC_HAVE_MAVLINK
  DeviceClock station;  // the ground station's wall clock that stamps the tlog
  std::unique_ptr<mavlink::TlogWriter> tlog;
  uint8_t mav_seq = 0;
  double next_systime_s = 0;
#endif
};
}  // namespace

struct BundleWriter::Impl {
  const Scenario& sc;
  fs::path run_dir, dir;
  uint64_t seed;
  std::array<Vehicle, 3> v;
  std::optional<geodesy::NedFrame> frame;
  int64_t origin_gps_us = 0;
  std::string gnss_ext;

  Impl(const Scenario& s, const std::string& rd, uint64_t sd) : sc(s), run_dir(rd), dir(fs::path(rd) / "bundle"), seed(sd) {
    const auto& o = sc.sim.world.origin;
    frame.emplace(geodesy::geodetic_from_deg(o.lat_deg, o.lon_deg, o.height_m));
    const auto& gc = sc.sim.sensors.gnss;
    origin_gps_us = static_cast<int64_t>(gc.gps_week) * 604800000000LL + static_cast<int64_t>(std::llround(gc.gps_tow_start_s * 1e6));
    gnss_ext = sc.hil.gnss_format == "rtklib" ? ".pos" : ".ubx";
    // Clock errors from the seed: offsets of seconds, drifts of tens of ppm, either sign.
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 15);
    std::uniform_real_distribution<double> off(1.0, 6.0), drift(10.0, 60.0), boot(30.0, 240.0);
    auto sign = [&rng]() { return (rng() & 1) ? 1.0 : -1.0; };
    for (int k = 0; k < 3; ++k) {
      auto& x = v[static_cast<size_t>(k)];
      x.id = k;
      x.role = k == 0 ? "fw" : (k == 1 ? "mr1" : "mr2");
      fs::create_directories(dir / x.role);
      x.gnss_file = std::make_unique<AppendFile>((dir / x.role / ("gnss" + gnss_ext)).string(), /*group_commit=*/true);
      if (k == 0) continue;
      x.autopilot = {-boot(rng), sign() * drift(rng)};  // TimeUS = 0 at boot, boot_s before the run
      x.logger = {sign() * off(rng), sign() * drift(rng)};
      x.df_file = std::make_unique<AppendFile>((dir / x.role / "00000001.BIN").string(), /*group_commit=*/true);
      x.can_file = std::make_unique<AppendFile>((dir / x.role / "candump.log").string(), /*group_commit=*/true);
      x.df.write_header(time_us(x, 0.0));
      x.df.write("MSG", {static_cast<double>(time_us(x, 0.0)), std::string("ArduCopter V4.3.7 (netrec-hil simulated)")});
      x.df.write("MSG", {static_cast<double>(time_us(x, 0.0)), std::string("Frame: OCTA/X")});
      const double t0 = static_cast<double>(time_us(x, 0.0));
      for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{
               {"SYSID_THISMAV", k}, {"FRAME_CLASS", 3}, {"GPS_TYPE", 2}, {"GPS_DELAY_MS", gc.latency_s * 1e3},
               {"GPS_POS1_X", gc.antenna_body_m[0]}, {"GPS_POS1_Y", gc.antenna_body_m[1]}, {"GPS_POS1_Z", gc.antenna_body_m[2]},
               {"LOG_BITMASK", 176126}, {"INS_LOG_BAT_MASK", 0}}) {
        x.df.write("PARM", {t0, name, value});
      }
      flush(x);
    }
#ifdef NETREC_HAVE_MAVLINK
    // Drawn after the other clocks, so that those stay what they were before tlogs existed.
    for (int k = 1; k <= 2; ++k) {
      auto& x = v[static_cast<size_t>(k)];
      x.station = {sign() * off(rng), sign() * drift(rng)};
      x.tlog = std::make_unique<mavlink::TlogWriter>((dir / x.role / "telemetry.tlog").string());
    }
#endif
  }

#ifdef NETREC_HAVE_MAVLINK
  // UTC µs of run time t: on the GPS scale exactly, or as a device clock reads it.
  int64_t utc_us(double t_s, const DeviceClock* c = nullptr) const {
    double err_us = 0;
    if (c) err_us = (c->offset_s + c->drift_ppm * 1e-6 * t_s) * 1e6;
    return bundle::unix_from_gps_us(origin_gps_us + static_cast<int64_t>(std::llround(t_s * 1e6)), sc.sim.sensors.gnss.leap_seconds) +
           static_cast<int64_t>(std::llround(err_us));
  }
  // One record of the multirotor's tlog: the autopilot's message as the station logs it at t_s.
  template <typename T>
  void tlog_write(Vehicle& x, double t_s, const T& msg) {
    const auto sysid = static_cast<uint8_t>(x.id + 1);  // netrec's MAVLink map: fw 1, mr1 2, mr2 3
    const auto bytes = mavlink::encode_v2(x.mav_seq++, sysid, 1, mavlink::MsgTraits<T>::id, mavlink::pack(msg));
    x.tlog->write(utc_us(t_s, &x.station), bytes);
  }
  static uint32_t boot_ms(const Vehicle& x, double t_s) { return static_cast<uint32_t>(time_us(x, t_s) / 1000); }
  void tlog_periodic(Vehicle& x, double t_s) {
    if (t_s < x.next_systime_s) return;
    x.next_systime_s += kSystemTimePeriodS;
    mavlink_heartbeat_t hb{};
    hb.type = MAV_TYPE_OCTOROTOR;
    hb.autopilot = MAV_AUTOPILOT_ARDUPILOTMEGA;
    hb.base_mode = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | MAV_MODE_FLAG_SAFETY_ARMED;
    hb.custom_mode = 4;  // GUIDED
    hb.system_status = MAV_STATE_ACTIVE;
    hb.mavlink_version = 3;
    tlog_write(x, t_s, hb);
    mavlink_system_time_t st{};
    st.time_unix_usec = static_cast<uint64_t>(utc_us(t_s));  // the autopilot's GPS-derived UTC
    st.time_boot_ms = boot_ms(x, t_s);
    tlog_write(x, t_s, st);
  }
#endif

  // The autopilot's TimeUS at run time t (boot clock, drifting).
  static int64_t time_us(const Vehicle& x, double t_s) {
    return static_cast<int64_t>(std::llround((t_s - x.autopilot.offset_s) * (1.0 + x.autopilot.drift_ppm * 1e-6) * 1e6));
  }
  void flush(Vehicle& x) {
    const auto b = x.df.take();
    x.df_file->write(b.data(), b.size());
  }

  void observe(const sim::SensorBatch& b, const sim::Truth& truth) {
    for (const auto& g : b.gnss) {
      if (g.vehicle < 0 || g.vehicle > 2) continue;
      auto& x = v[static_cast<size_t>(g.vehicle)];
      x.gnss_file->write(g.bytes.data(), g.bytes.size());
      if (g.vehicle == 0) continue;
      std::vector<gnss::DecodedMessage> msgs;
      x.decoder.feed(g.bytes, g.t_s, msgs);
      for (const auto& m : msgs) {
        const auto* p = std::get_if<gnss::NavPvt>(&m.msg);
        const auto gps_us = bundle::receiver_gps_time_us(m, sc.sim.sensors.gnss.leap_seconds);
        if (!p || !gps_us) continue;  // RTKLIB output: the autopilot logs no GPS from it
        const double spd = std::hypot(p->velN, p->velE) * 1e-3;
#ifdef NETREC_HAVE_MAVLINK
        mavlink_gps_raw_int_t gr{};
        gr.time_usec = static_cast<uint64_t>(bundle::unix_from_gps_us(*gps_us, sc.sim.sensors.gnss.leap_seconds));
        gr.fix_type = static_cast<uint8_t>(ardupilot_gps_status(*p));  // AP_GPS status = GPS_FIX_TYPE
        gr.lat = p->lat;
        gr.lon = p->lon;
        gr.alt = p->hMSL;
        gr.eph = gr.epv = UINT16_MAX;
        gr.vel = static_cast<uint16_t>(std::min(std::hypot(p->velN, p->velE) * 0.1, 65534.0));
        gr.cog = static_cast<uint16_t>(std::fmod(p->headMot * 1e-3 + 36000.0, 36000.0));
        gr.satellites_visible = p->numSV;
        tlog_write(x, g.t_s, gr);
#endif
        x.df.write("GPS", {static_cast<double>(time_us(x, g.t_s)), 0.0, static_cast<double>(ardupilot_gps_status(*p)),
                           static_cast<double>(*gps_us % 604800000000LL / 1000), static_cast<double>(*gps_us / 604800000000LL),
                           static_cast<double>(p->numSV), p->pDOP * 0.01, p->lat * 1e-7, p->lon * 1e-7, p->hMSL * 1e-3, spd,
                           std::fmod(p->headMot * 1e-5 + 360.0, 360.0), p->velD * 1e-3, 0.0, 1.0});
      }
    }
    for (const auto& a : b.attitude) {
      if (a.vehicle < 1 || a.vehicle > 2) continue;
      auto& x = v[static_cast<size_t>(a.vehicle)];
      const double t = static_cast<double>(time_us(x, a.t_s));
      const double r = a.euler_rpy_rad[0] * kRadToDeg, p = a.euler_rpy_rad[1] * kRadToDeg;
      const double y = std::fmod(a.euler_rpy_rad[2] * kRadToDeg + 360.0, 360.0);
      x.df.write("ATT", {t, r, r, p, p, y, y, 0.0, 0.0, 3.0});
#ifdef NETREC_HAVE_MAVLINK
      tlog_periodic(x, a.t_s);
      mavlink_attitude_t at{};
      at.time_boot_ms = boot_ms(x, a.t_s);
      at.roll = static_cast<float>(a.euler_rpy_rad[0]);
      at.pitch = static_cast<float>(a.euler_rpy_rad[1]);
      at.yaw = static_cast<float>(std::remainder(a.euler_rpy_rad[2], 2 * std::numbers::pi));
      at.rollspeed = static_cast<float>(a.angular_rate_body_radps[0]);
      at.pitchspeed = static_cast<float>(a.angular_rate_body_radps[1]);
      at.yawspeed = static_cast<float>(a.angular_rate_body_radps[2]);
      tlog_write(x, a.t_s, at);
#endif
      // Gravity in the body frame (what a resting accelerometer reads), from the reported attitude.
      const double sr = std::sin(a.euler_rpy_rad[0]), cr = std::cos(a.euler_rpy_rad[0]);
      const double sp = std::sin(a.euler_rpy_rad[1]), cp = std::cos(a.euler_rpy_rad[1]);
      const auto& w = a.angular_rate_body_radps;
      x.df.write("IMU", {t, 0.0, w[0], w[1], w[2], kG * sp, -kG * sr * cp, -kG * cr * cp, 0.0, 0.0, 25.0, 1.0, 1.0, 1000.0, 1000.0});
    }
    for (int k = 1; k <= 2; ++k) {
      auto& x = v[static_cast<size_t>(k)];
      const auto& mr = truth.multirotors[k - 1];
      if (truth.t_s >= x.next_pos_s) {
        x.next_pos_s += kPosPeriodS;
        const auto g = frame->geodetic_from_ned({mr.position_ned_m[0], mr.position_ned_m[1], mr.position_ned_m[2]});
        const double h = g.h_m, rel = -mr.position_ned_m[2];
        x.df.write("POS", {static_cast<double>(time_us(x, truth.t_s)), g.lat_rad * kRadToDeg, g.lon_rad * kRadToDeg, h, rel, rel});
      }
      if (truth.t_s >= x.next_rcou_s) {
        x.next_rcou_s += kRcouPeriodS;
        const auto& th = mr.thrust_ned_n;
        const double max_n = sc.sim.multirotor.thrust_to_hover_ratio * sc.sim.multirotor.mass_kg * kG;
        const double pwm = 1000.0 + 1000.0 * std::clamp(std::sqrt(th[0] * th[0] + th[1] * th[1] + th[2] * th[2]) / max_n, 0.0, 1.0);
        std::array<double, 15> num{};
        num[0] = static_cast<double>(time_us(x, truth.t_s));
        for (int c = 0; c < 14; ++c) num[static_cast<size_t>(c) + 1] = c < sc.sim.multirotor.motor_count ? std::round(pwm) : 0.0;
        x.df.write("RCOU", std::vector<dataflash::Value>(num.begin(), num.end()));
      }
      flush(x);
    }
  }

  void can_line(const std::string& line) {
    std::string reason;
    std::string_view l(line);
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.remove_suffix(1);
    auto f = can::parse_candump_line(l, reason);
    if (!f) return;
    const uint32_t node = f->frame.id & kNodeIdMask;
    if (node < 1 || node > 2) return;
    auto& x = v[node];
    // The logger's wall clock: UTC of the true time, off by offset_s and drifting.
    const double t_s = static_cast<double>(f->t_us) * 1e-6;
    const double err_us = (x.logger.offset_s + x.logger.drift_ppm * 1e-6 * t_s) * 1e6;
    f->t_us = bundle::unix_from_gps_us(origin_gps_us + f->t_us, sc.sim.sensors.gnss.leap_seconds) + static_cast<int64_t>(std::llround(err_us));
    const std::string out = can::format_candump_line(*f) + "\n";
    x.can_file->write(out.data(), out.size());
  }

  void commit() {
    for (auto& x : v)
      for (auto* f : {x.gnss_file.get(), x.df_file.get(), x.can_file.get()})
        if (f) f->commit();
  }

  nlohmann::json close() {
    for (auto& x : v) {
      if (x.gnss_file) x.gnss_file->close();
      if (x.df_file) x.df_file->close();
      if (x.can_file) x.can_file->close();
#ifdef NETREC_HAVE_MAVLINK
      if (x.tlog) x.tlog->flush();
#endif
    }
    const auto& gc = sc.sim.sensors.gnss;
    const auto& ec = sc.sim.sensors.encoder;
    const auto& o = sc.sim.world.origin;
    std::string t = "# The files a real flight of this run would leave (netrec-hil; docs/REPLAY.md).\n"
                    "# Replay: netrec-replay " + (run_dir / "bundle.toml").string() + " --json\n[bundle]\n";
    t += "name = \"" + sc.meta.name + "\"\nleap_seconds = " + std::to_string(gc.leap_seconds) + "\n";
    t += "origin_gps_s = " + toml_num(static_cast<double>(origin_gps_us) * 1e-6) + "  # the run's t = 0\n";
    t += "attitude = \"hold\"  # as flown: each attitude sample held until the next (reproduces the run)\n";
    t += "config = \"scenario.toml\"\nreference = \"summary.json\"\n";
    t += "origin = { lat_deg = " + toml_num(o.lat_deg) + ", lon_deg = " + toml_num(o.lon_deg) + ", height_m = " + toml_num(o.height_m) + " }\n";
    const std::string lever = "lever_arm_m = [" + toml_num(gc.antenna_body_m[0]) + ", " + toml_num(gc.antenna_body_m[1]) + ", " +
                              toml_num(gc.antenna_body_m[2]) + "]\n";
    const std::string kind = gnss_ext == ".pos" ? "rtklib" : "ubx";
    nlohmann::json clocks;
    for (const auto& x : v) {
      t += "\n[" + x.role + "]\n" + kind + " = \"bundle/" + x.role + "/gnss" + gnss_ext + "\"\n" + lever;
      if (x.id > 0) {
        t += "dataflash = \"bundle/" + x.role + "/00000001.BIN\"\ncandump = \"bundle/" + x.role + "/candump.log\"\n";
#ifdef NETREC_HAVE_MAVLINK
        t += "tlog = \"bundle/" + x.role + "/telemetry.tlog\"  # attitude from it only without the dataflash line\n";
#endif
        t += "calibration = \"cal_wire" + std::to_string(x.id) + ".json\"\n";
        t += "gimbal = { zero1_deg = " + toml_num(ec.a1_zero_deg) + ", zero2_deg = " + toml_num(ec.a2_zero_deg) +
             ", sign1 = " + toml_num(ec.a1_sign) + ", sign2 = " + toml_num(ec.a2_sign) + " }\n";
        t += "[" + x.role + ".clock.candump]  # the logger's NTP error at t = 0 (chrony tracking log)\noffset_s = " +
             toml_num(x.logger.offset_s) + "\ndrift_ppm = " + toml_num(x.logger.drift_ppm) + "\n";
        t += "[" + x.role + ".clock.dataflash]\ngps_lag_s = " + toml_num(gc.latency_s) + "  # GPS_DELAY_MS\n";
#ifdef NETREC_HAVE_MAVLINK
        t += "[" + x.role + ".clock.tlog]  # clock fitted from SYSTEM_TIME; GPS_RAW_INT is checked against it\ngps_lag_s = " +
             toml_num(gc.latency_s) + "\n";
        clocks[x.role]["tlog"] = {{"offset_s", x.station.offset_s}, {"drift_ppm", x.station.drift_ppm}};
#endif
        // The autopilot clock in the alignment's convention: local - GPS at the origin.
        clocks[x.role]["dataflash"] = {{"offset_s", -x.autopilot.offset_s * (1.0 + x.autopilot.drift_ppm * 1e-6) -
                                                         static_cast<double>(origin_gps_us) * 1e-6},
                                       {"drift_ppm", x.autopilot.drift_ppm},
                                       {"boot_before_run_s", -x.autopilot.offset_s}};
        clocks[x.role]["candump"] = {{"offset_s", x.logger.offset_s}, {"drift_ppm", x.logger.drift_ppm}};
      }
      t += "[" + x.role + ".clock." + kind + "]\nlatency_s = " + toml_num(gc.latency_s) + "\n";
    }
    std::ofstream f(run_dir / "bundle.toml");
    f << t;
    if (!f) throw std::runtime_error((run_dir / "bundle.toml").string() + ": cannot write");
    return {{"dir", "bundle"}, {"manifest", "bundle.toml"}, {"clocks", clocks}};
  }
};

BundleWriter::BundleWriter(const Scenario& sc, const std::string& run_dir, uint64_t seed)
    : impl_(std::make_unique<Impl>(sc, run_dir, seed)) {}
BundleWriter::~BundleWriter() = default;
void BundleWriter::observe(const sim::SensorBatch& b, const sim::Truth& t) { impl_->observe(b, t); }
void BundleWriter::can_line(const std::string& line) { impl_->can_line(line); }
void BundleWriter::commit() { impl_->commit(); }
nlohmann::json BundleWriter::close() { return impl_->close(); }

}  // namespace netrec::runner
