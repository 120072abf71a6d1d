#include "netrec/campaign/campaign_spec.h"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "netrec/config/toml_reader.h"

namespace netrec::campaign {

namespace {

using config::TableReader;

[[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& msg) {
  throw SpecError(config::where(n) + key + ": " + msg);
}

Value to_value(const toml::node& n, const std::string& key) {
  if (auto b = n.as_boolean()) return b->get();
  if (auto i = n.as_integer()) return i->get();
  if (auto d = n.as_floating_point()) return d->get();
  if (auto s = n.as_string()) return s->get();
  fail(n, key, "expected a boolean, integer, float or string");
}

// Keys inside set/grid/random are dotted scenario paths; TOML turns `wind.speed_mps = 1` into
// nested tables and `"wind.speed_mps" = 1` into one key: accept both, flatten to dotted form.
void flatten(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, const toml::node*>>& out,
             bool stop_at_distribution) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto sub = v.as_table()) {
      const bool is_dist = sub->contains("uniform") || sub->contains("normal") || sub->contains("choice") ||
                           sub->contains("int_uniform");
      if (!(stop_at_distribution && is_dist)) {
        flatten(*sub, key, out, stop_at_distribution);
        continue;
      }
    }
    out.emplace_back(key, &v);
  }
}

Criteria parse_criteria(TableReader r, bool* sets_abort) {
  Criteria c;
  if (const toml::node* n = r.node("caught")) {
    if (auto b = n->as_boolean()) c.caught = b->get();
    else if (auto s = n->as_string(); s && s->get() == "any") c.caught_any = true;
    else r.fail(*n, "caught", "expected true, false or \"any\"");
  }
  auto num = [&](const char* k, std::optional<double>& dst) {
    double v = 0;
    if (r.number(k, v)) dst = v;
  };
  num("max_impact_relative_speed_mps", c.max_impact_relative_speed_mps);
  num("max_peak_tension_n", c.max_peak_tension_n);
  num("max_arrest_peak_tension_n", c.max_arrest_peak_tension_n);
  num("min_vehicle_separation_m", c.min_vehicle_separation_m);
  num("max_miss_distance_m", c.max_miss_distance_m);
  if (sets_abort) *sets_abort = false;
  if (r.boolean("expect_abort", c.expect_abort) && sets_abort) *sets_abort = true;
  r.string("abort_reason_contains", c.abort_reason_contains);
  r.finish();
  return c;
}

Distribution parse_distribution(const toml::table& t, const std::string& key) {
  TableReader r(t, key);
  Distribution d;
  auto pair = [&](const char* k, Distribution::Kind kind) {
    double ab[2] = {0, 0};
    const toml::node* n = t.get(k);
    if (!r.numbers(k, ab, 2)) return false;
    d.kind = kind;
    d.a = ab[0];
    d.b = ab[1];
    if (kind == Distribution::Kind::kNormal ? d.b < 0 : d.b < d.a) {
      r.fail(*n, k, kind == Distribution::Kind::kNormal ? "sigma must be >= 0" : "needs a <= b");
    }
    return true;
  };
  if (pair("uniform", Distribution::Kind::kUniform) || pair("normal", Distribution::Kind::kNormal) ||
      pair("int_uniform", Distribution::Kind::kIntUniform)) {
  } else if (const toml::array* a = r.array("choice")) {
    if (a->empty()) r.fail(*t.get("choice"), "choice", "expected a non-empty array");
    d.kind = Distribution::Kind::kChoice;
    for (const auto& e : *a) d.choices.push_back(to_value(e, key + ".choice"));
  } else {
    r.finish();
    fail(t, key, "expected one of uniform, normal, choice, int_uniform");
  }
  double v = 0;
  if (r.number("min", v)) d.min = v;
  if (r.number("max", v)) d.max = v;
  // The other distribution keys are errors too (one distribution per key).
  for (const char* k : {"uniform", "normal", "int_uniform", "choice"}) r.node(k);
  r.finish();
  return d;
}

}  // namespace

std::string value_to_string(const Value& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const {
      std::ostringstream os;
      os.precision(12);
      os << d;
      std::string s = os.str();
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      return s;
    }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      return out + "\"";
    }
  };
  return std::visit(V{}, v);
}

Criteria Criteria::merged(const Criteria& o, bool over_sets_abort) const {
  Criteria r = *this;
  if (o.caught) r.caught = o.caught;
  if (o.caught_any) r.caught.reset();
  if (o.max_impact_relative_speed_mps) r.max_impact_relative_speed_mps = o.max_impact_relative_speed_mps;
  if (o.max_peak_tension_n) r.max_peak_tension_n = o.max_peak_tension_n;
  if (o.max_arrest_peak_tension_n) r.max_arrest_peak_tension_n = o.max_arrest_peak_tension_n;
  if (o.min_vehicle_separation_m) r.min_vehicle_separation_m = o.min_vehicle_separation_m;
  if (o.max_miss_distance_m) r.max_miss_distance_m = o.max_miss_distance_m;
  if (over_sets_abort) r.expect_abort = o.expect_abort;
  if (!o.abort_reason_contains.empty()) r.abort_reason_contains = o.abort_reason_contains;
  return r;
}

CampaignSpec parse_campaign(const std::string& text, const std::string& file) {
  const toml::table root = config::parse_toml(text, file);
  TableReader top(root, "");
  for (const char* k : {"campaign", "criteria", "report", "base", "family"}) top.node(k);
  top.finish();
  CampaignSpec spec;
  spec.file = file;
  const toml::table* c = top.table("campaign");
  if (!c) throw SpecError(file + ": missing [campaign] table");
  TableReader cr(*c, "campaign");
  for (const char* k : {"name", "base_scenario", "seed", "timeout_s"}) cr.node(k);
  cr.finish();  // a misspelt key first: it is the likelier cause of a missing one
  if (!cr.string("name", spec.name)) cr.missing("name", "a string");
  std::string base_scenario;
  if (!cr.string("base_scenario", base_scenario)) cr.missing("base_scenario", "a string");
  std::filesystem::path p(base_scenario);
  if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
  spec.base_scenario = p.lexically_normal().string();
  std::int64_t seed = 0;
  if (cr.integer64("seed", seed, 0, std::numeric_limits<std::int64_t>::max())) spec.seed = static_cast<std::uint64_t>(seed);
  if (cr.number("timeout_s", spec.timeout_s) && !(spec.timeout_s > 0)) fail(*c->get("timeout_s"), "campaign.timeout_s", "must be > 0");
  if (const toml::table* t = top.table("criteria")) spec.criteria = parse_criteria(TableReader(*t, "criteria"), nullptr);
  if (const toml::table* t = top.table("report")) {
    TableReader rr(*t, "report");
    if (const toml::node* n = rr.node("envelope")) {
      const toml::array* a = n->as_array();
      if (!a || a->size() != 2 || !a->get(0)->as_string() || !a->get(1)->as_string()) {
        fail(*n, "report.envelope", "expected [\"x.key\", \"y.key\"]");
      }
      spec.report.envelope_x = a->get(0)->as_string()->get();
      spec.report.envelope_y = a->get(1)->as_string()->get();
    }
    rr.integer("worst", spec.report.worst, 0, std::numeric_limits<int>::max());
    rr.finish();
  }
  if (const toml::table* t = top.table("base")) {
    std::ostringstream os;
    os << *t;
    spec.base_patch = os.str();
  }
  const toml::array* fa = top.array("family");
  if (!fa || fa->empty()) throw SpecError(file + ": no [[family]] defined");
  std::set<std::string> names;
  for (const auto& fn : *fa) {
    const toml::table* ft = fn.as_table();
    if (!ft) fail(fn, "family", "expected [[family]] tables");
    TableReader fr(*ft, "family");
    for (const char* k : {"name", "samples", "set", "grid", "random", "criteria"}) fr.node(k);
    fr.finish();
    Family f;
    if (!fr.string("name", f.name)) fr.missing("name", "a string");
    for (char ch : f.name) {
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_')) {
        fail(*ft->get("name"), "family.name", "use only letters, digits, '-' and '_' (it names folders)");
      }
    }
    if (!names.insert(f.name).second) fail(*ft, "family." + f.name, "duplicate family name");
    const std::string ctx = "family." + f.name;
    fr.integer("samples", f.samples, 1, 100000);
    std::set<std::string> seen;
    auto unique = [&](const std::string& key, const toml::node& n) {
      if (!seen.insert(key).second) fail(n, ctx + "." + key, "key given twice (set/grid/random)");
    };
    if (const toml::table* t = fr.table("set")) {
      std::vector<std::pair<std::string, const toml::node*>> kv;
      flatten(*t, "", kv, false);
      for (auto& [k, n] : kv) {
        unique(k, *n);
        f.set.emplace_back(k, to_value(*n, ctx + ".set." + k));
      }
    }
    if (const toml::table* t = fr.table("grid")) {
      std::vector<std::pair<std::string, const toml::node*>> kv;
      flatten(*t, "", kv, false);
      for (auto& [k, n] : kv) {
        unique(k, *n);
        const toml::array* a = n->as_array();
        if (!a || a->empty()) fail(*n, ctx + ".grid." + k, "expected a non-empty array of values");
        std::vector<Value> vals;
        for (const auto& e : *a) vals.push_back(to_value(e, ctx + ".grid." + k));
        f.grid.emplace_back(k, std::move(vals));
      }
    }
    if (const toml::table* t = fr.table("random")) {
      std::vector<std::pair<std::string, const toml::node*>> kv;
      flatten(*t, "", kv, true);
      for (auto& [k, n] : kv) {
        unique(k, *n);
        const toml::table* dt = n->as_table();
        if (!dt) fail(*n, ctx + ".random." + k, "expected a distribution table, e.g. {uniform = [0, 1]}");
        f.random.emplace_back(k, parse_distribution(*dt, ctx + ".random." + k));
      }
    }
    bool sets_abort = false;
    Criteria own;
    if (const toml::table* t = fr.table("criteria")) own = parse_criteria(TableReader(*t, ctx + ".criteria"), &sets_abort);
    f.criteria = spec.criteria.merged(own, sets_abort);
    spec.families.push_back(std::move(f));
  }
  return spec;
}

CampaignSpec load_campaign(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError(path + ": cannot open campaign file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_campaign(ss.str(), path);
}

}  // namespace netrec::campaign
