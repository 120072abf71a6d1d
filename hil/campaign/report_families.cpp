// report.html: one row per family: counts, pass rate, and the median / worst of the metrics
// (the aggregates that stay readable at thousands of runs).
#include <algorithm>
#include <map>

#include "netrec/campaign/html_util.h"
#include "netrec/campaign/report_sections.h"

namespace netrec::campaign {

using html::esc;
using html::fixed;

namespace {

struct Aggregated {
  const char* key;      // in results.json metrics
  const char* heading;  // column heading (HTML)
  int precision;
};
// The arrest's peak beside the whole run's: the first is well posed, the second can be a later,
// chaotic snap (docs/SIMULATOR.md "Convergence" (e)); runs without the metric are left out.
constexpr Aggregated kAggregated[] = {{"impact_relative_speed_mps", "impact rel. speed m/s", 2},
                                      {"peak_tension_n", "peak tension N", 1},
                                      {"arrest_peak_tension_n", "arrest peak tension N", 1},
                                      {"miss_distance_m", "miss m", 2}};

struct FamilyAgg {
  int runs = 0, pass = 0, fail = 0, error = 0;
  std::vector<double> values[std::size(kAggregated)];
};

std::string median_max(std::vector<double>& v, int prec) {
  if (v.empty()) return "&ndash;";
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double med = v[m];
  return fixed(med, prec) + " / " + fixed(*std::max_element(v.begin(), v.end()), prec);
}

}  // namespace

void section_families(std::ostream& os, const ReportContext& c) {
  std::vector<std::string> order;
  std::map<std::string, FamilyAgg> agg;
  for (const auto& x : c.r.runs) {
    auto [it, fresh] = agg.try_emplace(x.family);
    if (fresh) order.push_back(x.family);
    FamilyAgg& a = it->second;
    ++a.runs;
    a.pass += x.status == "pass";
    a.fail += x.status == "fail";
    a.error += x.status == "error";
    for (std::size_t k = 0; k < std::size(kAggregated); ++k)
      if (auto m = x.metrics.find(kAggregated[k].key); m != x.metrics.end() && m->is_number()) a.values[k].push_back(m->get<double>());
  }
  os << "<h2>Families</h2>\n<table><tr><th>family</th><th>runs</th><th>pass</th><th>fail</th><th>error</th><th>pass rate</th>";
  for (const Aggregated& col : kAggregated) os << "<th>" << col.heading << "<br>median / max</th>";
  os << "</tr>\n";
  for (const auto& f : order) {
    FamilyAgg& a = agg[f];
    os << "<tr><td>" << esc(f) << "</td><td>" << a.runs << "</td><td>" << a.pass << "</td><td>" << a.fail << "</td><td>" << a.error
       << "</td><td style=\"background:" << html::pass_colour(a.runs ? static_cast<double>(a.pass) / a.runs : 0) << ";color:#fff\">"
       << fixed(a.runs ? 100.0 * a.pass / a.runs : 0, 1) << " %</td>";
    for (std::size_t k = 0; k < std::size(kAggregated); ++k) os << "<td>" << median_max(a.values[k], kAggregated[k].precision) << "</td>";
    os << "</tr>\n";
  }
  os << "</table>\n";
}

}  // namespace netrec::campaign
