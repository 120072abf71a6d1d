// The scenario layer: `[scenario] base =` chains merge key by key (base first), cycles and
// missing bases are errors naming the chain, --set overrides land typed, errors point at the
// file and line a key is written in, and the effective TOML reads back as itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "netrec/config/toml_reader.h"
#include "netrec/control/controller_config_toml.h"
#include "netrec/scenario/effective_config.h"
#include "netrec/scenario/hil_keys.h"

namespace netrec::scenario {
namespace {

namespace fs = std::filesystem;

class ScenarioLayer : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("netrec_scenario_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sub");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
    try {
      load(path, sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(ScenarioLayer, BaseChainMergesKeyByKey) {
  write("root.toml", "[hil]\ncontroller_rate_hz = 50.0\n[controller.profile]\nduration_s = 10.0\ndistance_m = 30.0\n");
  write("sub/mid.toml", "[scenario]\nbase = \"../root.toml\"\nname = \"mid\"\n[controller.profile]\ndistance_m = 35.0\n");
  const std::string top = write("top.toml", "[scenario]\nbase = \"sub/mid.toml\"\n[faults]\nlcm_loss = 0.1\n");
  const Effective e = load(top);
  ASSERT_EQ(e.chain.size(), 3u);
  EXPECT_EQ(e.chain[1], (dir_ / "sub/mid.toml").string());
  EXPECT_EQ(e.root["controller"]["profile"]["duration_s"].value_or(0.0), 10.0);  // from root
  EXPECT_EQ(e.root["controller"]["profile"]["distance_m"].value_or(0.0), 35.0);  // mid over root
  EXPECT_EQ(e.root["scenario"]["name"].value_or(std::string()), "mid");
  EXPECT_EQ(e.root["faults"]["lcm_loss"].value_or(0.0), 0.1);
  EXPECT_FALSE(e.root["scenario"]["base"]);  // the effective config has no base any more
  EXPECT_EQ(controller_rate_hz(e), 50.0);
  const auto cfg = e.read(control::parse_controller_config);
  EXPECT_EQ(cfg.profile.duration_s, 10.0);
  EXPECT_EQ(cfg.profile.distance_m, 35.0);
}

TEST_F(ScenarioLayer, ErrorsPointAtTheFileThatHasTheKey) {
  write("base.toml", "[controller.profile]\n\ndurration_s = 10.0\n");
  const std::string top = write("top.toml", "[scenario]\nbase = \"base.toml\"\n");
  try {
    load(top).read(control::parse_controller_config);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "base.toml").string() + ":3: controller.profile.durration_s: unknown key");
  }
  // A cross-key validation error names the file asked for.
  const std::string bad = write("bad.toml", "[controller.profile]\nduration_s = -1.0\n");
  try {
    load(bad).read(control::parse_controller_config);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ": controller.profile.duration_s", 0), 0u) << e.what();
  }
}

TEST_F(ScenarioLayer, CyclesAndMissingBases) {
  write("a.toml", "[scenario]\nbase = \"b.toml\"\n");
  write("b.toml", "[scenario]\nbase = \"a.toml\"\n");
  const std::string a = (dir_ / "a.toml").string(), b = (dir_ / "b.toml").string();
  EXPECT_EQ(error_of(a), b + ": scenario.base: cycle " + a + " -> " + b + " -> " + a);
  const std::string self = write("self.toml", "[scenario]\nbase = \"self.toml\"\n");
  EXPECT_NE(error_of(self).find("cycle"), std::string::npos);
  const std::string lost = write("lost.toml", "[scenario]\nbase = \"nowhere.toml\"\n");
  EXPECT_EQ(error_of(lost), lost + ": scenario.base: " + (dir_ / "nowhere.toml").string() + ": no such file");
  const std::string num = write("num.toml", "[scenario]\nbase = 3\n");
  EXPECT_EQ(error_of(num), num + ":2: scenario.base: expected a file name (a string)");
}

TEST_F(ScenarioLayer, SetOverridesAfterTheChain) {
  write("base.toml", "[faults]\nlcm_loss = 0.0\n");
  const std::string top = write("top.toml", "[scenario]\nbase = \"base.toml\"\n[faults]\nlcm_loss = 0.1\n");
  const Effective e = load(top, {"faults.lcm_loss=0.2", "controller.runway.origin_ned_m=[1, 2, 3]", "hil.sensors=\"truth\""});
  EXPECT_EQ(e.root["faults"]["lcm_loss"].value_or(0.0), 0.2);
  EXPECT_EQ(e.root["controller"]["runway"]["origin_ned_m"][2].value_or(0), 3);
  EXPECT_EQ(e.root["hil"]["sensors"].value_or(std::string()), "truth");
  EXPECT_EQ(error_of(top, {"faults.lcm_loss"}), "--set faults.lcm_loss: expected key=value (e.g. faults.lcm_loss=0.05)");
  EXPECT_EQ(error_of(top, {"=3"}), "--set =3: expected key=value (e.g. faults.lcm_loss=0.05)");
  EXPECT_EQ(error_of(top, {"faults..x=3"}), "--set faults..x=3: bad key 'faults..x' (dotted bare keys only)");
  EXPECT_EQ(error_of(top, {"faults.lcm_loss.x=3"}), "--set faults.lcm_loss.x=3: lcm_loss is not a table");
  EXPECT_NE(error_of(top, {"faults.lcm_loss=zero"}).find("--set faults.lcm_loss=zero: bad value"), std::string::npos);
  // A bad value given by --set is reported as coming from --set.
  try {
    load(top, {"controller.profile.duration_s=\"long\""}).read(control::parse_controller_config);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set controller.profile.duration_s", 0), 0u) << e.what();
  }
}

TEST_F(ScenarioLayer, EffectiveTomlReadsBackAsItself) {
  write("base.toml", "[controller.profile]\nduration_s = 10.0\n[world]\norigin_lat_deg = 47.5\n");
  const std::string top = write("top.toml", "[scenario]\nbase = \"base.toml\"\nname = \"t\"\n[faults]\nlcm_loss = 0.05\n");
  const Effective e = load(top, {"wind.steady_ned_mps=[0.0, 3.0, 0.0]"});
  const std::string text = e.to_toml();
  const Effective again = load_text(text, "effective.toml");
  EXPECT_EQ(again.to_toml(), text);
  EXPECT_EQ(again.root["controller"]["profile"]["duration_s"].value_or(0.0), 10.0);
  EXPECT_EQ(again.root["wind"]["steady_ned_mps"][1].value_or(0.0), 3.0);
  EXPECT_EQ(text.find("base"), std::string::npos) << text;
}

// A string value that starts with a newline (or holds one) must read back as itself: written as
// a multi-line string, TOML would trim the newline after the opening quotes (fuzz_scenario_override
// found `controller="\net_area"` read back as "et_area").
TEST(ScenarioLayerNoFile, StringsWithNewlinesReadBackAsThemselves) {
  for (const std::string value : {"\nfirst line dropped?", "two\nlines", "\n", "tab\tand\r\nend\n"}) {
    toml::table root;
    root.insert("note", value);
    const std::string once = to_toml(root);
    const toml::table again = netrec::config::parse_toml(once, "again.toml");
    EXPECT_EQ(again["note"].value_or(std::string("<missing>")), value) << once;
    EXPECT_EQ(to_toml(again), once);
  }
}

TEST(ScenarioLayerNoFile, EmptyPathIsDefaultsPlusSets) {
  const Effective e = load("", {"hil.controller_rate_hz=200"});
  EXPECT_EQ(controller_rate_hz(e), 200.0);
  EXPECT_EQ(controller_rate_hz(load("")), kDefaultControllerRateHz);
  EXPECT_THROW(controller_rate_hz(load("", {"hil.controller_rate_hz=0"})), ConfigError);
}

TEST(ScenarioLayerRepo, ShippedScenariosWithBaseGiveTheBaseController) {
  // The safety bug of issue 13: a scenario with a base must fly the base's gains and runway.
  const std::string dir = std::string(NETREC_SOURCE_DIR) + "/hil/scenarios/";
  const auto nominal = load(dir + "paper-nominal.toml").read(control::parse_controller_config);
  for (const char* f : {"fault-gnss-float.toml", "fault-lcm-loss.toml", "fault-tension-silent.toml"}) {
    const auto c = load(dir + f).read(control::parse_controller_config);
    EXPECT_EQ(c.runway.origin_ned_m, nominal.runway.origin_ned_m) << f;
    EXPECT_EQ(c.cross_track.kp_per_s, nominal.cross_track.kp_per_s) << f;
    EXPECT_EQ(c.formation.velocity_gain_n_per_mps, nominal.formation.velocity_gain_n_per_mps) << f;
    EXPECT_EQ(c.profile.duration_s, nominal.profile.duration_s) << f;
  }
  // ... and the base really differs from the built-in defaults (else the check above is empty).
  const control::ControllerConfig defaults;
  EXPECT_NE(nominal.runway.origin_ned_m, defaults.runway.origin_ned_m);
}

}  // namespace
}  // namespace netrec::scenario
