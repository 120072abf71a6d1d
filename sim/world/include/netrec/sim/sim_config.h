// Configuration of the simulated world. Defaults = the paper's §V scenario, so an empty scenario
// file (or SimConfig{}) is the paper's catch. Every key is documented in docs/SIMULATOR.md.
//
// Frame: local NED (x north, y east, z down, metres) at world.origin; body axes x fwd, y right,
// z down. The virtual runway runs along `course_deg` through the formation's start point.
#pragma once

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "netrec/config/config_error.h"
#include "netrec/sim/sensors/geodesy.h"
#include "netrec/sim/sensors/sensor_config.h"

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace netrec::sim {

using Vec3 = std::array<double, 3>;

struct WorldConfig {
  double physics_rate_hz = 1000.0;
  double gravity_mps2 = 9.81;
  double air_density_kgpm3 = 1.225;
  GeodeticOrigin origin;
  double ground_down_m = 0.0;       // NED z of the ground/sea (a body below it = crashed)
};

struct MultirotorConfig {
  double mass_kg = 6.0;                       // paper §V
  Vec3 inertia_kgm2{0.35, 0.35, 0.60};        // S1000+ class, principal axes
  int motor_count = 8;
  double motor_to_motor_m = 1.0;              // paper §V
  // Total available thrust = ratio * hover weight incl. the load share. The paper hovers at half
  // the available POWER; by momentum theory P ~ T^(3/2), so T_max = 2^(2/3) T_hover = 1.587 T_hover.
  // The controller's formation.max_thrust_n is derived from this (hil/runner/scenario.cpp).
  double thrust_to_hover_ratio = std::cbrt(4.0);
  double hover_load_kg = -1.0;                // load share per vehicle; < 0 = half the net mass
  double yaw_moment_per_thrust_m = 0.016;     // rotor drag torque / thrust
  double motor_time_constant_s = 0.04;        // first-order motor lag
  double attitude_bandwidth_radps = 12.0;     // attitude PD natural frequency
  double attitude_damping = 0.8;
  double max_tilt_deg = 35.0;
  double drag_area_m2 = 0.25;                 // Cd * A of the frame (body drag)
  double yaw_deg = 0.0;                       // heading hold (body x along the runway course)
  double setpoint_timeout_s = 0.5;            // no setpoint for this long -> hover in place thrust
  // Start positions (NED, m) of multirotor 1 (right of the track) and 2 (left).
  Vec3 start_ned_m_1{-40.0, 2.5, -20.0};
  Vec3 start_ned_m_2{-40.0, -2.5, -20.0};
  Vec3 start_velocity_ned_mps{0.0, 0.0, 0.0};
};

enum class NetModel { kSoft, kRigid };

// ---- Material of the net and the cords (issue 12) ----------------------------------------------
// Kept apart from the geometry so that the stiffness is visibly the material's: every default and
// its source is in docs/SIMULATOR.md ("Material model"). TOML: [net.material], [wires.material].
struct NetMaterialConfig {
  // Square-hung mesh: twines run along the net's edges, one every mesh_bar_m (knot to knot).
  double mesh_bar_m = 0.12;                   // paper §VI: "mask size of 12 cm"
  double twine_ea_n = 4250.0;                 // axial stiffness E*A of one twine (PE, see docs)
  double loss_factor = 0.1;                   // material loss factor eta of the twine (PE)
  double loss_reference_hz = 10.0;            // eta holds exactly here and one decade apart ...
  double loss_band_low_hz = 1.0;              // ... over this band (one Maxwell arm per decade,
  double loss_band_high_hz = 1000.0;          // net_material.h maxwell_arms_for)
  // Rate-independent loss of knotted twine (knot and fibre friction): the fraction of the work
  // of a load-unload cycle that is not returned (net_material.h, hysteresis_for_loss). Off by
  // default: no cyclic test of the paper's net is at hand (docs/SIMULATOR.md).
  double hysteresis_loss = 0.0;
  // Stiffness just after a load reversal over the loading stiffness (the "dynamic" stiffness of
  // fibre ropes; the knot friction sticks until it slips back). hysteresis_loss < 1 - 1 / this.
  double reversal_stiffness_ratio = 3.0;
};

struct CordMaterialConfig {
  double ea_n = 80000.0;                      // E*A of the cord (2 mm braided HMPE, see docs)
  double linear_density_kgpm = 0.0025;        // cord mass per metre (reported, see docs)
  double loss_factor = 0.05;                  // material loss factor of the cord (HMPE)
  double loss_reference_hz = 10.0;            // as the net's
  double loss_band_low_hz = 1.0;
  double loss_band_high_hz = 1000.0;
  double hysteresis_loss = 0.0;               // as the net's (HMPE braid; see docs)
  double reversal_stiffness_ratio = 3.0;
};

// The rope the net is hung on along its top edge, between the two corners the wires carry (a net
// is mounted on ropes: its edge twine alone would be the load path to the corners). Its stiffness
// is its own, at any resolution, where the edge strip of twine lumped into the top ties is the
// discretisation's (docs/SIMULATOR.md, "Material model", Convergence (k)). PE like the netting:
// the twine's loss and knot friction. TOML: [net.headrope]. ea_n = 0: no headrope.
struct HeadropeConfig {
  double ea_n = 15000.0;                      // E*A of the rope (4 mm class PE, see docs)
  double linear_density_kgpm = 0.0067;        // its mass per metre, part of the net's areal figure
};

struct NetConfig {
  NetModel model = NetModel::kSoft;
  double width_m = 5.0;                       // paper §V
  double height_m = 3.0;
  double areal_density_kgpm2 = 0.045;         // paper §VI (polyethylene, 12 cm mesh): the finished
                                              // net, twine + knots + headrope
  int nodes_across = 11;                      // discretisation (width direction); refining it
  int nodes_down = 7;                         // converges (k = EA_strip / L_tie)
  // Aerodynamics of the mesh: drag on the normal relative air speed of each triangle.
  // Paper: no net aerodynamics. A real 12 cm PE net is ~0.03-0.04 (solidity ~3 % x Cd 1.2) and
  // then trails ~70 deg at 7 m/s; the default keeps a light drag so the net still hangs ~30 deg.
  double drag_coefficient = 0.01;             // per net area
  double linear_damping_nspm2 = 0.02;         // N s/m per m^2, small viscous air damping
  NetMaterialConfig material;
  HeadropeConfig headrope;
};

struct WireConfig {
  double length_m = 1.0;                      // unstretched, attachment point to net corner
  double attach_below_cog_m = 0.10;           // paper §V
  CordMaterialConfig material;
  double stiffness_npm() const { return material.ea_n / length_m; }   // k = EA / L
};

struct AircraftConfig {
  bool enabled = true;
  double mass_kg = 3.0;                       // paper §V / Skywalker X8 airframe
  Vec3 inertia_kgm2{0.18, 0.15, 0.32};
  double speed_mps = 15.0;                    // paper §V
  Vec3 start_ned_m{-180.0, 0.0, -17.4};       // on the runway at net-centre height; reaches
                                              // x = 0 (the catch point) at t = 12 s
  double course_deg = 0.0;
  double span_m = 2.12;
  double root_chord_m = 0.70;
  double sweep_deg = 30.0;
  double thickness_m = 0.12;
  double wing_area_m2 = 0.80;
  double cl_alpha_per_rad = 3.5;
  double cl_max = 1.1;
  double cd0 = 0.03;
  double induced_drag_k = 0.06;
  double cd_90 = 1.2;                         // flat-plate normal force (drag at 90 deg; the stalled lift's too)
  double rotational_damping_nms = 0.3;        // aerodynamic damping of the body rates
  double hull_margin_m = 0.01;
};

struct HookConfig {
  // Hook points in the aircraft body frame (x fwd, y right, z down), ahead of nose / leading edges.
  std::vector<Vec3> points_body_m{{0.38, 0.0, 0.0},  {0.21, 0.30, 0.0},  {0.21, -0.30, 0.0},
                                  {0.04, 0.60, 0.0}, {0.04, -0.60, 0.0}, {-0.14, 0.90, 0.0},
                                  {-0.14, -0.90, 0.0}};  // ~3 cm ahead of the hull edge
  double engage_distance_m = 0.05;            // hook within this of a net triangle -> engages
  double break_force_n = 0.0;                 // estimated anchor load that tears a hook out; 0 = never
  double engage_window_s = 1.0;               // hooks engage only this long after the first one
  // Snag points along the trailing edge and the tips, at most this far apart (airframe_outline.h):
  // where the net closing behind the aircraft catches on it. 0 = the hooks alone.
  double snag_spacing_m = 0.30;
};

struct WindConfig {
  Vec3 steady_ned_mps{0.0, 0.0, 0.0};
  // The same steady wind by speed and direction (meteorological: the direction it blows FROM,
  // degrees clockwise from north); added to steady_ned_mps.
  double speed_mps = 0.0;
  double from_deg = 0.0;
  // Dryden (MIL-F-8785C low altitude): sigma_w = 0.1 * w20; lengths and the other sigmas from
  // the formation altitude. 0 = no turbulence. Explicit sigmas/lengths override when > 0.
  // `turbulence = "light" | "moderate" | "severe"` sets w20 to MIL-F-8785C's 15 / 30 / 45 kt.
  double turbulence_w20_mps = 0.0;
  Vec3 sigma_mps{0.0, 0.0, 0.0};
  Vec3 length_m{0.0, 0.0, 0.0};
};

// The steady wind in NED: steady_ned_mps + speed_mps from from_deg.
Vec3 steady_wind_ned_mps(const WindConfig& c);

struct SimConfig {
  WorldConfig world;
  MultirotorConfig multirotor;
  NetConfig net;
  WireConfig wires;
  AircraftConfig aircraft;
  HookConfig hooks;
  WindConfig wind;
  SensorsConfig sensors;

  double net_mass_kg() const { return net.width_m * net.height_m * net.areal_density_kgpm2; }
  double hover_load_kg() const {
    return multirotor.hover_load_kg >= 0 ? multirotor.hover_load_kg : 0.5 * net_mass_kg();
  }
  // Rest geometry of the net centre below the multirotors' CoG: attachment + cord + half the net
  // (the controller's formation.net_center_below_m is derived from it).
  double net_center_below_m() const { return wires.attach_below_cog_m + wires.length_m + 0.5 * net.height_m; }
  double max_thrust_n() const {
    return multirotor.thrust_to_hover_ratio * (multirotor.mass_kg + hover_load_kg()) *
           world.gravity_mps2;
  }
};

// Bad configuration: the one config error type; the message names file:line, table.key and
// what is wrong.
using ConfigError = config::ConfigError;

// The top-level tables parse_sim_config reads (a tool that flies the simulator alone, such as
// netrec-sim-bench, rejects any other table of its --set instead of ignoring it).
inline constexpr std::array<const char*, 8> kSimConfigTables{"world", "multirotor", "net", "wires",
                                                             "aircraft", "hooks", "wind", "sensors"};

// Reads the kSimConfigTables of a scenario (other top-level tables are ignored: they belong to hil/). Unknown keys inside these
// tables, wrong types and out-of-range values throw ConfigError("net.nodes_across: ..."). Keys
// absent keep the defaults above.
SimConfig parse_sim_config(const toml::table& root);
// Checks a config for consistency (also called by parse and by World); throws ConfigError.
void validate_sim_config(const SimConfig& cfg);

}  // namespace netrec::sim
