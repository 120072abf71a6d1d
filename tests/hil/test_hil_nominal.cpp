// The paper's nominal catch end to end (simulator -> firmware -> CAN -> tension driver, GNSS
// bytes -> GNSS feed -> controller -> simulator), lockstep determinism, and exact replay.
// References: paper §V / Fig. 11 (net at 7 m/s along-track at impact), Fig. 10 (steady vertical
// tension ½ (m_net + m_f) g ≈ 18.0 N per wire), Fig. 4 (supervisor sequence).
#include <gtest/gtest.h>

#include "hil_test_util.h"

using namespace hiltest;

class NominalCatch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_a = temp_dir("hil_nominal_a");
    dir_b = temp_dir("hil_nominal_b");
    a = run("paper-nominal.toml", dir_a, 1);
    b = run("paper-nominal.toml", dir_b, 1);
  }
  static inline fs::path dir_a, dir_b;
  static inline nlohmann::json a, b;
};

TEST_F(NominalCatch, CaughtAtSevenMetresPerSecondInsideTheNet) {
  EXPECT_TRUE(a["caught"].get<bool>());
  EXPECT_EQ(a["final_supervisor_state"], "END");
  EXPECT_NEAR(a["net_speed_at_impact_mps"].get<double>(), 7.0, 0.2);
  EXPECT_TRUE(a["within_net_area"].get<bool>());
  const auto off = a["impact_offset_m"];
  EXPECT_LE(std::abs(off[0].get<double>()), 2.5);   // half the 5 m net width
  EXPECT_LE(std::abs(off[1].get<double>()), 1.5);   // half the 3 m net height
  // Relative impact speed: aircraft (~15 m/s, slowed by drag) minus net (7 m/s).
  EXPECT_NEAR(a["impact_relative_speed_mps"].get<double>(), 8.0, 0.6);
  // Fig. 10: steady vertical tension per wire ≈ ½ (0.675 + 3) kg · 9.81 ≈ 18.0 N. Here only a
  // sanity bound (25 %): 2 s after END the aircraft still swings; the simulator's own tests check
  // the settled value to 3 %.
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(a["steady_tension_z_n"][i].get<double>(), 18.03, 4.5) << "wire " << i;
  EXPECT_TRUE(a["steady_settled"].is_boolean());
  // The impact beside the paper's model (eq. 23, 25): the along-track common velocity and the
  // net's impulse. The wires and gravity act during the ~0.4 s contact too, hence 3 % and 5 %.
  const auto& im = a["impact"];
  ASSERT_TRUE(im.is_object());
  ASSERT_TRUE(im["ended"].get<bool>());
  const double v_sim = im["simulated"]["common_velocity_ned_mps"][0].get<double>();
  const double v_model = im["model"]["common_velocity_ned_mps"][0].get<double>();
  EXPECT_NEAR(v_sim, v_model, 0.03 * v_model);
  const double j_sim = im["simulated"]["net_impulse_norm_ns"].get<double>();
  const double j_model = im["model"]["net_impulse_norm_ns"].get<double>();
  EXPECT_NEAR(j_sim, j_model, 0.05 * j_model);
  EXPECT_GT(im["dt_s"].get<double>(), 0.0);
  EXPECT_TRUE(a["finite"].get<bool>());
}

// The arrest (the net's first snap, sim::ArrestWindow) as summary.json reports it: inside the
// whole run's peak (the same truths, a sub-window), a real load, and over well before the swing.
TEST_F(NominalCatch, TheArrestPeakIsPartOfTheWholeRunsPeak) {
  ASSERT_TRUE(a["arrest_peak_tension_n"].is_array()) << a["arrest_peak_tension_n"];
  for (int i = 0; i < 2; ++i) {
    const double arrest_n = a["arrest_peak_tension_n"][i].get<double>();
    EXPECT_GT(arrest_n, 0.0) << "wire " << i;
    // A snap, not the hanging load (measured 135 / 141 N against 18 N).
    EXPECT_GT(arrest_n, 2.0 * a["steady_tension_z_n"][i].get<double>()) << "wire " << i;
    EXPECT_LE(arrest_n, a["peak_tension_n"][i].get<double>()) << "wire " << i;
  }
  ASSERT_TRUE(a["arrest_end_s"].is_number()) << a["arrest_end_s"];
  EXPECT_GT(a["arrest_end_s"].get<double>(), 0.0);  // measured 1.0 s (the impact's dt 0.37 s)
  EXPECT_LT(a["arrest_end_s"].get<double>(), 2.0);
}

TEST_F(NominalCatch, SupervisorFollowsThePaperSequence) {
  std::vector<std::string> states;
  for (const auto& s : a["supervisor_states"]) states.push_back(s[1].get<std::string>());
  const std::vector<std::string> want = {"INIT", "STANDBY", "APPROACH", "START", "CATCH", "END"};
  EXPECT_EQ(states, want);
}

TEST_F(NominalCatch, TheRealSensorChainWasUsed) {
  const auto& p = a["pipeline"];
  EXPECT_EQ(a["sensors"], "drivers");
  EXPECT_GT(p["can_frames"].get<int>(), 10000);
  EXPECT_GT(p["tension_samples"].get<int>(), 10000);
  EXPECT_GT(p["gnss_fixes"].get<int>(), 100);
  EXPECT_EQ(p["decode_errors"].get<int>(), 0);
  // Every CAN frame is in the candump log, and the GNSS bytes of each vehicle are on disk.
  const std::string can = slurp(dir_a / "can.log");
  EXPECT_EQ(static_cast<int>(std::count(can.begin(), can.end(), '\n')), p["can_frames"].get<int>());
  for (const char* g : {"gnss_fw.ubx", "gnss_mr1.ubx", "gnss_mr2.ubx"}) {
    const std::string bytes = slurp(dir_a / g);
    ASSERT_GT(bytes.size(), 1000u) << g;
    EXPECT_EQ(static_cast<uint8_t>(bytes[0]), 0xB5) << g;  // UBX sync
  }
}

TEST_F(NominalCatch, LockstepIsByteIdentical) {
  for (const char* f : {"run.lcmlog", "can.log", "gnss_fw.ubx", "gnss_mr1.ubx", "gnss_mr2.ubx", "scenario.toml"}) {
    const std::string x = slurp(dir_a / f), y = slurp(dir_b / f);
    EXPECT_GT(x.size(), 0u) << f;
    EXPECT_TRUE(x == y) << f << " differs between two runs with the same seed";
  }
  EXPECT_EQ(without_wall_time(a).dump(), without_wall_time(b).dump());
}

TEST_F(NominalCatch, ADifferentSeedGivesADifferentRun) {
  const auto d = temp_dir("hil_nominal_seed2");
  const auto c = run("paper-nominal.toml", d, 2);
  EXPECT_NE(slurp(dir_a / "run.lcmlog"), slurp(d / "run.lcmlog"));
  EXPECT_TRUE(c["caught"].get<bool>());
}

TEST_F(NominalCatch, ReplayReproducesTheControllerOutputsExactly) {
  const auto json = dir_a / "replay.json";
  ASSERT_EQ(sh(bin("netrec-replay") + " " + dir_a.string() + " --json --tolerance 0 > " + json.string() + " 2>/dev/null"), 0);
  const auto j = nlohmann::json::parse(slurp(json));
  for (const char* ch : {"SETPOINT_MR1", "SETPOINT_MR2", "SUPERVISOR_STATE"}) {
    const auto& c = j["channels"][ch];
    EXPECT_GT(c["compared"].get<int>(), 1000) << ch;
    EXPECT_EQ(c["max_abs_error"].get<double>(), 0.0) << ch;
    EXPECT_EQ(c["missing"].get<int>(), 0) << ch;
    EXPECT_TRUE(c["first_divergence_t_s"].is_null()) << ch;
  }
  // The replayed outputs are a new LCM log with the same setpoint bytes.
  EXPECT_TRUE(fs::exists(dir_a / "replay.lcmlog"));
}

TEST_F(NominalCatch, ReplayDetectsADifferentController) {
  // Same inputs, a controller with another velocity gain: the outputs must diverge (exit 1).
  const auto cfg = dir_a / "other.toml";
  {
    std::ofstream f(cfg);
    f << slurp(dir_a / "scenario.toml") << "\n";
  }
  // Append an override by rewriting the gain (the effective TOML lists it under controller.formation).
  std::string text = slurp(cfg);
  const auto pos = text.find("velocity_gain_n_per_mps = [ 20.0, 20.0, 20.0 ]");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, std::string("velocity_gain_n_per_mps = [ 20.0, 20.0, 20.0 ]").size(), "velocity_gain_n_per_mps = [ 19.0, 19.0, 19.0 ]");
  std::ofstream(cfg) << text;
  const auto json = dir_a / "replay_other.json";
  EXPECT_EQ(sh(bin("netrec-replay") + " " + (dir_a / "run.lcmlog").string() + " --config " + cfg.string() + " --out " +
               (dir_a / "other.lcmlog").string() + " --json > " + json.string() + " 2>/dev/null"),
            1);
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_FALSE(j["within_tolerance"].get<bool>());
  EXPECT_GT(j["channels"]["SETPOINT_MR1"]["max_abs_error"].get<double>(), 1e-3);
  EXPECT_FALSE(j["channels"]["SETPOINT_MR1"]["first_divergence_t_s"].is_null());
}
