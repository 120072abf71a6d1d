#include "netrec/io/log_driver.h"

#include <algorithm>
#include <limits>

namespace netrec::io {
namespace {
// Delivers every input with arrival <= t, merged across sources by arrival time.
uint64_t deliver_until(std::vector<std::unique_ptr<InputSource>>& sources, ControllerNode& node, int64_t t_us,
                       std::vector<TimedInput>& scratch) {
  uint64_t n = 0;
  for (;;) {
    int best = -1;
    int64_t best_t = std::numeric_limits<int64_t>::max();
    for (size_t i = 0; i < sources.size(); ++i) {
      const auto a = sources[i]->next_arrival_us();
      if (a && *a <= t_us && *a < best_t) {
        best_t = *a;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) return n;
    // Everything of that source up to the same arrival time (keeps its internal order).
    scratch.clear();
    sources[static_cast<size_t>(best)]->poll(best_t, scratch);
    for (const auto& in : scratch) node.on_input(in);
    n += scratch.size();
  }
}
}  // namespace

LogDriveResult drive_from_logs(std::vector<std::unique_ptr<InputSource>>& sources, ControllerNode& node,
                               const LogDriveOptions& opt) {
  LogDriveResult r;
  std::vector<TimedInput> scratch;
  auto do_tick = [&](int64_t t) {
    r.inputs += deliver_until(sources, node, t, scratch);
    if (opt.speed > 0.0 && opt.pace) opt.pace(t);
    const auto& out = node.tick(t);
    if (r.ticks == 0) r.first_tick_us = t;
    r.last_tick_us = t;
    ++r.ticks;
    if (opt.on_tick) opt.on_tick(t, out);
  };
  if (opt.tick_times_us) {
    for (int64_t t : *opt.tick_times_us) {
      if (opt.stop && opt.stop->load()) {
        r.interrupted = true;
        break;
      }
      do_tick(t);
    }
    return r;
  }
  std::optional<int64_t> first;
  for (const auto& s : sources) {
    const auto a = s->next_arrival_us();
    if (a && (!first || *a < *first)) first = *a;
  }
  if (!first) return r;
  int64_t t = node.next_tick_after(*first - 1);
  for (;;) {
    if (opt.stop && opt.stop->load()) {
      r.interrupted = true;
      break;
    }
    do_tick(t);
    bool more = false;
    for (const auto& s : sources) more = more || s->next_arrival_us().has_value();
    if (!more) break;
    t += node.period_us();
  }
  return r;
}

}  // namespace netrec::io
