// Campaign logic through the public headers of hil/campaign: spec parsing and its errors,
// deterministic expansion, sharding, scenario writing, criteria, results round trip, merge,
// baseline comparison and JUnit (checked with Python's xml parser as an independent reader).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

#include <toml++/toml.h>

#include "netrec/campaign/campaign_spec.h"
#include "netrec/campaign/criteria.h"
#include "netrec/campaign/expand.h"
#include "netrec/campaign/history.h"
#include "netrec/campaign/job_files.h"
#include "netrec/campaign/junit.h"
#include "netrec/campaign/report_html.h"
#include "netrec/campaign/results.h"
#include "netrec/campaign/scenario_writer.h"

namespace fs = std::filesystem;
using namespace netrec::campaign;

namespace {

const std::string kData = std::string(NETREC_SOURCE_DIR) + "/tests/campaign/data";

CampaignSpec test_spec() { return load_campaign(kData + "/campaign.toml"); }

std::string spec_error(const std::string& toml) {
  try {
    parse_campaign(toml, "x/c.toml");
  } catch (const SpecError& e) {
    return e.what();
  }
  return "";
}

const std::string kMin = "[campaign]\nname='c'\nbase_scenario='b.toml'\n[[family]]\nname='f'\n";

}  // namespace

TEST(CampaignSpec, ParsesFamiliesCriteriaAndResolvesBase) {
  const CampaignSpec s = test_spec();
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.base_scenario, kData + "/base.toml");
  ASSERT_EQ(s.families.size(), 3u);
  EXPECT_EQ(s.families[0].grid.size(), 2u);
  EXPECT_EQ(s.families[1].samples, 4);
  EXPECT_EQ(s.families[1].random.size(), 4u);
  // Defaults are inherited, family criteria override them.
  EXPECT_EQ(s.families[0].criteria.caught, true);
  EXPECT_DOUBLE_EQ(*s.families[0].criteria.max_peak_tension_n, 150.0);
  EXPECT_EQ(s.families[2].criteria.caught, false);
  EXPECT_TRUE(s.families[2].criteria.expect_abort);
  EXPECT_DOUBLE_EQ(*s.families[2].criteria.max_peak_tension_n, 150.0);
  EXPECT_EQ(s.report.envelope_x, "wind.speed_mps");
}

TEST(CampaignSpec, ErrorsNameFileLineAndKey) {
  EXPECT_NE(spec_error(kMin + "bogus = 1\n").find("x/c.toml:6: family.bogus: unknown key"), std::string::npos)
      << spec_error(kMin + "bogus = 1\n");
  EXPECT_NE(spec_error(kMin + "[family.random]\n'a.b' = { uniform = [2, 1] }\n").find("needs a <= b"), std::string::npos);
  EXPECT_NE(spec_error(kMin + "[family.random]\n'a.b' = { gamma = 1 }\n").find("family.f.random.a.b.gamma"), std::string::npos);
  EXPECT_NE(spec_error(kMin + "[family.grid]\n'a' = []\n").find("non-empty array"), std::string::npos);
  EXPECT_NE(spec_error(kMin + "[family.set]\n'a' = 1\n[family.grid]\n'a' = [1]\n").find("given twice"), std::string::npos);
  EXPECT_NE(spec_error("[campaign]\nname='c'\n").find("base_scenario"), std::string::npos);
  EXPECT_NE(spec_error("[campaign\n").find("x/c.toml:1:"), std::string::npos);
  EXPECT_NE(spec_error(kMin + "[[family]]\nname='f'\n").find("duplicate family"), std::string::npos);
  EXPECT_NE(spec_error(kMin + "[family.criteria]\ncaught = 3\n").find("caught"), std::string::npos);
  EXPECT_EQ(spec_error(kMin), "");
}

TEST(Expand, GridTimesSamplesInDocumentedOrderAndDeterministic) {
  const CampaignSpec s = test_spec();
  const auto a = expand(s), b = expand(s);
  ASSERT_EQ(a.size(), 9u + 4u + 1u);
  // Grid keys in alphabetical order (TOML tables have no order), the first varies slowest.
  EXPECT_EQ(std::get<double>(*find_override(a[0], "aircraft.start_ned_m[1]")), -2.0);
  EXPECT_EQ(std::get<double>(*find_override(a[0], "wind.speed_mps")), 0.0);
  EXPECT_EQ(std::get<double>(*find_override(a[1], "wind.speed_mps")), 4.0);
  EXPECT_EQ(std::get<double>(*find_override(a[1], "aircraft.start_ned_m[1]")), -2.0);
  EXPECT_EQ(std::get<double>(*find_override(a[3], "aircraft.start_ned_m[1]")), 0.0);
  EXPECT_EQ(a[0].id, "grid-0000");
  EXPECT_EQ(a[9].id, "random-0000");
  std::set<std::string> ids;
  std::set<std::uint32_t> seeds;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(params_to_json(a[i].overrides), params_to_json(b[i].overrides));
    ids.insert(a[i].id);
    seeds.insert(a[i].seed);
  }
  EXPECT_EQ(ids.size(), a.size());
  EXPECT_EQ(seeds.size(), a.size());
  // Random draws respect their distributions, and differ between samples.
  std::set<double> dirs;
  for (std::size_t i = 9; i < 13; ++i) {
    const double d = std::get<double>(*find_override(a[i], "wind.direction_deg"));
    EXPECT_GE(d, 0.0);
    EXPECT_LT(d, 360.0);
    dirs.insert(d);
    const double v = std::get<double>(*find_override(a[i], "aircraft.speed_mps"));
    EXPECT_GE(v, 13.0);
    EXPECT_LE(v, 17.0);
    const auto n = std::get<std::int64_t>(*find_override(a[i], "net.nodes"));
    EXPECT_GE(n, 9);
    EXPECT_LE(n, 15);
    const double loss = std::get<double>(*find_override(a[i], "faults.lcm_loss"));
    EXPECT_TRUE(loss == 0.0 || loss == 0.05);
    EXPECT_EQ(std::get<double>(*find_override(a[i], "net.stiffness_scale")), 0.8);
  }
  EXPECT_EQ(dirs.size(), 4u);
}

TEST(Expand, ChangingOneFamilyLeavesOthersUnchanged) {
  CampaignSpec s = test_spec();
  const auto before = expand(s);
  s.families[0].grid[0].second.push_back(12.0);  // grid grows by 3
  const auto after = expand(s);
  ASSERT_EQ(after.size(), before.size() + 3);
  for (std::size_t i = 9; i < before.size(); ++i) {
    EXPECT_EQ(before[i].seed, after[i + 3].seed);
    EXPECT_EQ(params_to_json(before[i].overrides), params_to_json(after[i + 3].overrides));
  }
  // A different campaign seed changes the draws.
  CampaignSpec t = test_spec();
  t.seed = 43;
  EXPECT_NE(expand(t)[9].seed, before[9].seed);
}

TEST(Shard, PartitionsTheCampaign) {
  const auto all = expand(test_spec());
  for (int n : {1, 2, 3, 5, 20}) {
    std::multiset<std::string> ids;
    std::size_t largest = 0, smallest = all.size();
    for (int i = 1; i <= n; ++i) {
      const auto part = shard(all, i, n);
      largest = std::max(largest, part.size());
      smallest = std::min(smallest, part.size());
      for (const auto& r : part) ids.insert(r.id);
    }
    EXPECT_EQ(ids.size(), all.size()) << n;
    for (const auto& r : all) EXPECT_EQ(ids.count(r.id), 1u) << r.id;
    EXPECT_LE(largest - smallest, 1u);
  }
  EXPECT_EQ(parse_shard("2/4"), std::make_pair(2, 4));
  for (const char* bad : {"0/4", "5/4", "2", "a/b", "2/4x", "1/0"}) EXPECT_THROW(parse_shard(bad), SpecError) << bad;
}

TEST(ScenarioWriter, OverridesKeysKeepsTypesAndReportsCreated) {
  const std::string base = "[wind]\nspeed_mps = 0.0\nn = 3\n[aircraft]\nstart_ned_m = [-260.0, 0.0, -17.4]\nname = \"x\"\n";
  const auto w = write_scenario(base, "b.toml",
                                {{"wind.speed_mps", std::int64_t{4}}, {"wind.n", 5.0}, {"aircraft.start_ned_m[1]", 1.5},
                                 {"turbulence.enabled", true}},
                                "hello\nworld");
  EXPECT_EQ(w.text.rfind("# hello\n# world\n", 0), 0u) << w.text;
  EXPECT_NE(w.text.find("speed_mps = 4.0"), std::string::npos) << w.text;  // float key stays float
  EXPECT_NE(w.text.find("n = 5\n"), std::string::npos) << w.text;
  const toml::table back = toml::parse(w.text);
  EXPECT_EQ(back["aircraft"]["start_ned_m"][0].value<double>(), -260.0);
  EXPECT_EQ(back["aircraft"]["start_ned_m"][1].value<double>(), 1.5);
  EXPECT_EQ(back["aircraft"]["start_ned_m"][2].value<double>(), -17.4);
  EXPECT_EQ(back["aircraft"]["name"].value<std::string>(), "x");
  EXPECT_NE(w.text.find("[turbulence]"), std::string::npos);
  EXPECT_EQ(w.created_keys, std::vector<std::string>{"turbulence.enabled"});
  EXPECT_THROW(write_scenario(base, "b.toml", {{"wind.n", 2.5}}, ""), SpecError);
  EXPECT_THROW(write_scenario(base, "b.toml", {{"aircraft.name", 2.0}}, ""), SpecError);
  EXPECT_THROW(write_scenario(base, "b.toml", {{"wind.speed_mps.x", 2.0}}, ""), SpecError);
  EXPECT_THROW(write_scenario(base, "b.toml", {{"aircraft.start_ned_m[3]", 2.0}}, ""), SpecError);
  EXPECT_THROW(write_scenario(base, "b.toml", {{"aircraft.start_ned_m", 2.0}}, ""), SpecError);
  EXPECT_THROW(write_scenario("[x", "b.toml", {}, ""), SpecError);
}

TEST(ScenarioWriter, BasePatchMergesTablesBeforeOverrides) {
  const CampaignSpec spec = parse_campaign(kMin + "[base.wind]\nsteady_ned_mps = [0.0, 0.0, 0.0]\n[base.aircraft]\nspeed_mps = 14.0\n", "c.toml");
  const std::string base = "[aircraft]\nspeed_mps = 15.0\nmass_kg = 3.0\n";
  const auto w = write_scenario(base, "b.toml", {{"wind.steady_ned_mps[1]", 3.0}}, "", spec.base_patch);
  const toml::table t = toml::parse(w.text);
  EXPECT_EQ(t["wind"]["steady_ned_mps"][1].value<double>(), 3.0);
  EXPECT_EQ(t["wind"]["steady_ned_mps"][0].value<double>(), 0.0);
  EXPECT_EQ(t["aircraft"]["speed_mps"].value<double>(), 14.0);
  EXPECT_EQ(t["aircraft"]["mass_kg"].value<double>(), 3.0);  // kept from the base
  // Without the patch the array does not exist: the override is an error naming the key.
  try {
    write_scenario(base, "b.toml", {{"wind.steady_ned_mps[1]", 3.0}}, "");
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.steady_ned_mps[1]"), std::string::npos) << e.what();
  }
}

TEST(Criteria, JudgesEachCriterion) {
  Criteria c;
  c.caught = true;
  c.max_impact_relative_speed_mps = 9.0;
  c.max_peak_tension_n = 150.0;
  c.min_vehicle_separation_m = 2.0;
  nlohmann::json s = {{"caught", true}, {"impact_relative_speed_mps", 8.0}, {"peak_tension_n", {80.0, 120.0}},
                      {"min_vehicle_separation_m", 4.5}, {"state_at_impact", "START"},
                      {"supervisor_states", {{0.0, "STANDBY", ""}, {5.0, "START", ""}, {9.0, "CATCH", "impact"}, {12.0, "END", ""}}}};
  EXPECT_TRUE(judge(extract_metrics(s), c).pass);
  EXPECT_DOUBLE_EQ(*extract_metrics(s).peak_tension_n, 120.0);
  auto fails = [&](nlohmann::json mod) {
    nlohmann::json x = s;
    x.merge_patch(mod);
    return judge(extract_metrics(x), c).failures;
  };
  EXPECT_EQ(fails({{"caught", false}}).size(), 1u);
  EXPECT_NE(fails({{"impact_relative_speed_mps", 9.5}})[0].find("9.5 > max 9"), std::string::npos);
  EXPECT_EQ(fails({{"peak_tension_n", {{"mr1", 151.0}, {"mr2", 3.0}}}}).size(), 1u);
  EXPECT_EQ(fails({{"min_vehicle_separation_m", 1.0}}).size(), 1u);
  EXPECT_NE(fails({{"min_vehicle_separation_m", nullptr}})[0].find("missing"), std::string::npos);
  {
    // The arrest's peak: judged for a catch (max over the wires), missing is a failure, and a run
    // without a catch has no arrest to judge.
    Criteria ca = c;
    ca.max_arrest_peak_tension_n = 100.0;
    nlohmann::json x = s;
    x["arrest_peak_tension_n"] = {60.0, 95.0};
    EXPECT_TRUE(judge(extract_metrics(x), ca).pass);
    x["arrest_peak_tension_n"] = {101.5, 95.0};
    const auto f = judge(extract_metrics(x), ca).failures;
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0], "arrest_peak_tension_n: 101.5 N > max 100 N");
    x.erase("arrest_peak_tension_n");
    EXPECT_NE(judge(extract_metrics(x), ca).failures.at(0).find("arrest_peak_tension_n: missing"), std::string::npos);
    x["caught"] = false;
    for (const auto& why : judge(extract_metrics(x), ca).failures) EXPECT_EQ(why.find("arrest"), std::string::npos) << why;
  }
  nlohmann::json aborted = s;
  aborted["supervisor_states"] = {{0.0, "STANDBY", ""}, {3.0, "ABORT", "tension stale (wire 1)"}};
  aborted["caught"] = false;
  // An expected ABORT is not judged on the miss distance (inherited limits do not apply).
  Criteria cm = c;
  cm.max_miss_distance_m = 1.0;
  aborted["miss_distance_m"] = 5.0;
  EXPECT_EQ(fails({{"miss_distance_m", 1.5}}).size(), 0u);  // c has no miss limit
  {
    nlohmann::json x = s;
    x["miss_distance_m"] = 1.5;
    EXPECT_EQ(judge(extract_metrics(x), cm).failures.size(), 1u);
  }
  const auto v = judge(extract_metrics(aborted), c);
  EXPECT_FALSE(v.pass);
  EXPECT_EQ(v.failures.size(), 2u);  // not caught + unexpected ABORT
  Criteria ca;
  ca.caught = false;
  ca.expect_abort = true;
  ca.abort_reason_contains = "tension";
  ca.max_miss_distance_m = 1.0;
  EXPECT_TRUE(judge(extract_metrics(aborted), ca).pass);
  ca.abort_reason_contains = "gnss";
  EXPECT_FALSE(judge(extract_metrics(aborted), ca).pass);
  EXPECT_FALSE(judge(extract_metrics(s), ca).pass);  // no ABORT although expected
  EXPECT_FALSE(judge(extract_metrics(nlohmann::json::array()), c).pass);
  // Severity orders failures above passes and by margin within.
  const RunMetrics m = extract_metrics(s);
  EXPECT_LT(severity(m, c, true), 1.0);
  EXPECT_GT(severity(m, c, false), 1.0);
}

namespace {
CampaignResults sample_results(const std::vector<std::pair<std::string, std::string>>& id_status) {
  CampaignResults r;
  r.name = "t";
  int i = 0;
  for (const auto& [id, st] : id_status) {
    RunResult x;
    x.id = id;
    x.family = id.substr(0, id.find('-'));
    x.index = i++;
    x.seed = static_cast<std::uint32_t>(100 + i);
    x.status = st;
    x.run_dir = "runs/" + id;
    x.params = {{"wind.speed_mps", 2.0 * i}};
    x.metrics = {{"peak_tension_n", 100.0}, {"impact_relative_speed_mps", 8.0}};
    if (st != "pass") x.failures = {"caught: expected true, got false <&>"};
    r.runs.push_back(x);
  }
  return r;
}
}  // namespace

TEST(Results, JsonRoundTripAndErrors) {
  const CampaignResults r = sample_results({{"a-0000", "pass"}, {"a-0001", "fail"}, {"b-0000", "error"}});
  const CampaignResults back = results_from_json(to_json(r), "r.json");
  ASSERT_EQ(back.runs.size(), 3u);
  EXPECT_EQ(to_json(back), to_json(r));
  EXPECT_NEAR(r.pass_rate(), 1.0 / 3.0, 1e-12);
  nlohmann::json bad = to_json(r);
  bad["runs"][1]["status"] = "maybe";
  try {
    results_from_json(bad, "r.json");
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("r.json: runs[1].status"), std::string::npos) << e.what();
  }
  EXPECT_THROW(results_from_json(nlohmann::json::object(), "r.json"), SpecError);
  // Found by fuzz_campaign_results: params as an array crashed report.html's envelope axes.
  for (const char* field : {"params", "metrics", "time_breakdown_s"}) {
    nlohmann::json not_object = to_json(r);
    not_object["runs"][2][field] = nlohmann::json::array({1, 2});
    try {
      results_from_json(not_object, "r.json");
      FAIL() << field;
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("r.json: runs[2].") + field + ": expected an object, got array"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Results, MergeShardsRebasesRunDirsAndRejectsForeignInputs) {
  CampaignResults all = sample_results({{"a-0000", "pass"}, {"a-0001", "fail"}, {"b-0000", "pass"}, {"b-0001", "pass"}});
  CampaignResults s1 = all, s2 = all;
  s1.runs = {all.runs[0], all.runs[2]};
  s2.runs = {all.runs[1], all.runs[3]};
  const CampaignResults m = merge_results({{"/o/shard1/results.json", s1}, {"/o/shard2/results.json", s2}}, "/o/merged");
  ASSERT_EQ(m.runs.size(), 4u);
  EXPECT_EQ(m.runs[0].id, "a-0000");
  EXPECT_EQ(m.runs[1].id, "a-0001");
  EXPECT_EQ(m.runs[2].id, "b-0000");
  EXPECT_EQ(m.runs[0].run_dir, "../shard1/runs/a-0000");
  EXPECT_EQ(m.runs[1].run_dir, "../shard2/runs/a-0001");
  EXPECT_EQ(m.count("fail"), 1);
  CampaignResults other = s2;
  other.runs[0].seed = 1;
  EXPECT_THROW(merge_results({{"/o/1/results.json", s1}, {"/o/2/results.json", other}, {"/o/3/results.json", s2}}, "/o/m"), SpecError);
  CampaignResults renamed = s2;
  renamed.name = "other";
  EXPECT_THROW(merge_results({{"/o/1/results.json", s1}, {"/o/2/results.json", renamed}}, "/o/m"), SpecError);
}

TEST(Results, BaselineShowsRegressionsFixesAndWorseMetrics) {
  CampaignResults before = sample_results({{"a-0000", "pass"}, {"a-0001", "fail"}, {"a-0002", "pass"}, {"a-0003", "pass"}});
  CampaignResults now = sample_results({{"a-0000", "fail"}, {"a-0001", "pass"}, {"a-0002", "pass"}, {"a-0004", "pass"}});
  now.runs[2].metrics["peak_tension_n"] = 130.0;            // +30 %: worse
  now.runs[1].metrics["impact_relative_speed_mps"] = 8.1;  // +1 %, below the floor: not listed
  const BaselineDiff d = compare(before, now);
  EXPECT_EQ(d.regressed, std::vector<std::string>{"a-0000"});
  EXPECT_EQ(d.fixed, std::vector<std::string>{"a-0001"});
  EXPECT_EQ(d.added, std::vector<std::string>{"a-0004"});
  EXPECT_EQ(d.removed, std::vector<std::string>{"a-0003"});
  ASSERT_EQ(d.worse.size(), 1u);
  EXPECT_EQ(d.worse[0].id, "a-0002");
  EXPECT_EQ(d.worse[0].metric, "peak_tension_n");
  const std::string html = report_html(now, d, "old/results.json");
  EXPECT_NE(html.find("Regressed: passed before, not now (1)"), std::string::npos);
  EXPECT_NE(html.find("a-0000"), std::string::npos);
}

TEST(JUnit, OneTestCasePerScenarioParsedByPython) {
  const CampaignResults r = sample_results({{"a-0000", "pass"}, {"a-0001", "fail"}, {"b-0000", "error"}});
  const std::string xml = junit_xml(r);
  const char* py = std::getenv("NETREC_PYTHON");
  if (!py || !fs::exists(py)) GTEST_SKIP() << "NETREC_PYTHON not set or missing";
  const fs::path f = fs::temp_directory_path() / ("netrec_junit_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(f) << xml;
  const std::string cmd = std::string(py) +
                          " -c \"import sys,xml.etree.ElementTree as E; r=E.parse(sys.argv[1]).getroot(); "
                          "c=r.findall('.//testcase'); print(len(c), len(r.findall('.//failure')), len(r.findall('.//error')), "
                          "r.get('tests'), r.get('failures'), r.get('errors'), c[1].get('name'), c[1].find('failure').get('message'))\" " +
                          f.string();
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512] = {0};
  const std::size_t n = fread(buf, 1, sizeof buf - 1, p);
  pclose(p);
  fs::remove(f);
  EXPECT_EQ(std::string(buf, n), "3 1 1 3 1 1 a-0001 caught: expected true, got false <&>\n");
}

TEST(Report, EnvelopeMapColoursCellsByPassFraction) {
  CampaignResults r = sample_results({{"a-0000", "pass"}, {"a-0001", "fail"}, {"a-0002", "pass"}});
  r.runs[0].params = {{"w", 0.0}, {"y", 0.0}};
  r.runs[1].params = {{"w", 4.0}, {"y", 0.0}};
  r.runs[2].params = {{"w", 4.0}, {"y", 0.0}};
  const std::string svg = envelope_svg(r, "w", "y");
  EXPECT_NE(svg.find(">1/1<"), std::string::npos) << svg;
  EXPECT_NE(svg.find(">1/2<"), std::string::npos);
  EXPECT_NE(svg.find("#2e9d48"), std::string::npos);  // all passed
  EXPECT_NE(svg.find("#e0b030"), std::string::npos);  // half passed
  EXPECT_NE(envelope_svg(r, "nope", "").find("No run has parameter"), std::string::npos);
}

// The wind envelope: one polar map per turbulence level; directions relative to the runway
// folded to 0..180 (from 270 deg with the runway at 0 is a crosswind from the left = 90);
// calm air counts once whatever its direction. Absent without wind runs.
TEST(Report, WindEnvelopeByTurbulenceSpeedAndRelativeDirection) {
  CampaignResults r = sample_results({{"w-0000", "pass"}, {"w-0001", "fail"}, {"w-0002", "pass"}, {"w-0003", "pass"}});
  r.runs[0].params = {{"wind.speed_mps", 6.0}, {"wind.from_deg", 0.0}, {"wind.turbulence_w20_mps", 0.0}};
  r.runs[1].params = {{"wind.speed_mps", 6.0}, {"wind.from_deg", 270.0}, {"wind.turbulence_w20_mps", 0.0}};
  r.runs[2].params = {{"wind.speed_mps", 6.0}, {"wind.from_deg", 90.0}, {"wind.turbulence_w20_mps", 0.0}};
  r.runs[3].params = {{"wind.speed_mps", 0.0}, {"wind.from_deg", 45.0}, {"wind.turbulence_w20_mps", 6.0}};
  const std::string html = report_html(r, std::nullopt, "", "");
  EXPECT_NE(html.find("<h2>Wind envelope</h2>"), std::string::npos);
  EXPECT_NE(html.find("wind 6.0 m/s from 0 deg off the runway, turbulence w20 0.0 m/s: 1/1 passed"), std::string::npos) << html;
  EXPECT_NE(html.find("wind 6.0 m/s from 90 deg off the runway, turbulence w20 0.0 m/s: 1/2 passed"), std::string::npos);
  EXPECT_NE(html.find("wind 0.0 m/s from 0 deg off the runway, turbulence w20 6.0 m/s: 1/1 passed"), std::string::npos);
  EXPECT_NE(html.find("turbulence w20 = 6.0 m/s"), std::string::npos);
  CampaignResults calm = sample_results({{"a-0000", "pass"}});
  calm.runs[0].params = {{"aircraft.speed_mps", 15.0}};
  EXPECT_EQ(report_html(calm, std::nullopt, "", "").find("Wind envelope"), std::string::npos);
}

// The arrest's peak (the first snap): the max over the wires like peak_tension_n, carried into
// results.json; optional, as summaries from before it and runs without a hook (null) lack it.
TEST(Criteria, ArrestPeakIsAnOptionalMetric) {
  const nlohmann::json s = {{"caught", true}, {"peak_tension_n", {80.0, 120.0}}, {"arrest_peak_tension_n", {70.0, 95.0}}};
  const RunMetrics m = extract_metrics(s);
  ASSERT_TRUE(m.arrest_peak_tension_n);
  EXPECT_DOUBLE_EQ(*m.arrest_peak_tension_n, 95.0);
  EXPECT_DOUBLE_EQ(metrics_to_json(m)["arrest_peak_tension_n"].get<double>(), 95.0);
  nlohmann::json no_hook = s;
  no_hook["arrest_peak_tension_n"] = nullptr;
  nlohmann::json old = s;
  old.erase("arrest_peak_tension_n");
  for (const nlohmann::json& x : {no_hook, old}) {
    const RunMetrics o = extract_metrics(x);
    EXPECT_FALSE(o.arrest_peak_tension_n) << x.dump();
    EXPECT_FALSE(metrics_to_json(o).contains("arrest_peak_tension_n")) << x.dump();
    EXPECT_DOUBLE_EQ(*o.peak_tension_n, 120.0);
  }
}

TEST(Report, FamiliesAggregateTheArrestPeakBesideThePeak) {
  CampaignResults r = sample_results({{"a-0000", "pass"}, {"a-0001", "pass"}, {"a-0002", "pass"}, {"a-0003", "pass"}});
  r.runs[0].metrics["arrest_peak_tension_n"] = 80.0;
  r.runs[1].metrics["arrest_peak_tension_n"] = 110.0;
  r.runs[2].metrics["arrest_peak_tension_n"] = 90.0;  // a-0003: from a runner without the field
  const std::string html = report_html(r, std::nullopt, "", "");
  EXPECT_NE(html.find("<th>peak tension N<br>median / max</th><th>arrest peak tension N<br>median / max</th>"), std::string::npos)
      << html;
  // peak 100 N in every run; the arrest's median and max over the three runs that have it.
  EXPECT_NE(html.find("<td>100.0 / 100.0</td><td>90.0 / 110.0</td>"), std::string::npos) << html;
}

// Where a catch is expected, it must have been flown: the aircraft hit the net in START (the
// along-track profile running). A net held in STANDBY that the aircraft flies into is caught
// with fine speeds, and fails.
TEST(Criteria, ACatchMustHitTheNetInStart) {
  Criteria c;
  c.caught = true;
  c.max_impact_relative_speed_mps = 10.0;
  const nlohmann::json s = {{"caught", true}, {"impact_relative_speed_mps", 8.0}, {"state_at_impact", "START"},
                            {"supervisor_states", {{0.0, "STANDBY", ""}, {5.0, "START", ""}, {9.0, "CATCH", "impact"}}}};
  auto failures = [&](const nlohmann::json& patch, const Criteria& cr) {
    nlohmann::json x = s;
    x.merge_patch(patch);  // a null value removes the key
    return judge(extract_metrics(x), cr).failures;
  };
  EXPECT_TRUE(failures(nlohmann::json::object(), c).empty());
  const std::vector<std::string> standby = {"state_at_impact: the aircraft hit the net in STANDBY, not in START (an uncontrolled catch)"};
  EXPECT_EQ(failures({{"state_at_impact", "STANDBY"}, {"supervisor_states", {{0.0, "STANDBY", ""}}}}, c), standby);
  EXPECT_EQ(failures({{"state_at_impact", "APPROACH"}}, c).size(), 1u);
  EXPECT_EQ(failures({{"state_at_impact", nullptr}}, c), std::vector<std::string>{"state_at_impact: missing in summary.json"});
  nlohmann::json null_state = s;
  null_state["state_at_impact"] = nullptr;  // a summary without a hook writes null
  EXPECT_EQ(judge(extract_metrics(null_state), c).failures, std::vector<std::string>{"state_at_impact: missing in summary.json"});
  // Not judged where no catch is expected ("any") or none happened (then "caught" fails alone).
  EXPECT_TRUE(failures({{"state_at_impact", "STANDBY"}}, Criteria{}).empty());
  EXPECT_EQ(failures({{"caught", false}, {"state_at_impact", "STANDBY"}}, c).size(), 1u);
  // A hook in ABORT is hit_after_abort's one failure.
  EXPECT_EQ(failures({{"state_at_impact", "ABORT"}, {"hit_after_abort", true}}, c),
            std::vector<std::string>{"hit_after_abort: the aircraft hit the net in ABORT"});
}

// An aborted attempt the aircraft hits fails the run, whatever the family's criteria.
TEST(Criteria, HitAfterAbortAlwaysFails) {
  nlohmann::json s = {{"caught", true}, {"hit_after_abort", true}, {"state_at_impact", "ABORT"}};
  const Verdict v = judge(extract_metrics(s), Criteria{});
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.failures.size(), 1u);
  EXPECT_EQ(v.failures[0], "hit_after_abort: the aircraft hit the net in ABORT");
  s["hit_after_abort"] = false;
  EXPECT_TRUE(judge(extract_metrics(s), Criteria{}).pass);
}

TEST(JobFiles, SlurmArrayRangeCompressesConsecutiveShards) {
  ShardJobSpec s;
  s.shards = 4;
  EXPECT_EQ(slurm_array_range(s), "1-4");
  s.indices = {2};
  EXPECT_EQ(slurm_array_range(s), "2");
  s.shards = 9;
  s.indices = {1, 2, 3, 5, 7, 8};
  EXPECT_EQ(slurm_array_range(s), "1-3,5,7-8");
  s.indices.clear();
  s.shards = 1;
  EXPECT_EQ(slurm_array_range(s), "1");
  EXPECT_EQ(k8s_name("Night_ly.2"), "night-ly-2");
}

TEST(JobFiles, ShellQuoteRoundTripsThroughASh) {
  const std::string nasty = "a b'c\"$HOME;`x`";
  FILE* p = popen(("printf %s " + shell_quote(nasty)).c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {0};
  const std::size_t n = fread(buf, 1, sizeof buf - 1, p);
  pclose(p);
  EXPECT_EQ(std::string(buf, n), nasty);
}

TEST(History, PassRatesNewFailuresFixedAndMetricTrends) {
  CampaignResults n1 = sample_results({{"a-0000", "pass"}, {"a-0001", "fail"}, {"b-0000", "pass"}});
  CampaignResults n2 = sample_results({{"a-0000", "fail"}, {"a-0001", "pass"}, {"b-0000", "pass"}, {"b-0001", "error"}});
  n2.runs[2].metrics["peak_tension_n"] = 130.0;
  n2.runs[0].metrics["real_time_factor"] = 4.0;
  n2.runs[1].metrics["real_time_factor"] = 6.0;
  // Given newest first: the history sorts by label.
  const History h = build_history({Night{"2026-12-15", "", n2}, Night{"2026-12-14", "2026-12-14/report.html", n1}});
  ASSERT_EQ(h.labels, (std::vector<std::string>{"2026-12-14", "2026-12-15"}));
  ASSERT_EQ(h.families, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(h.family_pass[0][0], (std::pair<int, int>{1, 2}));
  EXPECT_EQ(h.family_pass[1][1], (std::pair<int, int>{1, 2}));
  EXPECT_EQ(h.total_pass[1], (std::pair<int, int>{2, 4}));
  EXPECT_TRUE(h.new_failures[0].empty());
  EXPECT_EQ(h.new_failures[1], (std::vector<std::string>{"a-0000", "b-0001"}));  // regressed, and new and not passing
  EXPECT_EQ(h.fixed[1], (std::vector<std::string>{"a-0001"}));
  const MetricTrend& peak = h.metrics[0];
  ASSERT_EQ(peak.key, "peak_tension_n");
  EXPECT_DOUBLE_EQ(*peak.worst[1], 130.0);
  EXPECT_DOUBLE_EQ(*peak.median[1], 100.0);  // 100, 100, 100, 130
  const MetricTrend& rtf = h.metrics[3];
  ASSERT_EQ(rtf.key, "real_time_factor");
  EXPECT_FALSE(rtf.median[0]) << "night 1 has no RTF";
  EXPECT_DOUBLE_EQ(*rtf.worst[1], 4.0) << "the worst RTF is the lowest";
  EXPECT_DOUBLE_EQ(*rtf.median[1], 5.0);
  const std::string html = history_html(h);
  EXPECT_NE(html.find("<a href=\"2026-12-14/report.html\">2026-12-14</a>"), std::string::npos);
  EXPECT_NE(html.find("50 % (1/2)"), std::string::npos);
  EXPECT_EQ(to_json(h)["nights"][1]["fixed"], nlohmann::json::array({"a-0001"}));
}
