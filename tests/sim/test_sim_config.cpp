// parse_sim_config: empty = paper defaults, every table read, errors name file:line table.key.
#include <gtest/gtest.h>

#include <cmath>
#include <toml++/toml.h>

#include "netrec/sim/sim_config.h"

using namespace netrec::sim;

namespace {
SimConfig parse(const std::string& text) { return parse_sim_config(toml::parse(std::string_view(text), std::string_view("scenario.toml"))); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SimConfig, EmptyFileIsThePaperScenario) {
  const SimConfig c = parse("");
  EXPECT_DOUBLE_EQ(c.multirotor.mass_kg, 6.0);              // §V m_1,2
  EXPECT_DOUBLE_EQ(c.aircraft.mass_kg, 3.0);                // §V m_f
  EXPECT_DOUBLE_EQ(c.aircraft.speed_mps, 15.0);             // §V
  EXPECT_DOUBLE_EQ(c.net.width_m, 5.0);
  EXPECT_DOUBLE_EQ(c.net.height_m, 3.0);
  EXPECT_NEAR(c.net_mass_kg(), 0.675, 1e-12);               // 5 x 3 m at 45 g/m^2
  EXPECT_DOUBLE_EQ(c.wires.attach_below_cog_m, 0.10);
  EXPECT_DOUBLE_EQ(c.multirotor.motor_to_motor_m, 1.0);
  EXPECT_DOUBLE_EQ(c.world.gravity_mps2, 9.81);
  // Hover at half the available thrust, load share included.
  EXPECT_NEAR(c.max_thrust_n(), std::cbrt(4.0) * (6.0 + 0.3375) * 9.81, 1e-9);  // half power = 2^(2/3) thrust
  EXPECT_NEAR(c.net_center_below_m(), 2.6, 1e-12);
}

TEST(SimConfig, ReadsEveryTable) {
  const SimConfig c = parse(R"(
[world]
physics_rate_hz = 2000
origin_lat_deg = 10.5
[multirotor]
mass_kg = 5
start_ned_m_1 = [0, 3, -25]
[net]
model = "rigid"
nodes_across = 15
nodes_down = 9
[net.material]
twine_ea_n = 3000
loss_factor = 0.2
hysteresis_loss = 0.4
[wires.material]
ea_n = 5000
hysteresis_loss = 0.1
loss_band_low_hz = 0.1
loss_band_high_hz = 10000
[aircraft]
speed_mps = 14
enabled = false
[hooks]
points_body_m = [[0.4, 0, 0], [0.2, 0.3, 0]]
break_force_n = 150
snag_spacing_m = 0.15
[wind]
steady_ned_mps = [-5, 0, 0]
turbulence_w20_mps = 7.5
[sensors.load_cell]
rate_sps = 1000
[sensors.encoder]
field_error_probability = 0.01
a1_sign = 1
[sensors.gnss]
format = "both"
mean_fixed_s = 30
[sensors.attitude]
rate_hz = 25
)");
  EXPECT_EQ(c.world.physics_rate_hz, 2000);
  EXPECT_EQ(c.world.origin.lat_deg, 10.5);
  EXPECT_EQ(c.multirotor.mass_kg, 5);
  EXPECT_EQ(c.multirotor.start_ned_m_1[2], -25);
  EXPECT_EQ(c.net.model, NetModel::kRigid);
  EXPECT_EQ(c.net.nodes_across, 15);
  EXPECT_EQ(c.net.material.twine_ea_n, 3000);
  EXPECT_EQ(c.net.material.loss_factor, 0.2);
  EXPECT_EQ(c.net.material.hysteresis_loss, 0.4);
  EXPECT_EQ(c.wires.material.hysteresis_loss, 0.1);
  EXPECT_EQ(c.wires.material.ea_n, 5000);
  EXPECT_EQ(c.wires.material.loss_band_low_hz, 0.1);
  EXPECT_EQ(c.wires.material.loss_band_high_hz, 10000);
  EXPECT_EQ(c.wires.stiffness_npm(), 5000);  // k = EA / L with L = 1 m
  EXPECT_FALSE(c.aircraft.enabled);
  ASSERT_EQ(c.hooks.points_body_m.size(), 2u);
  EXPECT_EQ(c.hooks.points_body_m[1][1], 0.3);
  EXPECT_EQ(c.hooks.break_force_n, 150);
  EXPECT_EQ(c.hooks.snag_spacing_m, 0.15);
  EXPECT_EQ(c.wind.steady_ned_mps[0], -5);
  EXPECT_EQ(c.wind.turbulence_w20_mps, 7.5);
  EXPECT_EQ(c.sensors.load_cell.rate_sps, 1000);
  EXPECT_EQ(c.sensors.encoder.field_error_probability, 0.01);
  EXPECT_EQ(c.sensors.encoder.a1_sign, 1.0);
  EXPECT_EQ(c.sensors.gnss.format, GnssOutputFormat::kBoth);
  EXPECT_EQ(c.sensors.gnss.mean_fixed_s, 30);
  EXPECT_EQ(c.sensors.attitude.rate_hz, 25);
  EXPECT_EQ(c.net.nodes_down, 9);
}

TEST(SimConfig, IgnoresOtherTopLevelTables) {
  // [controller], [run] ... belong to hil/; the simulator reads only its own tables.
  EXPECT_NO_THROW(parse("[controller]\nkp = 3\n[run]\nduration_s = 10\n"));
}

TEST(SimConfig, UnknownKeyIsNamedWithFileAndLine) {
  const std::string e = error_of("[net]\nnodes_across = 11\nnodes_acros = 5\n");
  EXPECT_NE(e.find("scenario.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("net.nodes_acros"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(SimConfig, ReadsEveryTableItLists) {
  // kSimConfigTables is what netrec-sim-bench accepts for --set: each must be a table the parser
  // reads (an unknown key in it is an error, not ignored).
  for (const char* t : kSimConfigTables) {
    const std::string e = error_of(std::string("[") + t + "]\nno_such_key = 1\n");
    EXPECT_NE(e.find(std::string(t) + ".no_such_key: unknown key"), std::string::npos) << t << ": " << e;
  }
}

TEST(SimConfig, UnknownKeyInSensorSubtable) {
  const std::string e = error_of("[sensors.gnss]\nrate = 5\n");
  EXPECT_NE(e.find("sensors.gnss.rate"), std::string::npos) << e;
  const std::string e2 = error_of("[sensors]\nbarometer = 1\n");
  EXPECT_NE(e2.find("sensors.barometer"), std::string::npos) << e2;
}

TEST(SimConfig, RemovedSolverKeysPointToTheMaterial) {
  // The position-based cloth's solver settings are gone: the stiffness is the material's.
  const std::string e = error_of("[net]\nposition_iterations = 4\n");
  EXPECT_NE(e.find("net.position_iterations: removed"), std::string::npos) << e;
  EXPECT_NE(e.find("[net.material]"), std::string::npos) << e;
  EXPECT_NE(error_of("[wires]\nstiffness_npm = 3000\n").find("wires.stiffness_npm: removed"), std::string::npos);
  EXPECT_NE(error_of("[net.material]\ntwine_ea = 5\n").find("net.material.twine_ea: unknown key"), std::string::npos);
  EXPECT_NE(error_of("[wires.material]\nea_n = 0\n").find("wires.material.ea_n: 0 out of range"), std::string::npos);
}

TEST(SimConfig, LossBandMustHoldTheLossFactor) {
  // The material's Maxwell arms (one per decade of the band) must hold loss_factor over the band.
  EXPECT_NE(error_of("[net.material]\nloss_band_low_hz = 20\n").find("net.material.loss_band_low_hz, loss_band_high_hz: the band must contain"),
            std::string::npos);
  EXPECT_NE(error_of("[wires.material]\nloss_band_low_hz = 0.001\nloss_band_high_hz = 1e5\n").find("wires.material.loss_band_low_hz, loss_band_high_hz: at most"),
            std::string::npos);
  EXPECT_NE(error_of("[net.material]\nloss_factor = 1.0\n").find("net.material.loss_factor: a loss factor of 1"), std::string::npos);
  // A band of one frequency has one arm, g = 2 eta / (1 - eta): 0.8 holds (g = 8).
  EXPECT_EQ(error_of("[net.material]\nloss_factor = 0.8\nloss_band_low_hz = 10\nloss_band_high_hz = 10\n"), "");
}

TEST(SimConfig, HysteresisLossMustBeReachableByTheReversalStiffness) {
  // The knot slider loses at most 1 - 1/r per cycle: 0.6 needs r > 2.5. Each key is in range on
  // its own; together they are refused by the config reader, naming both keys and the block.
  EXPECT_NE(error_of("[net.material]\nhysteresis_loss = 0.6\nreversal_stiffness_ratio = 2.5\n")
                .find("net.material.hysteresis_loss, reversal_stiffness_ratio: hysteresis loss 0.6"),
            std::string::npos);
  EXPECT_NE(error_of("[wires.material]\nhysteresis_loss = 0.6\nreversal_stiffness_ratio = 2.5\n").find("wires.material.hysteresis_loss"),
            std::string::npos);
  EXPECT_EQ(error_of("[net.material]\nhysteresis_loss = 0.5\nreversal_stiffness_ratio = 2.5\n"), "");
}

TEST(SimConfig, HeadropeIsReadAndCannotOutweighTheNet) {
  // [net.headrope]: read, 0 = none; its mass is part of the net's areal figure, so a rope heavier
  // than the whole net is refused naming the key (5 m x 0.14 kg/m = 0.7 kg > 0.675 kg).
  const SimConfig c = parse("[net.headrope]\nea_n = 0\nlinear_density_kgpm = 0.01\n");
  EXPECT_EQ(c.net.headrope.ea_n, 0.0);
  EXPECT_EQ(c.net.headrope.linear_density_kgpm, 0.01);
  EXPECT_EQ(parse("").net.headrope.ea_n, 15000.0);
  EXPECT_NE(error_of("[net.headrope]\nlinear_density_kgpm = 0.14\n").find("net.headrope.linear_density_kgpm: the headrope"),
            std::string::npos);
  EXPECT_NE(error_of("[net.headrope]\nea_n = -1\n").find("net.headrope.ea_n"), std::string::npos);
  EXPECT_NE(error_of("[net.headrope]\nbreaking_n = 3000\n").find("net.headrope.breaking_n: unknown key"), std::string::npos);
}

TEST(SimConfig, WrongTypesAndRanges) {
  EXPECT_NE(error_of("[net]\nnodes_across = \"many\"\n").find("net.nodes_across: expected an integer"), std::string::npos);
  EXPECT_NE(error_of("[net]\nnodes_across = 2\n").find("net.nodes_across: 2 out of range"), std::string::npos);
  EXPECT_NE(error_of("[world]\nphysics_rate_hz = 5\n").find("world.physics_rate_hz"), std::string::npos);
  EXPECT_NE(error_of("[wind]\nsteady_ned_mps = [1, 2]\n").find("wind.steady_ned_mps: expected an array of 3"), std::string::npos);
  EXPECT_NE(error_of("[wind]\nsteady_ned_mps = [1, \"x\", 2]\n").find("wind.steady_ned_mps[1]: expected a number"), std::string::npos);
  EXPECT_NE(error_of("[net]\nmodel = \"jelly\"\n").find("\"jelly\" is not one of \"soft\", \"rigid\""), std::string::npos);
  EXPECT_NE(error_of("[aircraft]\nenabled = 1\n").find("aircraft.enabled: expected true or false"), std::string::npos);
  EXPECT_NE(error_of("net = 3\n").find("net: expected a table"), std::string::npos);
  EXPECT_NE(error_of("[sensors.encoder]\na2_sign = 0.5\n").find("sensors.encoder.a2_sign: must be 1 or -1"), std::string::npos);
  EXPECT_NE(error_of("[multirotor]\nthrust_to_hover_ratio = 1.0\n").find("multirotor.thrust_to_hover_ratio"), std::string::npos);
  EXPECT_NE(error_of("[multirotor]\nstart_ned_m_1 = [0, 0, -20]\nstart_ned_m_2 = [0, 0, -20]\n").find("0.5 m apart"),
            std::string::npos);
}

// Wind by speed and meteorological direction (where it blows FROM): 6 m/s from the north is an
// air velocity of 6 m/s toward the south; from 90 deg (east) toward the west. Added to the NED
// components. Turbulence levels are MIL-F-8785C's W20 = 15 / 30 / 45 kt.
TEST(SimConfig, WindBySpeedDirectionAndTurbulenceLevel) {
  SimConfig c = parse("[wind]\nspeed_mps = 6\nfrom_deg = 0\nsteady_ned_mps = [0, 1, 0]\n");
  Vec3 w = steady_wind_ned_mps(c.wind);
  EXPECT_NEAR(w[0], -6.0, 1e-12);
  EXPECT_NEAR(w[1], 1.0, 1e-12);
  c = parse("[wind]\nspeed_mps = 4\nfrom_deg = 90\n");
  w = steady_wind_ned_mps(c.wind);
  EXPECT_NEAR(w[0], 0.0, 1e-12);
  EXPECT_NEAR(w[1], -4.0, 1e-12);
  EXPECT_NEAR(parse("[wind]\nturbulence = \"light\"\n").wind.turbulence_w20_mps, 15.0 * 0.514444, 1e-9);
  EXPECT_NEAR(parse("[wind]\nturbulence = \"severe\"\n").wind.turbulence_w20_mps, 45.0 * 0.514444, 1e-9);
  EXPECT_EQ(parse("[wind]\nturbulence = \"none\"\n").wind.turbulence_w20_mps, 0.0);
  EXPECT_NE(error_of("[wind]\nturbulence = \"gale\"\n").find("wind.turbulence: \"gale\" is not one of"), std::string::npos);
  EXPECT_NE(error_of("[wind]\nturbulence = \"light\"\nturbulence_w20_mps = 3\n").find("scenario.toml:2: wind.turbulence: give either"),
            std::string::npos);
  EXPECT_NE(error_of("[wind]\nspeed_mps = -1\n").find("wind.speed_mps"), std::string::npos);
}

TEST(SimConfig, IntegersAcceptedWhereFloatsExpected) {
  const SimConfig c = parse("[aircraft]\nspeed_mps = 12\n");
  EXPECT_EQ(c.aircraft.speed_mps, 12.0);
}

// The port onto config::TableReader (the one reader) keeps every bound and names file:line.
TEST(SimConfig, ErrorsNameFileLineAndKeyThroughTheSharedReader) {
  const std::string removed = error_of("[net]\nwidth_m = 5\nfriction = 0.3\n");
  EXPECT_EQ(removed.rfind("scenario.toml:3: net.friction: removed", 0), 0u) << removed;
  const std::string wire = error_of("[wires]\n\ndamping_nspm = 2\n");
  EXPECT_EQ(wire.rfind("scenario.toml:3: wires.damping_nspm: removed", 0), 0u) << wire;
  const std::string sub = error_of("[sensors.attitude]\nrate_hz = 0\n");
  EXPECT_EQ(sub.rfind("scenario.toml:2: sensors.attitude.rate_hz: 0 out of range [0.1, 10000]", 0), 0u) << sub;
  const std::string hook = error_of("[hooks]\npoints_body_m = [[0.4, 0, 0], [0, 11, 0]]\n");
  EXPECT_NE(hook.find("scenario.toml:2: hooks.points_body_m[1][1]: 11 out of range [-10, 10]"), std::string::npos) << hook;
  EXPECT_NE(error_of("[multirotor]\nstart_ned_m_1 = [0, 2e7, -20]\n").find("multirotor.start_ned_m_1[1]: 2e+07 out of range"),
            std::string::npos);
  EXPECT_NE(error_of("[sensors.gnss]\nformat = \"nmea\"\n").find("sensors.gnss.format: \"nmea\" is not one of \"ubx\", \"rtklib\", \"both\""),
            std::string::npos);
  EXPECT_NE(error_of("sensors = [1]\n").find("sensors: expected a table, got an array"), std::string::npos);
  EXPECT_NE(error_of("[net]\nmaterial = 4\n").find("net.material: expected a table"), std::string::npos);
  EXPECT_NE(error_of("[multirotor]\nmotor_count = 4.5\n").find("multirotor.motor_count: expected an integer, got a float"),
            std::string::npos);
  EXPECT_NE(error_of("[world]\ngravity_mps2 = nan\n").find("world.gravity_mps2: must be finite"), std::string::npos);
}

TEST(SimConfig, EnumsAndSignsRoundTrip) {
  EXPECT_EQ(parse("[sensors.gnss]\nformat = \"rtklib\"\n").sensors.gnss.format, GnssOutputFormat::kRtklibLlh);
  EXPECT_EQ(parse("[net]\nmodel = \"soft\"\n").net.model, NetModel::kSoft);
  EXPECT_EQ(parse("[sensors.encoder]\na2_sign = -1\n").sensors.encoder.a2_sign, -1.0);
  EXPECT_EQ(parse("[sensors.gnss]\ngps_week = 2300\n").sensors.gnss.gps_week, 2300);
}
