#include "netrec/runner/lockstep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "netrec/aircraft_command_t.hpp"
#include "netrec/io/channels.h"
#include "netrec/io/controller_node.h"
#include "netrec/io/sources.h"
#include "netrec/lcmlog/lcm_log_writer.h"
#include "netrec/lcmlog/message_bus.h"
#include "netrec/lcmlog/recorder.h"
#include "netrec/lcmlog/write_behind.h"
#include "netrec/runner/aircraft_command.h"
#include "netrec/runner/output_files.h"
#ifdef NETREC_HAVE_BUNDLE_WRITER
#include "netrec/runner/bundle_writer.h"
#endif
#include "netrec/runner/scorer.h"
#include "netrec/runner/sensor_pipeline.h"
#include "netrec/runner/snapshots.h"
#include "netrec/runner/truth_msg.h"
#include "netrec/setpoint_t.hpp"
#include "netrec/sim/world.h"

namespace netrec::runner {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Ticks the recording thread may fall behind the loop before the loop waits for it: enough to
// absorb a slow disk write or a busy second core, few enough that a killed run loses little
// (docs/HIL.md). The loop hands them over kTicksPerUnit at a time: waking the thread costs the
// loop a system call (~10 us, ~3 % of the whole loop once a tick; docs/PERFORMANCE.md, "Session 11").
constexpr std::size_t kTicksPerUnit = 4;
constexpr std::size_t kRecordingQueueTicks = 16;

struct DrainOnExit {
  lcmlog::WriteBehind& jobs;
  ~DrainOnExit() {
    try {
      jobs.drain();
    } catch (...) {
      // Leaving through an exception already; the recording error is secondary.
    }
  }
};

#ifdef NETREC_HAVE_BUNDLE_WRITER
// The flight-log bundle's share of a tick, in the order the loop had it in line (the period's
// sensor outputs, then its CAN frames, then the commit), on the recording thread: the bundle is
// touched by nothing else until the run drains that thread.
void post_bundle_tick(lcmlog::WriteBehind& recording, BundleWriter& bundle, sim::SensorBatch&& batch,
                      const sim::Truth& truth, std::vector<std::string>& can_lines) {
  recording.post([&bundle, batch = std::move(batch), truth, lines = std::move(can_lines)] {
    bundle.observe(batch, truth);
    for (const auto& line : lines) bundle.can_line(line);
    bundle.commit();
  });
  can_lines.clear();  // moved-from: empty again for the next tick
}
#endif
}  // namespace

nlohmann::json run_lockstep(const Scenario& sc, const RunOptions& opt) {
  namespace fs = std::filesystem;
  fs::create_directories(opt.out_dir);
  const auto wall0 = Clock::now();
  double t_physics = 0, t_sensors = 0, t_controller = 0, t_render = 0, t_io = 0;

  // Group commit: a controller tick's records reach the kernel together at the tick's end (one
  // write(2) per file and tick instead of one per record, lcm_log_writer.h), written behind the
  // loop by one thread that also encodes the flight-log bundle (write_behind.h): nothing in the
  // loop waits for a record. A killed lockstep run keeps every tick but the few still queued,
  // and the same seed reproduces those bit for bit. Declared first: the writers below use it
  // until they close.
  lcmlog::WriteBehind recording(kRecordingQueueTicks / kTicksPerUnit);
  OutputFiles files(opt.out_dir, sc.hil.gnss_format, "can0", /*group_commit=*/true, &recording);
  {
    std::ofstream f(fs::path(opt.out_dir) / "scenario.toml");
    f << "# Effective scenario of this run (" << sc.path << " + overrides), for netrec-replay.\n" << sc.run_toml;
    if (!f) throw std::runtime_error(opt.out_dir + "/scenario.toml: cannot write");
  }
  lcmlog::InprocBus bus;
  lcmlog::LcmLogWriter log_writer((fs::path(opt.out_dir) / "run.lcmlog").string(), {.group_commit = true, .write_behind = &recording});
  lcmlog::Recorder recorder(bus, log_writer);
  // Fault: message loss on the controller's input channels, before anyone (recorder included)
  // sees them, so the log holds exactly what the controller received.
  lcmlog::LossyBus input_bus(bus, sc.faults.lcm_loss, opt.seed ^ 0x5EEDu, io::kInputChannelsRegex);

  io::BusSource source(bus);  // the controller reads the bus like any other source
  io::NodeConfig node_cfg;
  node_cfg.rate_hz = sc.hil.controller_rate_hz;
  io::ControllerNode node(sc.controller, node_cfg, bus);

  sim::World world(sc.sim, opt.seed);
  // Setpoints -> simulator (held until the next tick; inactive setpoints leave the vehicle to
  // its autopilot's setpoint timeout, i.e. hover in place).
  bus.subscribe("SETPOINT_(MR1|MR2)", [&world](const lcmlog::BusMessage& m) {
    netrec::setpoint_t sp{};
    if (!lcmlog::decode(m.data, sp) || !sp.active || sp.vehicle_id < 1 || sp.vehicle_id > 2) return;
    world.apply_setpoint(sp.vehicle_id - 1, {sp.force_ned_n[0], sp.force_ned_n[1], sp.force_ned_n[2]},
                         static_cast<double>(sp.header.t_us) * 1e-6);
  });

#ifdef NETREC_HAVE_BUNDLE_WRITER
  std::unique_ptr<BundleWriter> bundle;
  if (opt.bundle && sc.hil.sensors == "drivers") bundle = std::make_unique<BundleWriter>(sc, opt.out_dir, opt.seed);
  // Should the loop throw, the recording thread must finish the bundle's jobs before the bundle goes.
  const DrainOnExit bundle_jobs_done{recording};
#endif
  // The aircraft's command channel (wave-off) -> the simulated fixed-wing.
  bus.subscribe(io::kAircraftCommandChannel, [&world, &sc](const lcmlog::BusMessage& m) {
    netrec::aircraft_command_t cmd{};
    if (lcmlog::decode(m.data, cmd)) apply_aircraft_command(world, sc.sim, cmd);
  });

  RawSinks sinks;
  std::vector<std::string> bundle_can_lines;  // this tick's frames, for the bundle's job
  sinks.can = [&](const std::string& line) {
    files.can_line(line);
#ifdef NETREC_HAVE_BUNDLE_WRITER
    if (bundle) bundle_can_lines.push_back(line);
#endif
  };
  sinks.gnss = [&files](int vehicle, const std::vector<uint8_t>& bytes) { files.gnss_bytes(vehicle, bytes); };
  std::unique_ptr<SensorPipeline> pipeline;
  if (sc.hil.sensors == "truth") {
    pipeline = make_truth_pipeline(sc);
  } else {
    std::string err;
    SensorNodeOptions node_opts;
    node_opts.kind = opt.sensor_node;
    node_opts.firmware_elf = opt.firmware_elf;
    node_opts.work_dir = opt.out_dir;
    pipeline = make_driver_pipeline(sc, opt.can_url, sinks, err, node_opts);
    if (!pipeline) throw ScenarioError(sc.path + ": hil.sensors = \"drivers\": " + err);
  }
  pipeline->save_calibrations(opt.out_dir);

  ScoreConfig score_cfg;
  score_cfg.path = control::PathFrame(sc.controller.runway.origin_ned_m, sc.controller.runway.course_rad);
  score_cfg.net_width_m = sc.sim.net.width_m;
  score_cfg.net_height_m = sc.sim.net.height_m;
  score_cfg.steady_window_s = sc.meta.steady_window_s;
  score_cfg.settle_tolerance = sc.meta.settle_tolerance;
  Scorer scorer(score_cfg);
  SnapshotTaker snaps(opt.out_dir, opt.snapshots);

  const int64_t period_us = node.period_us();
  const double period_s = static_cast<double>(period_us) * 1e-6;
  const int truth_every = std::max(1, static_cast<int>(std::lround(sc.hil.controller_rate_hz / sc.hil.truth_rate_hz)));
  const auto duration_us = static_cast<int64_t>(std::llround(sc.meta.duration_s * 1e6));
  std::vector<io::TimedInput> inputs;
  std::vector<Emitted> emitted;
  std::optional<int64_t> end_us;  // when END/STOP was reached
  bool interrupted = false;
  std::string stop_reason = "duration";
  int64_t seq_truth = 0;
  int64_t t_us = 0;
  double next_progress_s = 5.0;
  uint64_t k = 0;
  const auto settle_min_us = static_cast<int64_t>(std::llround(sc.meta.settle_after_end_s * 1e6));
  const auto settle_max_us = static_cast<int64_t>(std::llround(sc.meta.settle_max_s * 1e6));
  // duration_s bounds the run until END; after a catch the run goes on until the swing settles
  // (or settle_max_s after END), docs/HIL.md "Settling".
  auto limit_us = [&] { return end_us && scorer.caught() ? std::max(duration_us, *end_us + settle_max_us) : duration_us; };
  for (; t_us < limit_us(); ++k) {
    if (opt.stop != nullptr && opt.stop->load()) {
      interrupted = true;
      stop_reason = "interrupted";
      break;
    }
    auto c0 = Clock::now();
    world.step(period_s);
    t_us += period_us;
    const sim::Truth& truth = world.truth();
    t_physics += since(c0);

    c0 = Clock::now();
    emitted.clear();
    sim::SensorBatch batch = world.take_sensor_output();  // the bundle's job takes it at the tick's end
    pipeline->process(batch, truth, emitted);
    std::stable_sort(emitted.begin(), emitted.end(), [](const Emitted& a, const Emitted& b) { return a.t_us < b.t_us; });
    t_sensors += since(c0);

    c0 = Clock::now();
    for (const auto& e : emitted) input_bus.publish(e.channel, e.data, e.t_us);
    if (k % static_cast<uint64_t>(truth_every) == 0) {
      lcmlog::publish_msg(bus, io::kSimTruthChannel, truth_message(truth, t_us, seq_truth++), t_us);
    }
    bus.dispatch(0);
    t_io += since(c0);

    c0 = Clock::now();
    inputs.clear();
    source.poll(t_us, inputs);
    for (const auto& in : inputs) node.on_input(in);
    const auto& out = node.tick(t_us);
    t_controller += since(c0);
    c0 = Clock::now();
    bus.dispatch(0);  // setpoints -> world, outputs -> recorder
    log_writer.commit();  // the tick's records go to the recording thread
    files.commit();
#ifdef NETREC_HAVE_BUNDLE_WRITER
    if (bundle) post_bundle_tick(recording, *bundle, std::move(batch), truth, bundle_can_lines);
#endif
    if ((k + 1) % kTicksPerUnit == 0) recording.flush();  // the last kTicksPerUnit ticks' jobs, as one unit
    t_io += since(c0);

    scorer.observe_truth(truth);
    scorer.observe_controller(out);
    c0 = Clock::now();
    snaps.observe(world, truth, out, sc);
    t_render += since(c0);

    if (!end_us && (out.state == control::SupervisorState::END || out.state == control::SupervisorState::STOP)) {
      end_us = t_us;
      stop_reason = control::to_string(out.state);
      scorer.start_steady(truth.t_s);
    }
    if (end_us && t_us - *end_us >= settle_min_us && (!scorer.caught() || scorer.settled())) break;
    if (!truth.finite) {
      stop_reason = "simulation not finite";
      break;
    }
    if (opt.progress && truth.t_s >= next_progress_s) {
      std::fprintf(stderr, "netrec-hil: t=%.1f s  %s  %.1fx real time\n", truth.t_s, control::to_string(out.state),
                   truth.t_s / std::max(1e-9, since(wall0)));
      next_progress_s += 5.0;
    }
  }
  auto c0 = Clock::now();
  snaps.finish();
  t_render += since(c0);
  c0 = Clock::now();
  log_writer.close();
  files.close();
  recording.drain();  // the bundle's jobs; every record of the run is now acknowledged
  nlohmann::json bundle_info;
#ifdef NETREC_HAVE_BUNDLE_WRITER
  if (bundle) bundle_info = bundle->close();
#endif
  const double t_close = since(c0);  // the rest of the recording, and fdatasync of every file

  const double wall_s = since(wall0);
  const double sim_s = static_cast<double>(t_us) * 1e-6;
  nlohmann::json j = scorer.to_json();
  j["scenario"] = sc.meta.name;
  j["scenario_file"] = fs::path(sc.path).filename().string();
  j["seed"] = opt.seed;
  j["mode"] = "lockstep";
  j["sensors"] = pipeline->describe();
  j["sim_time_s"] = sim_s;
  j["stop_reason"] = stop_reason;
  j["interrupted"] = interrupted;
  j["controller_rate_hz"] = sc.hil.controller_rate_hz;
  j["controller_ticks"] = node.ticks();
  j["lcm_loss"] = {{"fraction", sc.faults.lcm_loss}, {"dropped", input_bus.dropped()}, {"passed", input_bus.passed()}};
  const auto ps = pipeline->stats();
  j["pipeline"] = {{"can_frames", ps.can_frames}, {"can_frames_suppressed", ps.can_frames_suppressed},
                   {"gnss_bytes", ps.gnss_bytes}, {"gnss_fixes", ps.gnss_fixes},
                   {"tension_samples", ps.tension_samples}, {"decode_errors", ps.decode_errors}};
  j["lcm_log"] = "run.lcmlog";
  j["lcm_events"] = recorder.events();
  j["files"] = files.manifest();
  if (!bundle_info.is_null()) j["bundle"] = bundle_info;
  j["snapshots"] = snaps.paths();
  j["wall_time_s"] = wall_s;
  j["real_time_factor"] = wall_s > 0 ? sim_s / wall_s : 0.0;
  j["time_breakdown_s"] = {{"physics", t_physics}, {"sensors", t_sensors}, {"controller", t_controller},
                           {"render", t_render}, {"io", t_io}, {"close", t_close}};
  // CPU time on the recording thread, beside the loop (not a share of its wall time).
  j["recording_thread_cpu_s"] = recording.busy_s();
  files.write_summary(j);
  return j;
}

}  // namespace netrec::runner
