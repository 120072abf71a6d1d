// Every binary against the CLI contract (docs/DEVELOPING.md): a missing input file, a bad flag
// and a bad value each exit 2 with a message that names the file, the flag or the field (CLI11's
// own codes, 105/106/109, used to leak out). --help exits 0. The binaries that read a scenario
// print the same effective configuration with --print-config, base chain included.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string bin(const std::string& name) {
  const char* b = std::getenv("NETREC_BIN");
  return (b ? std::string(b) : std::string(NETREC_BINARY_DIR) + "/bin") + "/" + name;
}
std::string src(const std::string& rel) { return std::string(NETREC_SOURCE_DIR) + "/" + rel; }

struct Result {
  int code = -1;
  std::string out;  // stdout + stderr
};

// Runs a command line (arguments single-quoted), capturing both streams.
Result run(const std::string& binary, const std::vector<std::string>& args, bool with_stderr = true) {
  std::string cmd = "'" + bin(binary) + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += with_stderr ? " 2>&1" : " 2>/dev/null";
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

struct Case {
  const char* name;  // the binary
  std::vector<std::string> missing_file;
  std::vector<std::string> bad_flag;
  std::vector<std::string> bad_value;
  const char* value_names;  // what the bad-value message must contain
};

const std::string kMissing = "/nonexistent/netrec/input.toml";
// In the build folder: the cases are built at static initialisation, before the test main points
// TMPDIR at this binary's scratch folder, so a temp path here landed in /tmp and stayed there.
const std::string kOut = std::string(NETREC_BINARY_DIR) + "/cli_contract_out";

std::vector<Case> cases() {
  const std::string s = src("hil/scenarios/paper-nominal.toml");
  return {
      {"netrec-hil", {"run", kMissing, "--out", kOut}, {"run", s, "--out", kOut, "--bogus"}, {"run", s, "--out", kOut, "--seed", "abc"}, "--seed"},
      {"netrec-sim", {kMissing}, {s, "--bogus"}, {s, "--seed", "abc"}, "--seed"},
      {"netrec-controller", {"--config", kMissing}, {"--bogus"}, {"--config", s, "--clock", "moon"}, "--clock"},
      {"netrec-replay", {kMissing}, {kMissing, "--bogus"}, {kMissing, "--tolerance", "abc"}, "--tolerance"},
      {"netrec-plan", {"--scenario", kMissing}, {"--bogus"}, {"--duration", "abc"}, "--duration"},
      {"netrec-campaign", {"run", kMissing, "--out", kOut}, {"run", src("hil/campaigns/smoke.toml"), "--out", kOut, "--bogus"}, {"run", src("hil/campaigns/smoke.toml"), "--out", kOut, "--jobs", "0"}, "--jobs"},
      {"netrec-bench", {"report", "candump:" + kMissing, "--out", kOut}, {"monitor", "sim:", "--bogus"}, {"monitor", "sim:", "--node", "99"}, "--node"},
      {"netrec-log", {"stats", kMissing}, {"stats", s, "--bogus"}, {"decode", s, "--format", "nope"}, "nope"},
      {"netrec-sensor-node", {"--stimulus", kMissing, "--can", "inproc://x"}, {"--stimulus", s, "--can", "inproc://x", "--bogus"}, {"--stimulus", s, "--can", "inproc://x", "--node-id", "99"}, "--node-id"},
      {"netrec-gnss", {"fix", kMissing, "--origin", "47,8,400"}, {"fix", s, "--origin", "47,8,400", "--bogus"}, {"fix", s, "--origin", "north"}, "--origin"},
  };
}

// A bad flag is given with otherwise complete arguments: CLI11 reports a missing required
// argument before an unexpected one, and the message must name the flag.
class CliContract : public ::testing::TestWithParam<Case> {};

TEST_P(CliContract, HelpExitsZero) {
  const Result r = run(GetParam().name, {"--help"});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
}

TEST_P(CliContract, MissingFileExitsTwoNamingIt) {
  const Result r = run(GetParam().name, GetParam().missing_file);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/netrec/input.toml"), std::string::npos) << r.out;
}

TEST_P(CliContract, BadFlagExitsTwoNamingIt) {
  const Result r = run(GetParam().name, GetParam().bad_flag);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--bogus"), std::string::npos) << r.out;
}

TEST_P(CliContract, BadValueExitsTwoNamingIt) {
  const Result r = run(GetParam().name, GetParam().bad_value);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(GetParam().value_names), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(EveryBinary, CliContract, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.name;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(PrintConfig, EveryScenarioReaderPrintsTheSameEffectiveConfig) {
  const std::string s = src("hil/scenarios/fault-gnss-float.toml");
  const std::string set = "faults.lcm_loss=0.25";
  const Result hil = run("netrec-hil", {"run", s, "--set", set, "--print-config"}, false);
  ASSERT_EQ(hil.code, 0) << hil.out;
  // The base's controller table is in it (the safety bug: controller, replay and plan used to
  // read only the top file and fly default gains with the runway at z = 0).
  EXPECT_NE(hil.out.find("origin_ned_m = [ 0.0, 0.0, -17.39"), std::string::npos) << hil.out;
  EXPECT_NE(hil.out.find("gnss_float_after_s = 10.0"), std::string::npos) << hil.out;
  EXPECT_NE(hil.out.find("lcm_loss = 0.25"), std::string::npos) << hil.out;
  EXPECT_EQ(hil.out.find("base ="), std::string::npos) << hil.out;
  const std::vector<std::pair<std::string, std::vector<std::string>>> others = {
      {"netrec-sim", {s, "--set", set, "--print-config"}},
      {"netrec-controller", {"--config", s, "--set", set, "--print-config"}},
      {"netrec-replay", {"unused.lcmlog", "--config", s, "--set", set, "--print-config"}},
      {"netrec-plan", {"--scenario", s, "--set", set, "--print-config"}},
  };
  for (const auto& [b, args] : others) {
    const Result r = run(b, args, false);
    EXPECT_EQ(r.code, 0) << b;
    EXPECT_EQ(r.out, hil.out) << b;
  }
}

// Source and link URLs share the one grammar (netrec/url/url.h); a MAVLink link URL's bad option
// is a usage error naming it, like every other URL's.
TEST(Urls, BadMavlinkLinkOptionExitsTwoNamingIt) {
  const std::string s = src("hil/scenarios/paper-nominal.toml");
  for (const auto& [url, names] : std::vector<std::pair<std::string, std::string>>{
           {"mavlink:udpin://127.0.0.1:14599?sysid", "option 'sysid' is not key=value"},
           {"mavlink:udpin://127.0.0.1:14599?sysid=1&sysid=2", "option 'sysid' given twice"},
           {"mavlink:udpin://127.0.0.1:14599?sysidd=1", "sysidd"},
           {"mavlink:udpin://127.0.0.1:14599?baud=9600", "baud"}}) {
    const Result r = run("netrec-controller", {"--config", s, "--source", url, "--no-publish", "--duration", "0.1", "-q"});
    EXPECT_EQ(r.code, 2) << url << ": " << r.out;
    EXPECT_NE(r.out.find(names), std::string::npos) << url << ": " << r.out;
  }
}

// netrec-campaign prints the base every run starts from: base_scenario's chain, the campaign's
// [base] table, then --set — the same TOML netrec-hil prints for that scenario with those keys.
TEST(PrintConfig, CampaignPrintsTheBaseOfItsRuns) {
  const std::string set = "faults.lcm_loss=0.25";
  const Result c = run("netrec-campaign", {"expand", src("hil/campaigns/smoke.toml"), "--set", set, "--print-config"}, false);
  ASSERT_EQ(c.code, 0) << c.out;
  // smoke.toml's [base.scenario] settle_max_s = 2 and [base.wind] steady_ned_mps = [0, 0, 0] over paper-nominal.toml.
  const Result h = run("netrec-hil", {"run", src("hil/scenarios/paper-nominal.toml"), "--set", "scenario.settle_max_s=2.0",
                                      "--set", "wind.steady_ned_mps=[0.0, 0.0, 0.0]", "--set", set, "--print-config"}, false);
  ASSERT_EQ(h.code, 0) << h.out;
  EXPECT_EQ(c.out, h.out);
  EXPECT_NE(c.out.find("lcm_loss = 0.25"), std::string::npos) << c.out;
  const Result bad = run("netrec-campaign", {"expand", src("hil/campaigns/smoke.toml"), "--set", "faults.lcm_loss", "--print-config"});
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("faults.lcm_loss"), std::string::npos) << bad.out;
}

#ifdef NETREC_HAVE_SIM_BENCH
// netrec-sim-bench flies the simulator alone: --set takes the simulator's keys through the same
// layer and reader as a scenario file, and rejects a key the bench would ignore or a bad value.
TEST(PrintConfig, SimBenchTakesSimulatorKeysOnly) {
  const Result p = run("netrec-sim-bench", {"--set", "hooks.snag_spacing_m=0.5", "--print-config"}, false);
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("snag_spacing_m = 0.5"), std::string::npos) << p.out;
  const Result other = run("netrec-sim-bench", {"--set", "controller.rate_hz=50", "--print-config"});
  EXPECT_EQ(other.code, 2) << other.out;
  EXPECT_NE(other.out.find("controller"), std::string::npos) << other.out;
  const Result bad = run("netrec-sim-bench", {"--set", "hooks.snag_spacing_m=-1", "--duration", "1"});
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("hooks.snag_spacing_m"), std::string::npos) << bad.out;
}
#endif  // NETREC_HAVE_SIM_BENCH

// netrec-bench: a sim: source's stimulus script through the same layer (base chain, --set).
TEST(PrintConfig, BenchPrintsTheEffectiveStimulusScript) {
  const fs::path dir = fs::temp_directory_path() / ("netrec_cli_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path top = dir / "top.toml";
  {
    std::FILE* f = std::fopen(top.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "[scenario]\nbase = \"%s\"\n[sensor]\nnoise_n = 0.125\n", src("tests/bench_tool/data/calibration.toml").c_str());
    std::fclose(f);
  }
  const Result p = run("netrec-bench", {"monitor", "sim:" + top.string(), "--set", "load.ringing_hz=7.5", "--print-config"}, false);
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("noise_n = 0.125"), std::string::npos) << p.out;   // the top file
  EXPECT_NE(p.out.find("ringing_hz = 7.5"), std::string::npos) << p.out;  // --set
  EXPECT_NE(p.out.find("[[step]]"), std::string::npos) << p.out;          // the base's steps
  EXPECT_EQ(p.out.find("base ="), std::string::npos) << p.out;
  // The --set reaches the script reader: a bad value is named, exit 2.
  const Result bad = run("netrec-bench", {"monitor", "sim:" + top.string(), "--set", "sensor.noise_n=\"loud\"", "--duration", "1"});
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("sensor.noise_n: expected a number"), std::string::npos) << bad.out;
  const Result live = run("netrec-bench", {"monitor", "candump:/nonexistent.log", "--print-config"});
  EXPECT_EQ(live.code, 2) << live.out;
  fs::remove_all(dir);
}

TEST(PrintConfig, BadSetIsAUsageError) {
  const Result r = run("netrec-controller", {"--config", src("hil/scenarios/paper-nominal.toml"), "--set", "controller.profile.duration_s=\"x\""});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("controller.profile.duration_s: expected a number"), std::string::npos) << r.out;
}

}  // namespace
