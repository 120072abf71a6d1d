// Lockstep real-time factor of the whole HIL loop (Bullet world 1 kHz, sensor models, firmware
// host nodes, CAN, tension drivers, GNSS feed, controller 100 Hz, recorder) on paper-nominal.
//   build/bench/bench_hil_lockstep [SCENARIO] [RUNS]
// Prints per run: sim time, wall time, real-time factor and where the time went (wall s; the
// recording thread's CPU s beside the loop, netrec/lcmlog/write_behind.h).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "netrec/runner/lockstep.h"
#include "netrec/runner/scenario.h"

int main(int argc, char** argv) {
  const std::string scen = argc > 1 ? argv[1] : std::string(NETREC_SOURCE_DIR) + "/hil/scenarios/paper-nominal.toml";
  const int runs = argc > 2 ? std::atoi(argv[2]) : 3;
  const auto dir = std::filesystem::temp_directory_path() / ("netrec_bench_hil_" + std::to_string(::getpid()));
  const auto sc = netrec::runner::load_scenario(scen);
  double sum_rtf = 0;
  std::printf("%-4s %9s %9s %7s %9s %9s %9s %9s %9s %9s\n", "seed", "sim_s", "wall_s", "rtf", "physics", "sensors", "control", "io",
              "close", "rec_cpu");
  for (int i = 1; i <= runs; ++i) {
    netrec::runner::RunOptions o;
    o.out_dir = dir.string();
    o.seed = static_cast<uint64_t>(i);
    o.snapshots = false;
    o.progress = false;
    const auto j = netrec::runner::run_lockstep(sc, o);
    const auto& b = j["time_breakdown_s"];
    std::printf("%-4d %9.2f %9.3f %7.1f %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f\n", i, j["sim_time_s"].get<double>(),
                j["wall_time_s"].get<double>(), j["real_time_factor"].get<double>(), b["physics"].get<double>(),
                b["sensors"].get<double>(), b["controller"].get<double>(), b["io"].get<double>(), b["close"].get<double>(),
                j["recording_thread_cpu_s"].get<double>());
    sum_rtf += j["real_time_factor"].get<double>();
  }
  std::printf("mean real-time factor over %d runs: %.1fx\n", runs, sum_rtf / runs);
  std::filesystem::remove_all(dir);
  return 0;
}
