// The controller's MAVLink pieces without a network: telemetry decoding (vehicle map, fix types,
// named status faults), the heartbeat watchdog in the input assembler, the setpoint messages
// (type_mask, frame, values from F_i), the wave-off command sequence, and the simulator's GUIDED
// tracking and timeouts.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <unistd.h>

#include "netrec/config/config_error.h"
#include "netrec/control/input_check.h"
#include "netrec/io/input_assembler.h"
#include "netrec/io/mavlink_inputs.h"
#include "netrec/io/mavlink_sink.h"
#include "netrec/io/sources.h"
#include "netrec/io/wave_off_commander.h"
#include "netrec/geodesy/wgs84.h"
#include "netrec/mavlink/tlog.h"
#include "netrec/mavlink/parser.h"
#include "netrec/simproc/guided_controller.h"

using namespace netrec;
using netrec::io::MavlinkInputDecoder;
using namespace std::string_view_literals;

namespace {
template <typename T>
mavlink::Frame frame(uint8_t sysid, const T& msg) {
  const auto bytes = mavlink::encode_v2(0, sysid, 1, mavlink::MsgTraits<T>::id, mavlink::pack(msg));
  mavlink::Parser p;
  std::vector<mavlink::Frame> out;
  p.feed(bytes, 0, out);
  return out.at(0);
}
mavlink_heartbeat_t heartbeat(uint8_t type, uint32_t mode, bool armed, uint8_t status = MAV_STATE_ACTIVE) {
  mavlink_heartbeat_t h{};
  h.type = type;
  h.autopilot = MAV_AUTOPILOT_ARDUPILOTMEGA;
  h.base_mode = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (armed ? MAV_MODE_FLAG_SAFETY_ARMED : 0);
  h.custom_mode = mode;
  h.system_status = status;
  return h;
}
}  // namespace

TEST(MavlinkDecoder, PositionFixTypeAndVehicleMap) {
  MavlinkInputDecoder d(io::MavlinkConfig{}, MavlinkInputDecoder::TimeBase::boot);
  std::vector<io::TimedInput> out;
  mavlink_gps_raw_int_t g{};
  g.fix_type = GPS_FIX_TYPE_RTK_FIXED;
  mavlink_local_position_ned_t lp{};
  lp.time_boot_ms = 1230;
  lp.x = 1.5f;
  lp.vz = -0.5f;
  d.on_frame(frame(2, lp), 99, out);  // before any fix: no quality
  d.on_frame(frame(2, g), 100, out);
  lp.time_boot_ms = 1240;
  d.on_frame(frame(2, lp), 101, out);
  g.fix_type = GPS_FIX_TYPE_RTK_FLOAT;
  d.on_frame(frame(3, g), 102, out);
  d.on_frame(frame(3, lp), 103, out);
  d.on_frame(frame(9, lp), 104, out);  // not in the map
  ASSERT_EQ(out.size(), 3u);
  const auto& a = std::get<netrec::vehicle_state_t>(out[0].msg);
  EXPECT_EQ(a.vehicle_id, 1);
  EXPECT_FALSE(a.valid);
  const auto& b = std::get<netrec::vehicle_state_t>(out[1].msg);
  EXPECT_EQ(b.header.t_us, 1240000);  // boot time base
  EXPECT_EQ(out[1].arrival_us, 101);
  EXPECT_EQ(b.quality, int{netrec::vehicle_state_t::QUALITY_RTK_FIXED});
  EXPECT_TRUE(b.valid);
  EXPECT_DOUBLE_EQ(b.position_ned_m[0], 1.5);
  EXPECT_DOUBLE_EQ(b.velocity_ned_mps[2], -0.5);
  const auto& c = std::get<netrec::vehicle_state_t>(out[2].msg);
  EXPECT_EQ(c.vehicle_id, 2);
  EXPECT_EQ(c.quality, int{netrec::vehicle_state_t::QUALITY_RTK_FLOAT});
  EXPECT_EQ(d.ignored(), 1u);
}

TEST(MavlinkDecoder, HeartbeatFaultsAreNamed) {
  MavlinkInputDecoder d(io::MavlinkConfig{}, MavlinkInputDecoder::TimeBase::receive);
  std::vector<io::TimedInput> out;
  d.on_frame(frame(2, heartbeat(MAV_TYPE_OCTOROTOR, COPTER_MODE_GUIDED, true)), 10, out);
  d.on_frame(frame(2, heartbeat(MAV_TYPE_OCTOROTOR, COPTER_MODE_LOITER, true)), 11, out);
  d.on_frame(frame(3, heartbeat(MAV_TYPE_OCTOROTOR, COPTER_MODE_GUIDED, false)), 12, out);
  d.on_frame(frame(3, heartbeat(MAV_TYPE_OCTOROTOR, COPTER_MODE_RTL, true, MAV_STATE_CRITICAL)), 13, out);
  d.on_frame(frame(1, heartbeat(MAV_TYPE_FIXED_WING, PLANE_MODE_AUTO, true)), 14, out);
  d.on_frame(frame(1, heartbeat(MAV_TYPE_FIXED_WING, PLANE_MODE_RTL, true)), 15, out);
  ASSERT_EQ(out.size(), 6u);
  auto fault = [&](size_t i) { return std::get<netrec::vehicle_status_t>(out[i].msg).fault; };
  EXPECT_EQ(fault(0), "");
  EXPECT_EQ(fault(1), "mode LOITER, not GUIDED");
  EXPECT_EQ(fault(2), "disarmed");
  EXPECT_EQ(fault(3), "failsafe: system status CRITICAL (mode RTL)");
  EXPECT_EQ(fault(4), "");
  EXPECT_EQ(fault(5), "mode RTL, not AUTO");
  EXPECT_EQ(std::get<netrec::vehicle_status_t>(out[0].msg).header.t_us, 10);
}

TEST(InputAssembler, HeartbeatWatchdogAndStatusFaultReachTheSupervisorCheck) {
  io::InputAssembler a(2.5);
  netrec::vehicle_state_t s{};
  s.vehicle_id = 1;
  s.header.t_us = 10000000;
  s.valid = true;
  s.quality = 4;
  a.push({0, s});
  netrec::vehicle_status_t st{};
  st.vehicle_id = 1;
  st.header.t_us = 10000000;
  a.push({0, st});
  EXPECT_TRUE(a.build(12.0).multirotor[0].valid);
  const auto lost = a.build(12.6).multirotor[0];
  EXPECT_FALSE(lost.valid);
  EXPECT_EQ(lost.source_fault, "heartbeat lost: 2.60 s since the last (timeout 2.50 s)");
  std::vector<std::string> rejected;
  const auto c = control::check_vehicle(lost, 12.6, control::InputLimits{}, 10.0, "multirotor[0]", "multirotor 1", rejected);
  EXPECT_FALSE(c.usable);
  EXPECT_EQ(c.fault, "multirotor 1 heartbeat lost: 2.60 s since the last (timeout 2.50 s)");
  st.fault = "mode LOITER, not GUIDED";
  st.header.t_us = 12600000;
  a.push({0, st});
  EXPECT_EQ(a.build(12.7).multirotor[0].source_fault, "mode LOITER, not GUIDED");
  EXPECT_TRUE(a.build(12.7).multirotor[1].source_fault.empty());  // no status: LCM-only rules
}

TEST(MavlinkSink, PositionTargetCarriesVelocityAndAccelerationFeedForward) {
  io::MavlinkConfig cfg;
  control::ControllerConfig ctl;
  control::Setpoint sp;
  sp.active = true;
  sp.force_ned_n = {6.0, -3.0, -60.0};
  sp.velocity_ned_mps = {2.0, 0.0, -0.1};
  control::VehicleInput own;
  own.t_s = 9.99;
  own.position_ned_m = {-40.0, 2.5, -20.0};
  const auto m = io::make_setpoint(cfg, ctl, 1, 10000000, sp, own);
  ASSERT_FALSE(m.use_attitude);
  const auto& p = m.position;
  EXPECT_EQ(p.target_system, 3);
  EXPECT_EQ(p.target_component, 1);
  EXPECT_EQ(p.coordinate_frame, MAV_FRAME_LOCAL_NED);
  EXPECT_EQ(p.type_mask, io::kTypeMaskPosVelAccelYaw);
  EXPECT_EQ(p.time_boot_ms, 10000u);
  EXPECT_FLOAT_EQ(p.vx, 2.0f);
  EXPECT_FLOAT_EQ(p.afx, 1.0f);                  // 6 N / 6 kg
  EXPECT_FLOAT_EQ(p.afz, static_cast<float>(-10.0 + 9.81));
  EXPECT_NEAR(p.x, -40.0 + 2.0 * 0.01, 1e-5);    // carried forward at v_d to the tick
  sp.active = false;
  EXPECT_EQ(io::make_setpoint(cfg, ctl, 1, 10000000, sp, own).position.type_mask, io::kTypeMaskPositionHold);
}

TEST(MavlinkSink, RequestsTheAircraftsGlobalPositionForTheWaveOff) {
  // Local positions for the controller; the aircraft's GLOBAL_POSITION_INT besides, at the GNSS
  // rate, because the wave-off's reposition target is placed from it.
  io::MavlinkConfig cfg;
  cfg.gps_rate_hz = 5.0;
  auto reqs = io::message_interval_requests(cfg);
  ASSERT_EQ(reqs.size(), 10u);
  int global_to_fw = 0, local = 0;
  for (const auto& r : reqs) {
    EXPECT_EQ(r.command, MAV_CMD_SET_MESSAGE_INTERVAL);
    EXPECT_EQ(r.target_component, MAV_COMP_ID_AUTOPILOT1);
    if (static_cast<uint32_t>(r.param1) == MAVLINK_MSG_ID_LOCAL_POSITION_NED) ++local;
    if (static_cast<uint32_t>(r.param1) == MAVLINK_MSG_ID_GLOBAL_POSITION_INT) {
      EXPECT_EQ(r.target_system, cfg.sysid[0]);
      EXPECT_FLOAT_EQ(r.param2, 200000.0f);  // 5 Hz, in microseconds
      ++global_to_fw;
    }
  }
  EXPECT_EQ(local, 3);
  EXPECT_EQ(global_to_fw, 1);
  // Global positions already: no extra request.
  cfg.position = "global";
  reqs = io::message_interval_requests(cfg);
  EXPECT_EQ(reqs.size(), 9u);
}

TEST(MavlinkSink, AttitudeTargetPointsThrustAlongTheForce) {
  io::MavlinkConfig cfg;
  cfg.setpoint = "attitude";
  control::ControllerConfig ctl;
  control::Setpoint sp;
  sp.active = true;
  sp.force_ned_n = {10.0, 0.0, -58.86};
  const auto m = io::make_setpoint(cfg, ctl, 0, 0, sp, control::VehicleInput{});
  ASSERT_TRUE(m.use_attitude);
  EXPECT_EQ(m.attitude.type_mask, io::kAttitudeTypeMaskNoRates);
  const Eigen::Quaterniond q(m.attitude.q[0], m.attitude.q[1], m.attitude.q[2], m.attitude.q[3]);
  const Eigen::Vector3d thrust_dir = q * Eigen::Vector3d(0, 0, -1);
  EXPECT_NEAR((thrust_dir - sp.force_ned_n.normalized()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(m.attitude.thrust, sp.force_ned_n.norm() / ctl.formation.max_thrust_n, 1e-6);
}

TEST(GuidedController, TracksFeedForwardAndTimesOutLikeArduCopter) {
  simproc::GuidedController g(6.0, 130.0, 9.81);
  simproc::VehicleState s;
  s.position_ned_m = {0, 0, -20};
  g.hold_at(s, 0.0);
  EXPECT_NEAR(g.force_ned_n(0.0, s).z(), -6.0 * 9.81, 1e-9);  // hover: bare weight
  mavlink_set_position_target_local_ned_t m{};
  m.coordinate_frame = MAV_FRAME_LOCAL_NED;
  m.type_mask = io::kTypeMaskPosVelAccelYaw;
  m.x = 0;
  m.z = -20;
  m.afx = 1.0f;
  m.afz = 9.81f - 10.0f;
  ASSERT_TRUE(g.set_position_target(m, 1.0, s));
  const auto f = g.force_ned_n(1.0, s);  // on target: F = m (a - g)
  EXPECT_NEAR(f.x(), 6.0, 1e-5);
  EXPECT_NEAR(f.z(), -60.0, 1e-4);
  EXPECT_EQ(g.mode(), "posvelaccel");
  g.force_ned_n(3.9, s);
  EXPECT_EQ(g.mode(), "posvelaccel");
  g.force_ned_n(4.1, s);  // 3 s without an update: stop and hold
  EXPECT_EQ(g.mode(), "hold");
  m.coordinate_frame = MAV_FRAME_BODY_NED;
  EXPECT_FALSE(g.set_position_target(m, 5.0, s));
  m.coordinate_frame = MAV_FRAME_LOCAL_NED;
  m.type_mask = POSITION_TARGET_TYPEMASK_X_IGNORE;  // a partial group
  EXPECT_FALSE(g.set_position_target(m, 5.0, s));
  EXPECT_EQ(g.rejected(), 2u);
  mavlink_set_attitude_target_t a{};
  a.q[0] = 1.0f;
  a.thrust = 0.5f;
  a.type_mask = io::kAttitudeTypeMaskNoRates;
  ASSERT_TRUE(g.set_attitude_target(a, 6.0));
  EXPECT_NEAR(g.force_ned_n(6.0, s).z(), -65.0, 1e-4);
  g.force_ned_n(9.1, s);
  EXPECT_EQ(g.mode(), "hold");
}

TEST(TlogSource, ReplaysATelemetryLogThroughTheDecoder) {
  const auto path = std::filesystem::temp_directory_path() / ("netrec_tlogsrc_" + std::to_string(::getpid()) + ".tlog");
  {
    mavlink::TlogWriter w(path.string());
    mavlink_gps_raw_int_t g{};
    g.fix_type = GPS_FIX_TYPE_RTK_FIXED;
    mavlink_local_position_ned_t lp{};
    for (int k = 0; k < 5; ++k) {
      const int64_t t = 1700000000000000 + k * 100000;
      lp.time_boot_ms = static_cast<uint32_t>(1000 + 100 * k);
      lp.x = static_cast<float>(k);
      w.write(t, mavlink::encode_v2(0, 2, 1, MAVLINK_MSG_ID_GPS_RAW_INT, mavlink::pack(g)));
      w.write(t + 10, mavlink::encode_v2(1, 2, 1, MAVLINK_MSG_ID_LOCAL_POSITION_NED, mavlink::pack(lp)));
      w.write(t + 20, mavlink::encode_v2(2, 2, 1, MAVLINK_MSG_ID_HEARTBEAT, mavlink::pack(heartbeat(MAV_TYPE_OCTOROTOR, COPTER_MODE_GUIDED, true))));
    }
  }
  auto src = io::open_source("tlog:" + path.string());
  EXPECT_EQ(src->next_arrival_us(), 1700000000000010);
  std::vector<io::TimedInput> got;
  src->poll(1700000000000000 + 250000, got);  // the first three records' inputs
  ASSERT_EQ(got.size(), 6u);
  const auto& s = std::get<netrec::vehicle_state_t>(got[2].msg);
  EXPECT_EQ(s.header.t_us, 1700000000100010);  // receive time base: the record time
  EXPECT_DOUBLE_EQ(s.position_ned_m[0], 1.0);
  EXPECT_TRUE(s.valid);
  EXPECT_TRUE(std::get<netrec::vehicle_status_t>(got[1].msg).fault.empty());
  src->poll(INT64_MAX, got);
  EXPECT_TRUE(src->finished());
  EXPECT_EQ(got.size(), 10u);
  std::filesystem::remove(path);
}

TEST(MavlinkDecoder, GlobalPositionIsConvertedAtTheOrigin) {
  io::MavlinkConfig cfg;
  cfg.position = "global";
  cfg.origin_lat_deg = 63.4305;
  cfg.origin_lon_deg = 10.3951;
  cfg.origin_height_m = 0.0;
  cfg.origin_set = true;
  MavlinkInputDecoder d(cfg, MavlinkInputDecoder::TimeBase::boot);
  std::vector<io::TimedInput> out;
  mavlink_global_position_int_t g{};
  g.time_boot_ms = 500;
  g.lat = static_cast<int32_t>(std::llround((63.4305 + 100.0 / 6371000.0 * 180.0 / M_PI) * 1e7));  // ~100 m north
  g.lon = static_cast<int32_t>(std::llround(10.3951 * 1e7));
  g.alt = 20000;  // 20 m up (mm)
  g.vx = 150;     // 1.5 m/s north (cm/s)
  d.on_frame(frame(1, g), 7, out);
  mavlink_local_position_ned_t lp{};
  d.on_frame(frame(1, lp), 8, out);  // ignored in "global"
  ASSERT_EQ(out.size(), 1u);
  const auto& s = std::get<netrec::vehicle_state_t>(out[0].msg);
  EXPECT_NEAR(s.position_ned_m[0], 100.0, 0.5);  // spherical vs WGS-84 radius, 1e-7 deg steps
  EXPECT_NEAR(s.position_ned_m[1], 0.0, 0.05);
  EXPECT_NEAR(s.position_ned_m[2], -20.0, 0.01);
  EXPECT_DOUBLE_EQ(s.velocity_ned_mps[0], 1.5);
}

// [mavlink] through the one strict reader (config::TableReader): FILE:LINE: mavlink.KEY.
namespace {
std::string mavlink_config_error(const std::string& text) {
  try {
    (void)io::parse_mavlink_config(toml::parse(std::string_view(text), std::string_view("scenario.toml")));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MavlinkConfig, KeysDefaultsAndErrors) {
  const io::MavlinkConfig d = io::parse_mavlink_config(toml::parse(std::string_view(""), std::string_view("scenario.toml")));
  EXPECT_EQ(d.sysid, (std::array<uint8_t, 3>{1, 2, 3}));
  EXPECT_EQ(d.setpoint, "position");
  EXPECT_FALSE(d.origin_set);
  const io::MavlinkConfig c = io::parse_mavlink_config(toml::parse(R"([mavlink]
sysid_fw = 11
sysid_mr1 = 12
sysid_mr2 = 13
setpoint = "attitude"
setpoint_rate_hz = 25
heartbeat_timeout_s = 3.5
multirotor_mode = "GUIDED_NOGPS"
aircraft_mode = "LOITER"
position = "global"
origin_lat_deg = 63.4
origin_lon_deg = 10.4
origin_height_m = 12
telemetry_rate_hz = 50
gps_rate_hz = 5
)"sv, "scenario.toml"sv));
  EXPECT_EQ(c.sysid, (std::array<uint8_t, 3>{11, 12, 13}));
  EXPECT_EQ(c.setpoint, "attitude");
  EXPECT_EQ(c.setpoint_rate_hz, 25);
  EXPECT_EQ(c.heartbeat_timeout_s, 3.5);
  EXPECT_EQ(c.multirotor_mode, "GUIDED_NOGPS");
  EXPECT_EQ(c.aircraft_mode, "LOITER");
  EXPECT_TRUE(c.origin_set);
  EXPECT_EQ(c.origin_height_m, 12);
  EXPECT_EQ(c.telemetry_rate_hz, 50);
  EXPECT_EQ(c.gps_rate_hz, 5);
  EXPECT_EQ(mavlink_config_error("[mavlink]\nsysid_fw = 1\nsysid_mr = 2\n").rfind("scenario.toml:3: mavlink.sysid_mr: unknown key", 0), 0u);
  EXPECT_EQ(mavlink_config_error("[mavlink]\nsysid_mr1 = 255\n").rfind("scenario.toml:2: mavlink.sysid_mr1: 255 out of range [1, 254]", 0), 0u);
  EXPECT_NE(mavlink_config_error("[mavlink]\nsysid_mr1 = 2.5\n").find("mavlink.sysid_mr1: expected an integer"), std::string::npos);
  EXPECT_NE(mavlink_config_error("[mavlink]\nsysid_mr1 = 1\n").find("scenario.toml:1: mavlink.sysid_*: the three vehicles need distinct"),
            std::string::npos);
  EXPECT_NE(mavlink_config_error("[mavlink]\nsetpoint = \"rate\"\n").find("mavlink.setpoint: \"rate\" is not one of \"position\", \"attitude\""),
            std::string::npos);
  EXPECT_NE(mavlink_config_error("[mavlink]\nheartbeat_timeout_s = 1\n").find("mavlink.heartbeat_timeout_s: 1 out of range"), std::string::npos);
  EXPECT_NE(mavlink_config_error("[mavlink]\nposition = \"global\"\norigin_lat_deg = 1\n").find("needs origin_lat_deg and origin_lon_deg"),
            std::string::npos);
  EXPECT_NE(mavlink_config_error("[mavlink]\naircraft_mode = 3\n").find("mavlink.aircraft_mode: expected a string"), std::string::npos);
  EXPECT_NE(mavlink_config_error("mavlink = 3\n").find("mavlink: expected a table"), std::string::npos);
}

// The wave-off as ArduPlane commands (wave_off_commander.h): the reposition target is the
// point ahead_m along the course from the aircraft's last GLOBAL_POSITION_INT, at its altitude
// + the climb; each step is resent every retry_us until the aircraft's COMMAND_ACK.
namespace {
mavlink_global_position_int_t aircraft_at(double lat_deg, double lon_deg, double alt_m, double rel_m) {
  mavlink_global_position_int_t p{};
  p.lat = static_cast<int32_t>(std::llround(lat_deg * 1e7));
  p.lon = static_cast<int32_t>(std::llround(lon_deg * 1e7));
  p.alt = static_cast<int32_t>(std::llround(alt_m * 1e3));
  p.relative_alt = static_cast<int32_t>(std::llround(rel_m * 1e3));
  return p;
}
mavlink_command_ack_t ack_of(uint16_t command, uint8_t result) {
  mavlink_command_ack_t a{};
  a.command = command;
  a.result = result;
  return a;
}
}  // namespace

TEST(WaveOffCommander, RepositionsAheadOnTheCourseThenSetsTheClimbRate) {
  io::WaveOffCommander w({});
  EXPECT_FALSE(w.due(0));  // nothing before the wave-off
  w.on_position(aircraft_at(63.4305, 10.3951, 117.4, 17.4));
  const double course = 30.0 * M_PI / 180.0;
  w.start({15.0, 4.0, course}, 1000000);
  auto c = w.due(1000000);
  ASSERT_TRUE(c && c->is_int);
  const auto& r = c->int_cmd;
  EXPECT_EQ(r.command, MAV_CMD_DO_REPOSITION);
  EXPECT_EQ(r.target_system, 1);
  EXPECT_EQ(r.target_component, MAV_COMP_ID_AUTOPILOT1);
  EXPECT_EQ(r.frame, MAV_FRAME_GLOBAL);
  EXPECT_EQ(r.param1, -1.0f);
  EXPECT_EQ(static_cast<int>(r.param2), MAV_DO_REPOSITION_FLAGS_CHANGE_MODE);
  EXPECT_FLOAT_EQ(r.z, 117.4f + 15.0f);
  // 500 m at 30 degrees: 433.0 m north, 250.0 m east (closed form), to the 1e-7 degree grid (~1 cm).
  const geodesy::NedFrame f(geodesy::geodetic_from_deg(63.4305, 10.3951, 0.0));
  const auto ned = f.ned_from_geodetic(geodesy::geodetic_from_deg(r.x * 1e-7, r.y * 1e-7, 0.0));
  EXPECT_NEAR(ned.x(), 500.0 * std::cos(course), 0.02);
  EXPECT_NEAR(ned.y(), 500.0 * std::sin(course), 0.02);
  // Unanswered: resent every 0.1 s, not sooner.
  EXPECT_FALSE(w.due(1050000));
  EXPECT_TRUE(w.due(1100000));
  w.on_ack(ack_of(MAV_CMD_SET_MESSAGE_INTERVAL, MAV_RESULT_ACCEPTED), 1110000);  // another command's ACK
  EXPECT_EQ(w.step(), io::WaveOffCommander::Step::reposition);
  w.on_ack(ack_of(MAV_CMD_DO_REPOSITION, MAV_RESULT_ACCEPTED), 1120000);
  c = w.due(1120000);
  ASSERT_TRUE(c && c->is_int);
  EXPECT_EQ(c->int_cmd.command, MAV_CMD_GUIDED_CHANGE_ALTITUDE);
  EXPECT_EQ(c->int_cmd.frame, MAV_FRAME_GLOBAL);
  EXPECT_FLOAT_EQ(c->int_cmd.z, 117.4f + 15.0f);
  EXPECT_FLOAT_EQ(c->int_cmd.param3, 4.0f);
  w.on_ack(ack_of(MAV_CMD_GUIDED_CHANGE_ALTITUDE, MAV_RESULT_ACCEPTED), 1130000);
  EXPECT_EQ(w.step(), io::WaveOffCommander::Step::done);
  EXPECT_EQ(w.outcome(), "reposition ACCEPTED; climb rate ACCEPTED");
  EXPECT_FALSE(w.due(9000000));
  EXPECT_EQ(w.sent(), 3u);
  w.start({30.0, 4.0, 0.0}, 9000000);  // one sequence per wave-off event
  EXPECT_FALSE(w.due(9000000));
}

TEST(WaveOffCommander, RefusedOrUnansweredRepositionFallsBackToGoAround) {
  {
    io::WaveOffCommander w({});
    w.on_position(aircraft_at(63.4305, 10.3951, 117.4, 17.4));
    w.start({15.0, 4.0, 0.0}, 0);
    ASSERT_TRUE(w.due(0));
    w.on_ack(ack_of(MAV_CMD_DO_REPOSITION, MAV_RESULT_DENIED), 10000);  // e.g. outside the fence
    auto c = w.due(10000);
    ASSERT_TRUE(c && !c->is_int);
    EXPECT_EQ(c->long_cmd.command, MAV_CMD_DO_GO_AROUND);
    EXPECT_FLOAT_EQ(c->long_cmd.param1, 17.4f + 15.0f);  // climb-to altitude above home
    EXPECT_EQ(c->long_cmd.confirmation, 0);
    c = w.due(110000);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->long_cmd.confirmation, 1);  // a retransmission says so
    w.on_ack(ack_of(MAV_CMD_DO_GO_AROUND, MAV_RESULT_FAILED), 120000);  // not landing: ArduPlane refuses
    EXPECT_EQ(w.step(), io::WaveOffCommander::Step::failed);
    EXPECT_EQ(w.outcome(), "reposition DENIED; go-around FAILED");
  }
  {
    io::WaveOffCommander w({});
    w.on_position(aircraft_at(63.4305, 10.3951, 117.4, 17.4));
    w.start({15.0, 4.0, 0.0}, 0);
    int reposition = 0;
    int64_t t = 0;
    for (; t < 2000000; t += 10000) {
      if (const auto c = w.due(t)) {
        if (c->id() != MAV_CMD_DO_REPOSITION) break;
        ++reposition;
      }
    }
    EXPECT_EQ(reposition, 10);  // 10 attempts 0.1 s apart, then the go-around
    EXPECT_EQ(t, 1000000);
    EXPECT_EQ(w.step(), io::WaveOffCommander::Step::go_around);
  }
  {
    // IN_PROGRESS, then silence: not resent while waiting, and after in_progress_timeout_us the
    // reposition counts as unanswered and the go-around follows.
    io::WaveOffCommander w({});
    w.on_position(aircraft_at(63.4305, 10.3951, 117.4, 17.4));
    w.start({15.0, 4.0, 0.0}, 0);
    ASSERT_TRUE(w.due(0));
    w.on_ack(ack_of(MAV_CMD_DO_REPOSITION, MAV_RESULT_IN_PROGRESS), 20000);
    for (int64_t t = 20000; t < 1020000; t += 10000) EXPECT_FALSE(w.due(t)) << t;
    const auto c = w.due(1020000);
    ASSERT_TRUE(c && !c->is_int);
    EXPECT_EQ(c->long_cmd.command, MAV_CMD_DO_GO_AROUND);
    EXPECT_EQ(w.outcome(), "reposition unanswered; ");
  }
  {
    // IN_PROGRESS, then the final ACCEPTED in time: the climb rate follows as usual.
    io::WaveOffCommander w({});
    w.on_position(aircraft_at(63.4305, 10.3951, 117.4, 17.4));
    w.start({15.0, 4.0, 0.0}, 0);
    ASSERT_TRUE(w.due(0));
    w.on_ack(ack_of(MAV_CMD_DO_REPOSITION, MAV_RESULT_IN_PROGRESS), 20000);
    w.on_ack(ack_of(MAV_CMD_DO_REPOSITION, MAV_RESULT_ACCEPTED), 500000);
    const auto c = w.due(500000);
    ASSERT_TRUE(c && c->is_int);
    EXPECT_EQ(c->int_cmd.command, MAV_CMD_GUIDED_CHANGE_ALTITUDE);
  }
  {
    io::WaveOffCommander w({});
    w.start({15.0, 4.0, 0.0}, 0);  // no GLOBAL_POSITION_INT yet: nowhere to reposition to
    const auto c = w.due(0);
    ASSERT_TRUE(c && !c->is_int);
    EXPECT_EQ(c->long_cmd.command, MAV_CMD_DO_GO_AROUND);
    EXPECT_EQ(c->long_cmd.param1, 0.0f);  // ArduPlane's own abort altitude
  }
}
