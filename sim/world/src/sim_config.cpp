// parse_sim_config / validate_sim_config. Every key here is documented in docs/SIMULATOR.md.
#include "netrec/sim/sim_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "netrec/config/toml_reader.h"
#include "netrec/sim/net_material.h"

namespace netrec::sim {
namespace {

using config::TableReader;

// Positions and velocities: anything a scenario may place (the old reader's bound, kept).
constexpr double kPositionBoundM = 1e7;

bool vec3(TableReader& r, const std::string& key, Vec3& out, double lo = -kPositionBoundM, double hi = kPositionBoundM) {
  return r.vec3(key, out, lo, hi);
}

void read_world(TableReader r, WorldConfig& c) {
  r.number("physics_rate_hz", c.physics_rate_hz, 100.0, 20000.0);
  r.number("gravity_mps2", c.gravity_mps2, 0.0, 30.0);
  r.number("air_density_kgpm3", c.air_density_kgpm3, 0.0, 5.0);
  r.number("origin_lat_deg", c.origin.lat_deg, -89.0, 89.0);
  r.number("origin_lon_deg", c.origin.lon_deg, -180.0, 180.0);
  r.number("origin_height_m", c.origin.height_m, -500.0, 9000.0);
  r.number("ground_down_m", c.ground_down_m, -10000.0, 10000.0);
  r.finish();
}

void read_multirotor(TableReader r, MultirotorConfig& c) {
  r.number("mass_kg", c.mass_kg, 0.1, 100.0);
  vec3(r, "inertia_kgm2", c.inertia_kgm2, 1e-4, 100.0);
  r.integer("motor_count", c.motor_count, 4, 12);
  r.number("motor_to_motor_m", c.motor_to_motor_m, 0.1, 5.0);
  r.number("thrust_to_hover_ratio", c.thrust_to_hover_ratio, 1.05, 10.0);
  r.number("hover_load_kg", c.hover_load_kg, -1.0, 100.0);
  r.number("yaw_moment_per_thrust_m", c.yaw_moment_per_thrust_m, 1e-4, 1.0);
  r.number("motor_time_constant_s", c.motor_time_constant_s, 0.0, 1.0);
  r.number("attitude_bandwidth_radps", c.attitude_bandwidth_radps, 0.5, 100.0);
  r.number("attitude_damping", c.attitude_damping, 0.1, 5.0);
  r.number("max_tilt_deg", c.max_tilt_deg, 1.0, 80.0);
  r.number("drag_area_m2", c.drag_area_m2, 0.0, 10.0);
  r.number("yaw_deg", c.yaw_deg, -360.0, 360.0);
  r.number("setpoint_timeout_s", c.setpoint_timeout_s, 0.001, 1e6);
  vec3(r, "start_ned_m_1", c.start_ned_m_1);
  vec3(r, "start_ned_m_2", c.start_ned_m_2);
  vec3(r, "start_velocity_ned_mps", c.start_velocity_ned_mps, -100.0, 100.0);
  r.finish();
}

// Keys of the position-based cloth that the material model replaced: a clear error, not "unknown".
void reject_removed(const TableReader& r, std::initializer_list<const char*> keys, const char* why) {
  if (r.raw() == nullptr) return;
  for (const char* k : keys)
    if (const toml::node* n = r.raw()->get(k)) r.fail(*n, k, std::string("removed: ") + why);
}

// ---- Material blocks (issue 12): [net.material], [wires.material] ------------------------------
void read_net_material(TableReader r, NetMaterialConfig& c) {
  r.number("mesh_bar_m", c.mesh_bar_m, 0.005, 2.0);
  r.number("twine_ea_n", c.twine_ea_n, 1.0, 1e8);
  r.number("loss_factor", c.loss_factor, 0.0, 2.0);
  r.number("loss_reference_hz", c.loss_reference_hz, 0.01, 1e4);
  r.number("loss_band_low_hz", c.loss_band_low_hz, 0.001, 1e5);
  r.number("loss_band_high_hz", c.loss_band_high_hz, 0.001, 1e5);
  r.number("hysteresis_loss", c.hysteresis_loss, 0.0, 0.6);
  r.number("reversal_stiffness_ratio", c.reversal_stiffness_ratio, 2.5, 20.0);  // 2.5: any loss up to 0.6 is possible
  r.finish();
}

void read_cord_material(TableReader r, CordMaterialConfig& c) {
  r.number("ea_n", c.ea_n, 1.0, 1e9);
  r.number("linear_density_kgpm", c.linear_density_kgpm, 0.0, 10.0);
  r.number("loss_factor", c.loss_factor, 0.0, 2.0);
  r.number("loss_reference_hz", c.loss_reference_hz, 0.01, 1e4);
  r.number("loss_band_low_hz", c.loss_band_low_hz, 0.001, 1e5);
  r.number("loss_band_high_hz", c.loss_band_high_hz, 0.001, 1e5);
  r.number("hysteresis_loss", c.hysteresis_loss, 0.0, 0.6);
  r.number("reversal_stiffness_ratio", c.reversal_stiffness_ratio, 2.5, 20.0);  // 2.5: any loss up to 0.6 is possible
  r.finish();
}

void read_headrope(TableReader r, HeadropeConfig& c) {
  r.number("ea_n", c.ea_n, 0.0, 1e9);
  r.number("linear_density_kgpm", c.linear_density_kgpm, 0.0, 10.0);
  r.finish();
}

void read_net(TableReader r, NetConfig& c) {
  r.enumeration("model", c.model, {{"soft", NetModel::kSoft}, {"rigid", NetModel::kRigid}});
  r.number("width_m", c.width_m, 0.5, 50.0);
  r.number("height_m", c.height_m, 0.5, 50.0);
  r.number("areal_density_kgpm2", c.areal_density_kgpm2, 0.001, 2.0);
  r.integer("nodes_across", c.nodes_across, 3, 101);
  r.integer("nodes_down", c.nodes_down, 3, 101);
  r.number("drag_coefficient", c.drag_coefficient, 0.0, 2.0);
  r.number("linear_damping_nspm2", c.linear_damping_nspm2, 0.0, 10.0);
  reject_removed(r, {"link_stiffness", "anchor_hardness", "friction", "damping", "position_iterations", "collision_margin_m"},
                 "the net's stiffness comes from [net.material] (docs/SIMULATOR.md, \"Material model\")");
  read_net_material(TableReader(r.table("material"), r.child_name("material")), c.material);
  read_headrope(TableReader(r.table("headrope"), r.child_name("headrope")), c.headrope);
  r.finish();
}

void read_wires(TableReader r, WireConfig& c) {
  r.number("length_m", c.length_m, 0.05, 50.0);
  r.number("attach_below_cog_m", c.attach_below_cog_m, -1.0, 2.0);
  reject_removed(r, {"stiffness_npm", "damping_nspm"},
                 "the cord's stiffness is [wires.material] ea_n / length_m (docs/SIMULATOR.md, \"Material model\")");
  read_cord_material(TableReader(r.table("material"), r.child_name("material")), c.material);
  r.finish();
}

void read_aircraft(TableReader r, AircraftConfig& c) {
  r.boolean("enabled", c.enabled);
  r.number("mass_kg", c.mass_kg, 0.1, 100.0);
  vec3(r, "inertia_kgm2", c.inertia_kgm2, 1e-4, 100.0);
  r.number("speed_mps", c.speed_mps, 0.0, 100.0);
  vec3(r, "start_ned_m", c.start_ned_m);
  r.number("course_deg", c.course_deg, -360.0, 360.0);
  r.number("span_m", c.span_m, 0.2, 10.0);
  r.number("root_chord_m", c.root_chord_m, 0.05, 5.0);
  r.number("sweep_deg", c.sweep_deg, -10.0, 60.0);
  r.number("thickness_m", c.thickness_m, 0.01, 1.0);
  r.number("wing_area_m2", c.wing_area_m2, 0.01, 20.0);
  r.number("cl_alpha_per_rad", c.cl_alpha_per_rad, 0.1, 10.0);
  r.number("cl_max", c.cl_max, 0.1, 3.0);
  r.number("cd0", c.cd0, 0.0, 1.0);
  r.number("induced_drag_k", c.induced_drag_k, 0.0, 1.0);
  r.number("cd_90", c.cd_90, 0.0, 3.0);
  r.number("rotational_damping_nms", c.rotational_damping_nms, 0.0, 100.0);
  r.number("hull_margin_m", c.hull_margin_m, 0.001, 0.2);
  r.finish();
}

void read_hooks(TableReader r, HookConfig& c) {
  r.vec3_list("points_body_m", c.points_body_m, -10.0, 10.0);
  r.number("engage_distance_m", c.engage_distance_m, 0.001, 1.0);
  r.number("break_force_n", c.break_force_n, 0.0, 1e6);
  r.number("engage_window_s", c.engage_window_s, 0.0, 1e6);
  r.number("snag_spacing_m", c.snag_spacing_m, 0.0, 10.0);
  r.finish();
}

void read_wind(TableReader r, WindConfig& c) {
  vec3(r, "steady_ned_mps", c.steady_ned_mps, -60.0, 60.0);
  r.number("speed_mps", c.speed_mps, 0.0, 60.0);
  r.number("from_deg", c.from_deg, -360.0, 360.0);
  // Turbulence by MIL-F-8785C's low-altitude levels (W20 = 15 / 30 / 45 kt) or by W20 itself.
  constexpr double kKnotMps = 0.514444;
  const bool by_level = r.enumeration("turbulence", c.turbulence_w20_mps,
                                      {{"none", 0.0}, {"light", 15.0 * kKnotMps}, {"moderate", 30.0 * kKnotMps},
                                       {"severe", 45.0 * kKnotMps}});
  if (r.number("turbulence_w20_mps", c.turbulence_w20_mps, 0.0, 60.0) && by_level) {
    r.fail(*r.node("turbulence"), "turbulence", "give either turbulence or turbulence_w20_mps, not both");
  }
  vec3(r, "sigma_mps", c.sigma_mps, 0.0, 30.0);
  vec3(r, "length_m", c.length_m, 0.0, 10000.0);
  r.finish();
}

void read_sensors(TableReader r, SensorsConfig& c) {
  {
    TableReader s(r.table("load_cell"), r.child_name("load_cell"));
    auto& l = c.load_cell;
    s.boolean("enabled", l.enabled);
    s.number("capacity_n", l.capacity_n, 1.0, 1e6);
    s.number("sensitivity_mvpv", l.sensitivity_mvpv, 0.01, 100.0);
    s.number("offset_mvpv", l.offset_mvpv, -100.0, 100.0);
    s.number("nonlinearity_fs", l.nonlinearity_fs, -0.1, 0.1);
    s.number("drift_mvpv_per_s", l.drift_mvpv_per_s, -1.0, 1.0);
    s.number("noise_nv_rms", l.noise_nv_rms, 0.0, 1e7);
    s.number("excitation_v", l.excitation_v, 0.1, 20.0);
    s.number("adc_gain", l.adc_gain, 1.0, 1024.0);
    s.number("rate_sps", l.rate_sps, 0.1, 100000.0);
    s.integer("adc_bits", l.adc_bits, 8, 24);
    s.finish();
  }
  {
    TableReader s(r.table("encoder"), r.child_name("encoder"));
    auto& e = c.encoder;
    s.boolean("enabled", e.enabled);
    s.number("rate_hz", e.rate_hz, 0.1, 100000.0);
    s.number("noise_deg", e.noise_deg, 0.0, 30.0);
    s.integer("resolution_bits", e.resolution_bits, 4, 14);
    s.number("field_error_probability", e.field_error_probability, 0.0, 1.0);
    s.number("a1_zero_deg", e.a1_zero_deg, -360.0, 360.0);
    s.number("a2_zero_deg", e.a2_zero_deg, -360.0, 360.0);
    s.number("a1_sign", e.a1_sign, -1.0, 1.0);
    s.number("a2_sign", e.a2_sign, -1.0, 1.0);
    s.finish();
    for (const auto& [k, v] : std::initializer_list<std::pair<const char*, double>>{{"a1_sign", e.a1_sign}, {"a2_sign", e.a2_sign}})
      if (const toml::node* n = s.raw() ? s.raw()->get(k) : nullptr; n && v != 1.0 && v != -1.0) s.fail(*n, k, "must be 1 or -1");
  }
  {
    TableReader s(r.table("gnss"), r.child_name("gnss"));
    auto& g = c.gnss;
    s.boolean("enabled", g.enabled);
    s.number("rate_hz", g.rate_hz, 0.1, 100.0);
    s.number("latency_s", g.latency_s, 0.0, 5.0);
    s.number("sigma_fixed_h_m", g.sigma_fixed_h_m, 0.0, 100.0);
    s.number("sigma_fixed_v_m", g.sigma_fixed_v_m, 0.0, 100.0);
    s.number("sigma_float_h_m", g.sigma_float_h_m, 0.0, 100.0);
    s.number("sigma_float_v_m", g.sigma_float_v_m, 0.0, 100.0);
    s.number("sigma_single_h_m", g.sigma_single_h_m, 0.0, 100.0);
    s.number("sigma_single_v_m", g.sigma_single_v_m, 0.0, 100.0);
    s.number("sigma_vel_mps", g.sigma_vel_mps, 0.0, 100.0);
    s.number("noise_correlation_s", g.noise_correlation_s, 0.0, 1e4);
    s.number("mean_fixed_s", g.mean_fixed_s, 0.0, 1e6);
    s.number("mean_float_s", g.mean_float_s, 0.0, 1e6);
    s.integer("initial_quality", g.initial_quality, 0, 4);
    s.integer("num_sv", g.num_sv, 0, 64);
    s.enumeration("format", g.format,
                  {{"ubx", GnssOutputFormat::kUbxNavPvt}, {"rtklib", GnssOutputFormat::kRtklibLlh}, {"both", GnssOutputFormat::kBoth}});
    vec3(s, "antenna_body_m", g.antenna_body_m, -10.0, 10.0);
    int week = g.gps_week;
    s.integer("gps_week", week, 0, 9999);
    g.gps_week = static_cast<std::uint16_t>(week);
    s.number("gps_tow_start_s", g.gps_tow_start_s, 0.0, 604799.0);
    s.integer("leap_seconds", g.leap_seconds, 0, 100);
    s.finish();
  }
  {
    TableReader s(r.table("attitude"), r.child_name("attitude"));
    auto& a = c.attitude;
    s.boolean("enabled", a.enabled);
    s.number("rate_hz", a.rate_hz, 0.1, 10000.0);
    s.number("noise_roll_pitch_deg", a.noise_roll_pitch_deg, 0.0, 30.0);
    s.number("noise_yaw_deg", a.noise_yaw_deg, 0.0, 90.0);
    s.number("noise_rate_dps", a.noise_rate_dps, 0.0, 100.0);
    s.number("latency_s", a.latency_s, 0.0, 5.0);
    s.finish();
  }
  r.finish();
}

}  // namespace

Vec3 steady_wind_ned_mps(const WindConfig& c) {
  // Meteorological direction: the air moves toward from_deg + 180.
  const double from_rad = c.from_deg * 3.14159265358979323846 / 180.0;
  return {c.steady_ned_mps[0] - c.speed_mps * std::cos(from_rad), c.steady_ned_mps[1] - c.speed_mps * std::sin(from_rad),
          c.steady_ned_mps[2]};
}

SimConfig parse_sim_config(const toml::table& root) {
  SimConfig c;
  const auto section = [&root](const char* name) { return TableReader(config::table_at(root, name), name); };
  read_world(section("world"), c.world);
  read_multirotor(section("multirotor"), c.multirotor);
  read_net(section("net"), c.net);
  read_wires(section("wires"), c.wires);
  read_aircraft(section("aircraft"), c.aircraft);
  read_hooks(section("hooks"), c.hooks);
  read_wind(section("wind"), c.wind);
  read_sensors(section("sensors"), c.sensors);
  validate_sim_config(c);
  return c;
}

namespace {

// The material's loss band and whether its Maxwell arms can hold the loss factor over it.
template <class Material>
void validate_loss(const Material& m, const std::string& block) {
  auto req = [](bool ok, const std::string& msg) {
    if (!ok) throw ConfigError(msg);
  };
  req(m.loss_band_low_hz <= m.loss_reference_hz && m.loss_reference_hz <= m.loss_band_high_hz,
      block + ".loss_band_low_hz, loss_band_high_hz: the band must contain loss_reference_hz");
  req(std::log10(m.loss_band_high_hz / m.loss_band_low_hz) < detail::MaxwellArms::kMaxArms,
      block + ".loss_band_low_hz, loss_band_high_hz: at most " + std::to_string(detail::MaxwellArms::kMaxArms) +
          " decades (one Maxwell arm each)");
  try {
    (void)detail::maxwell_arms_for(m.loss_factor, m.loss_reference_hz, m.loss_band_low_hz, m.loss_band_high_hz);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(block + ".loss_factor: " + e.what());
  }
  // The knot slider can lose at most 1 - 1/r of a cycle (net_material.h, hysteresis_for_loss):
  // said here, naming the keys, instead of failing later when the World is built.
  try {
    (void)detail::hysteresis_for_loss(m.hysteresis_loss, m.reversal_stiffness_ratio);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(block + ".hysteresis_loss, reversal_stiffness_ratio: " + e.what());
  }
}

}  // namespace

void validate_sim_config(const SimConfig& c) {
  auto req = [](bool ok, const std::string& msg) {
    if (!ok) throw ConfigError(msg);
  };
  validate_loss(c.net.material, "net.material");
  validate_loss(c.wires.material, "wires.material");
  req(std::isfinite(c.world.physics_rate_hz) && c.world.physics_rate_hz >= 100 && c.world.physics_rate_hz <= 20000,
      "world.physics_rate_hz: must be in [100, 20000]");
  req(c.multirotor.mass_kg > 0, "multirotor.mass_kg: must be > 0");
  req(c.multirotor.motor_count >= 4 && c.multirotor.motor_count <= 12, "multirotor.motor_count: must be in [4, 12]");
  req(c.multirotor.thrust_to_hover_ratio > 1.0, "multirotor.thrust_to_hover_ratio: must be > 1 (else it cannot hover)");
  req(c.net.nodes_across >= 3 && c.net.nodes_down >= 3, "net.nodes_across/nodes_down: must be >= 3");
  req(c.net_mass_kg() > 0, "net: width_m * height_m * areal_density_kgpm2 must be > 0");
  req(c.net.headrope.linear_density_kgpm * c.net.width_m < c.net_mass_kg(),
      "net.headrope.linear_density_kgpm: the headrope (x net.width_m) must weigh less than the whole net "
      "(net.areal_density_kgpm2 x area, which includes it)");
  req(c.wires.length_m > 0 && c.wires.material.ea_n > 0, "wires.length_m, wires.material.ea_n: must be > 0");
  req(c.net.material.twine_ea_n > 0 && c.net.material.mesh_bar_m > 0, "net.material.twine_ea_n, mesh_bar_m: must be > 0");
  req(c.aircraft.mass_kg > 0, "aircraft.mass_kg: must be > 0");
  req(c.sensors.load_cell.rate_sps > 0 && c.sensors.encoder.rate_hz > 0 && c.sensors.attitude.rate_hz > 0 &&
          c.sensors.gnss.rate_hz > 0,
      "sensors.*.rate: must be > 0");
  const Vec3& a = c.multirotor.start_ned_m_1;
  const Vec3& b = c.multirotor.start_ned_m_2;
  const double sep = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  req(sep > 0.5, "multirotor.start_ned_m_1/start_ned_m_2: the multirotors must start > 0.5 m apart");
}

}  // namespace netrec::sim
