// One catch in lockstep: simulator, sensor chain, controller and recorder in one process on one
// simulated clock. Deterministic: the same scenario and seed give byte-identical LCM and candump
// logs, GNSS byte files and summary.json (except the wall-time fields, listed in
// kWallTimeFields).
//
// Per controller period P (hil.controller_rate_hz):
//   world.step(P) -> sensor bytes -> pipeline -> input messages at their arrival times ->
//   bus (lossy when faults.lcm_loss > 0) -> recorder + controller node -> tick(t) ->
//   SETPOINT_* on the bus -> recorder + world.apply_setpoint (held until the next tick).
// The tick's records are then written, and the bundle encoded, on a second thread behind the loop
// (netrec/lcmlog/write_behind.h), in tick order: the files are those of an in-line run.
// Outputs in out_dir: run.lcmlog (every message), can.log (candump -l, every CAN frame),
// gnss_fw / gnss_mr1 / gnss_mr2 .ubx or .pos (receiver bytes), summary.json, snapshots/, and
// (hil.sensors = "drivers") the flight-log bundle a real flight would leave: bundle/, bundle.toml.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "netrec/runner/scenario.h"

namespace netrec::runner {

inline constexpr const char* kWallTimeFields[] = {"wall_time_s", "real_time_factor", "time_breakdown_s", "recording_thread_cpu_s"};

struct RunOptions {
  std::string out_dir;
  uint64_t seed = 1;
  bool snapshots = true;
  std::string can_url;          // empty: in-process bus; e.g. socketcan://vcan0
  std::string sensor_node = "host";  // host | qemu | qemu:1 | qemu:2 (sensor_node_backend.h)
  std::string firmware_elf;          // --sensor-node qemu: the image (default: this build's)
  bool progress = true;         // progress lines on stderr
  bool bundle = true;           // also write the flight-log bundle (bundle_writer.h; drivers only)
  // Set asynchronously (SIGTERM/SIGINT handler): the run stops at the next period boundary
  // and still writes its summary ("interrupted": true).
  const std::atomic<bool>* stop = nullptr;
};

// Throws std::runtime_error for output I/O failures, ScenarioError / sim::ConfigError for bad
// configuration. Returns the summary (also written to out_dir/summary.json).
nlohmann::json run_lockstep(const Scenario& sc, const RunOptions& opt);

}  // namespace netrec::runner
