#include "netrec/campaign/results.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace netrec::campaign {

namespace fs = std::filesystem;

int CampaignResults::count(const std::string& status) const {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [&](const RunResult& r) { return r.status == status; }));
}

double CampaignResults::pass_rate() const {
  return runs.empty() ? 0.0 : static_cast<double>(count("pass")) / static_cast<double>(runs.size());
}

nlohmann::json metrics_to_json(const RunMetrics& m) {
  nlohmann::json j = nlohmann::json::object();
  if (m.caught) j["caught"] = *m.caught;
  auto put = [&](const char* k, const std::optional<double>& v) {
    if (v) j[k] = *v;
  };
  put("impact_relative_speed_mps", m.impact_relative_speed_mps);
  put("net_speed_at_impact_mps", m.net_speed_at_impact_mps);
  put("miss_distance_m", m.miss_distance_m);
  put("peak_tension_n", m.peak_tension_n);
  put("arrest_peak_tension_n", m.arrest_peak_tension_n);
  put("min_vehicle_separation_m", m.min_vehicle_separation_m);
  put("sim_time_s", m.sim_time_s);
  put("wall_time_s", m.wall_time_s);
  put("real_time_factor", m.real_time_factor);
  j["aborted"] = m.aborted;
  if (m.aborted) j["abort_reason"] = m.abort_reason;
  if (!m.final_state.empty()) j["final_state"] = m.final_state;
  return j;
}

nlohmann::json params_to_json(const std::vector<std::pair<std::string, Value>>& overrides) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& kv : overrides) {
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
    const std::string& k = kv.first;
    std::visit([&](const auto& x) { j[k] = x; }, kv.second);
  }
  return j;
}

nlohmann::json to_json(const CampaignResults& r) {
  nlohmann::json j;
  j["format"] = "netrec-campaign-results/1";
  j["name"] = r.name;
  j["campaign_file"] = r.campaign_file;
  j["shard"] = r.shard;
  j["report"] = {{"envelope", {r.envelope_x, r.envelope_y}}, {"worst", r.worst}};
  j["jobs"] = r.jobs;
  j["wall_time_s"] = r.wall_time_s;
  j["totals"] = {{"runs", r.runs.size()}, {"pass", r.count("pass")}, {"fail", r.count("fail")},
                 {"error", r.count("error")}, {"pass_rate", r.pass_rate()}};
  nlohmann::json runs = nlohmann::json::array();
  for (const RunResult& x : r.runs) {
    runs.push_back({{"id", x.id}, {"family", x.family}, {"index", x.index}, {"seed", x.seed},
                    {"params", x.params}, {"status", x.status}, {"failures", x.failures},
                    {"metrics", x.metrics}, {"run_dir", x.run_dir}, {"snapshots", x.snapshots},
                    {"plots", x.plots}, {"time_breakdown_s", x.time_breakdown_s},
                    {"wall_time_s", x.wall_time_s}, {"exit_code", x.exit_code}, {"resumed", x.resumed},
                    {"severity", x.severity}});
  }
  j["runs"] = runs;
  return j;
}

CampaignResults results_from_json(const nlohmann::json& j, const std::string& file) {
  auto bad = [&](const std::string& what) { return SpecError(file + ": " + what); };
  const auto fmt = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || fmt == j.end() || !fmt->is_string() || fmt->get<std::string>() != "netrec-campaign-results/1") {
    throw bad("not a netrec-campaign results file (field 'format' != netrec-campaign-results/1)");
  }
  CampaignResults r;
  try {
    r.name = j.at("name").get<std::string>();
    r.campaign_file = j.value("campaign_file", "");
    r.shard = j.value("shard", "1/1");
    if (auto it = j.find("report"); it != j.end()) {
      const auto& env = it->value("envelope", nlohmann::json::array());
      if (env.size() == 2) {
        r.envelope_x = env[0].get<std::string>();
        r.envelope_y = env[1].get<std::string>();
      }
      r.worst = it->value("worst", 6);
    }
    r.jobs = j.value("jobs", 1);
    r.wall_time_s = j.value("wall_time_s", 0.0);
    const auto& runs = j.at("runs");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& x = runs[i];
      RunResult rr;
      try {
        rr.id = x.at("id").get<std::string>();
        rr.family = x.at("family").get<std::string>();
        rr.index = x.value("index", 0);
        rr.seed = x.value("seed", 0u);
        rr.params = x.value("params", nlohmann::json::object());
        rr.status = x.at("status").get<std::string>();
        rr.failures = x.value("failures", std::vector<std::string>{});
        rr.metrics = x.value("metrics", nlohmann::json::object());
        rr.run_dir = x.value("run_dir", "");
        rr.snapshots = x.value("snapshots", std::vector<std::string>{});
        rr.plots = x.value("plots", std::vector<std::string>{});
        rr.time_breakdown_s = x.value("time_breakdown_s", nlohmann::json::object());
        rr.wall_time_s = x.value("wall_time_s", 0.0);
        rr.exit_code = x.value("exit_code", 0);
        rr.resumed = x.value("resumed", false);
        rr.severity = x.value("severity", 0.0);
      } catch (const nlohmann::json::exception& e) {
        throw bad("runs[" + std::to_string(i) + "]: " + e.what());
      }
      // The report pages walk these by key: an array or a number here must be refused, not crash them.
      for (const auto& [field, value] : {std::pair<const char*, const nlohmann::json*>{"params", &rr.params},
                                         {"metrics", &rr.metrics},
                                         {"time_breakdown_s", &rr.time_breakdown_s}}) {
        if (!value->is_object()) {
          throw bad("runs[" + std::to_string(i) + "]." + field + ": expected an object, got " + value->type_name());
        }
      }
      if (rr.status != "pass" && rr.status != "fail" && rr.status != "error") {
        throw bad("runs[" + std::to_string(i) + "].status: '" + rr.status + "' is not pass/fail/error");
      }
      r.runs.push_back(std::move(rr));
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad(e.what());
  }
  return r;
}

CampaignResults load_results(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SpecError(path + ": cannot open results file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw SpecError(path + ": byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. a number out of range
    throw SpecError(path + ": invalid JSON: " + e.what());
  }
  return results_from_json(j, path);
}

CampaignResults merge_results(const std::vector<std::pair<std::string, CampaignResults>>& inputs, const std::string& out_dir) {
  if (inputs.empty()) throw SpecError("merge: no results given");
  CampaignResults m;
  m.name = inputs[0].second.name;
  m.campaign_file = inputs[0].second.campaign_file;
  m.envelope_x = inputs[0].second.envelope_x;
  m.envelope_y = inputs[0].second.envelope_y;
  m.worst = inputs[0].second.worst;
  m.jobs = 0;
  std::map<std::string, std::pair<std::uint32_t, nlohmann::json>> by_id;  // id -> seed, params
  std::vector<std::string> family_order;
  std::vector<RunResult> all;
  const fs::path out_abs = fs::absolute(out_dir).lexically_normal();
  for (const auto& [path, r] : inputs) {
    if (r.name != m.name) throw SpecError("merge: " + path + " is campaign '" + r.name + "', expected '" + m.name + "'");
    m.wall_time_s += r.wall_time_s;
    m.jobs += r.jobs;
    const fs::path parent = fs::path(path).parent_path();
    const fs::path base = fs::absolute(parent.empty() ? fs::path(".") : parent).lexically_normal();
    for (RunResult x : r.runs) {
      if (auto it = by_id.find(x.id); it != by_id.end()) {
        if (it->second.first != x.seed || it->second.second != x.params) {
          throw SpecError("merge: scenario " + x.id + " differs between inputs (seed/params): not shards of one campaign");
        }
        continue;  // the same run listed twice (overlapping shards): keep the first
      }
      if (std::find(family_order.begin(), family_order.end(), x.family) == family_order.end()) family_order.push_back(x.family);
      if (!x.run_dir.empty()) x.run_dir = (base / x.run_dir).lexically_normal().lexically_relative(out_abs).string();
      by_id[x.id] = {x.seed, x.params};
      all.push_back(std::move(x));
    }
  }
  std::sort(all.begin(), all.end(), [&](const RunResult& a, const RunResult& b) {
    const auto fa = std::find(family_order.begin(), family_order.end(), a.family) - family_order.begin();
    const auto fb = std::find(family_order.begin(), family_order.end(), b.family) - family_order.begin();
    return fa != fb ? fa < fb : a.index < b.index;
  });
  m.shard = "merged from " + std::to_string(inputs.size());
  m.runs = std::move(all);
  return m;
}

namespace {

struct MetricRule {
  const char* key;
  bool higher_is_worse;
  double floor;  // ignore changes smaller than this (absolute)
};
constexpr MetricRule kRules[] = {{"impact_relative_speed_mps", true, 0.2},
                                 {"peak_tension_n", true, 5.0},
                                 {"miss_distance_m", true, 0.1},
                                 {"min_vehicle_separation_m", false, 0.1}};
// Not the real-time factor: it is wall time, and on a shared machine it moved 20-40 % between
// two identical nightly runs; the compared metrics are deterministic per seed in lockstep.

}  // namespace

BaselineDiff compare(const CampaignResults& base, const CampaignResults& cur) {
  BaselineDiff d;
  d.pass_rate_before = base.pass_rate();
  d.pass_rate_after = cur.pass_rate();
  std::map<std::string, const RunResult*> b;
  for (const auto& x : base.runs) b[x.id] = &x;
  std::set<std::string> seen;
  for (const auto& x : cur.runs) {
    seen.insert(x.id);
    auto it = b.find(x.id);
    if (it == b.end()) {
      d.added.push_back(x.id);
      continue;
    }
    const RunResult& old = *it->second;
    if (old.status == "pass" && x.status != "pass") d.regressed.push_back(x.id);
    if (old.status != "pass" && x.status == "pass") d.fixed.push_back(x.id);
    for (const MetricRule& rule : kRules) {
      const auto ob = old.metrics.find(rule.key), nb = x.metrics.find(rule.key);
      if (ob == old.metrics.end() || nb == x.metrics.end() || !ob->is_number() || !nb->is_number()) continue;
      const double before = ob->get<double>(), after = nb->get<double>();
      const double delta = rule.higher_is_worse ? after - before : before - after;
      if (delta > rule.floor && delta > 0.10 * std::abs(before)) d.worse.push_back({x.id, rule.key, before, after});
    }
  }
  for (const auto& x : base.runs) {
    if (!seen.count(x.id)) d.removed.push_back(x.id);
  }
  return d;
}

nlohmann::json to_json(const BaselineDiff& d) {
  nlohmann::json worse = nlohmann::json::array();
  for (const auto& w : d.worse) worse.push_back({{"id", w.id}, {"metric", w.metric}, {"before", w.before}, {"after", w.after}});
  return {{"pass_rate_before", d.pass_rate_before}, {"pass_rate_after", d.pass_rate_after},
          {"regressed", d.regressed}, {"fixed", d.fixed}, {"added", d.added}, {"removed", d.removed},
          {"worse_metrics", worse}};
}

}  // namespace netrec::campaign
