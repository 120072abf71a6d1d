// The flight-log bundle a real flight of this run would leave (docs/REPLAY.md), written beside
// the run's own files:
//   bundle/mr1/00000001.BIN, bundle/mr2/00000001.BIN   DataFlash as ArduCopter writes it: FMT/
//       UNIT/MULT/FMTU header, MSG, PARM, then ATT (every attitude report), GPS (every receiver
//       epoch, logged when it arrives), POS (10 Hz, the vehicle's position), IMU (every attitude
//       report: gyro = the reported rates, accel = gravity seen in the body frame), RCOU (10 Hz,
//       motor PWM from the thrust: an indicator, not a motor model). TimeUS is the autopilot's
//       boot clock: booted boot_s before the run, running drift_ppm fast.
//   bundle/mr1/candump.log, bundle/mr2/candump.log      each multirotor's sensor-node frames as its
//       companion computer's candump -l logs them: UTC wall time, off by offset_s, drifting.
//   bundle/fw|mr1|mr2/gnss.ubx (.pos)                   the receivers' bytes: their own GPS time.
//   bundle.toml                                         the manifest, with the clock hints a field
//       engineer has (candump: the logger's NTP error; dataflash/ubx: GPS lag / latency) and
//       the run's summary.json as the reference for netrec-replay.
// The fixed-wing gets no DataFlash log: the simulator has no fixed-wing autopilot attitude model.
// Clock errors are drawn from the run's seed: offsets of seconds, drifts of tens of ppm; the true
// values go into summary.json ("bundle") so a test can check the alignment against them.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "netrec/runner/scenario.h"
#include "netrec/sim/sensors/sensor_output.h"
#include "netrec/sim/truth.h"

namespace netrec::runner {

struct DeviceClock {
  double offset_s = 0.0;   // device - true, at the run's t = 0
  double drift_ppm = 0.0;  // device runs this much fast
};

class BundleWriter {
 public:
  BundleWriter(const Scenario& sc, const std::string& run_dir, uint64_t seed);
  ~BundleWriter();
  BundleWriter(const BundleWriter&) = delete;
  BundleWriter& operator=(const BundleWriter&) = delete;
  // One period: the sensor outputs of (t_prev, t_now], the truth at t_now.
  void observe(const sim::SensorBatch& batch, const sim::Truth& truth);
  // One CAN frame as the run's candump line (sim time).
  void can_line(const std::string& line);
  // Writes the records queued since the last commit (group commit, as the run's own files).
  void commit();
  // Writes bundle.toml; returns {"dir", "manifest", "clocks": {...}} for summary.json.
  nlohmann::json close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace netrec::runner
