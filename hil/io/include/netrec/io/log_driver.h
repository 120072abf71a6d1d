// Drives a ControllerNode from log sources as fast as possible (or paced by a speed factor):
// the replay loop shared by netrec-replay and netrec-controller when all its sources are logs.
//
// Schedule: the controller steps at `tick_times_us` when given (the recorded SUPERVISOR_STATE
// times of a netrec log: the exact schedule of the original run), else every period from the
// first input's arrival rounded up to a multiple of the period. Before the step at t, every
// input with arrival <= t is delivered, in arrival order across sources (ties: source order) —
// the same rule the lockstep runner follows, which is what makes the replay exact.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "netrec/io/controller_node.h"
#include "netrec/io/timed_input.h"

namespace netrec::io {

struct LogDriveOptions {
  std::optional<std::vector<int64_t>> tick_times_us;
  // 0 = as fast as possible; else simulated seconds per wall second (the only clock read here,
  // through `sleep_until`, injected so tests never wait).
  double speed = 0.0;
  std::function<void(int64_t t_us)> pace;  // called before each tick when speed > 0
  const std::atomic<bool>* stop = nullptr;
  // Called after each tick (progress, collection).
  std::function<void(int64_t t_us, const control::ControllerOutputs&)> on_tick;
};

struct LogDriveResult {
  uint64_t ticks = 0;
  uint64_t inputs = 0;
  int64_t first_tick_us = 0, last_tick_us = 0;
  bool interrupted = false;
};

LogDriveResult drive_from_logs(std::vector<std::unique_ptr<InputSource>>& sources, ControllerNode& node,
                               const LogDriveOptions& opt);

}  // namespace netrec::io
