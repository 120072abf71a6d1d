// scripts/peak-distribution (the peak tension of a campaign as distributions per family, issue 12)
// on a synthetic campaign output folder: its medians and quartiles against numpy.percentile of
// the same values (an independent implementation), the median ratio between families, which runs
// it counts (caught only, per wire), and bad input (exit 2 naming the file).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <tuple>
#include <vector>

#include "netrec/testsupport/shell.h"

namespace fs = std::filesystem;
using netrec::testsupport::run_shell;

namespace {

const std::string kScript = std::string(NETREC_SOURCE_DIR) + "/scripts/peak-distribution";

std::string python() {
  const char* p = std::getenv("NETREC_PYTHON");
  return p != nullptr ? p : std::string(NETREC_SOURCE_DIR) + "/.venv/bin/python3";
}

class PeakDistribution : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("peakdist-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "runs");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A run with peaks [mr1, mr2]; caught or not.
  void add_run(const std::string& family, int i, double mr1, double mr2, bool caught = true) {
    const std::string id = family + "-" + std::to_string(i);
    runs_.push_back({{"id", id}, {"family", family}, {"status", "pass"}});
    fs::create_directories(dir_ / "runs" / id);
    nlohmann::json s = {{"caught", caught}, {"peak_tension_n", {mr1, mr2}}, {"arrest_peak_tension_n", {mr1 / 2, mr2 / 2}}};
    std::ofstream(dir_ / "runs" / id / "summary.json") << s.dump();
    values_[family].push_back(mr1);
    if (caught) counted_[family].push_back(mr1), counted_[family].push_back(mr2);
  }
  void write_results() { std::ofstream(dir_ / "results.json") << nlohmann::json{{"runs", runs_}}.dump(); }

  // numpy.percentile of the values, the reference.
  double numpy_percentile(const std::vector<double>& v, double q) {
    std::ostringstream cmd;
    cmd.precision(17);
    cmd << python() << " -c 'import numpy; print(repr(float(numpy.percentile([";
    for (std::size_t i = 0; i < v.size(); ++i) cmd << (i ? "," : "") << v[i];
    cmd << "], " << q << "))))'";
    const auto r = run_shell(cmd.str());
    EXPECT_EQ(r.code, 0) << cmd.str();
    return std::stod(r.out);
  }

  fs::path dir_;
  nlohmann::json runs_ = nlohmann::json::array();
  std::map<std::string, std::vector<double>> values_, counted_;
};

TEST_F(PeakDistribution, QuantilesMatchNumpyAndOnlyCaughtRunsCount) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> peak(5.5, 0.3);
  for (int i = 0; i < 40; ++i) add_run("coarse", i, peak(rng), peak(rng));
  for (int i = 0; i < 30; ++i) add_run("fine", i, 1.1 * peak(rng), 1.1 * peak(rng));
  add_run("fine", 99, 5000.0, 5000.0, /*caught=*/false);  // a miss: not a peak of a catch
  write_results();
  const auto r = run_shell(kScript + " " + dir_.string() + " --json --bootstrap 400 --plot " + (dir_ / "ecdf.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reference"], "coarse");
  ASSERT_EQ(j["families"].size(), 2u);
  for (const auto& f : j["families"]) {
    const auto& v = counted_[f["family"].get<std::string>()];
    ASSERT_EQ(f["values"].get<std::size_t>(), v.size()) << f.dump();
    EXPECT_NEAR(f["median_n"].get<double>(), numpy_percentile(v, 50), 1e-9);
    EXPECT_NEAR(f["q25_n"].get<double>(), numpy_percentile(v, 25), 1e-9);
    EXPECT_NEAR(f["q75_n"].get<double>(), numpy_percentile(v, 75), 1e-9);
    EXPECT_NEAR(f["p90_n"].get<double>(), numpy_percentile(v, 90), 1e-9);
    const auto ci = f["median_ci95_n"];
    EXPECT_LE(ci[0].get<double>(), f["median_n"].get<double>());
    EXPECT_GE(ci[1].get<double>(), f["median_n"].get<double>());
  }
  const auto& fine = j["families"][1];
  const double ratio = fine["median_ratio_to_reference"].get<double>();
  EXPECT_NEAR(ratio, numpy_percentile(counted_["fine"], 50) / numpy_percentile(counted_["coarse"], 50), 1e-12);
  // The ratio's interval comes from independent resamples of the two families: it contains the
  // ratio and is at least as wide as the reference median's own relative interval (pairing the
  // families' sorted resamples instead gives a far narrower, wrong one).
  const auto rci = fine["median_ratio_ci95"];
  EXPECT_LT(rci[0].get<double>(), ratio);
  EXPECT_GT(rci[1].get<double>(), ratio);
  const auto& coarse = j["families"][0];
  const double ref_rel_width = (coarse["median_ci95_n"][1].get<double>() - coarse["median_ci95_n"][0].get<double>()) / coarse["median_n"].get<double>();
  EXPECT_GT(rci[1].get<double>() - rci[0].get<double>(), ref_rel_width);
  EXPECT_EQ(fine["runs"].get<int>(), 30);  // the miss is not counted
  EXPECT_GT(fs::file_size(dir_ / "ecdf.png"), 1000u);
}

TEST_F(PeakDistribution, BadInputExitsTwoNamingTheFile) {
  add_run("a", 0, 100, 120);
  write_results();
  const fs::path summary = dir_ / "runs" / "a-0" / "summary.json";
  // (summary text or "" to keep it, arguments, what the error must say)
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {R"({"caught": true, "peak_tension_n": [1,)", dir_.string(), "a-0/summary.json"},
      {R"({"caught": true, "peak_tension_n": "high"})", dir_.string(), "'peak_tension_n' is not an array of numbers"},
      {"", (dir_ / "nothing-here").string(), "nothing-here/results.json"},
      {R"({"caught": true, "peak_tension_n": [100, 120]})", dir_.string() + " --reference nope", "no such family"},
  };
  for (const auto& [text, args, says] : cases) {
    if (!text.empty()) std::ofstream(summary) << text;
    const auto r = run_shell(kScript + " " + args + " 2>&1");
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.out.find(says), std::string::npos) << r.out;
  }
}

}  // namespace
