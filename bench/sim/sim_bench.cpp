// netrec-sim-bench: lockstep real-time factor of the paper's catch scenario (two multirotors,
// wires, cloth net, hooked aircraft, sensor models emitting bytes) at a fixed physics rate, and
// how it scales with the net resolution. The multirotors are flown by the test fixture of
// tests/sim/catch_fixture.h at 100 Hz; sensor output is drained every controller step.
//
//   netrec-sim-bench                         # 11x7 net, 1 kHz, 30 s scenario
//   netrec-sim-bench --nets 7x5,11x7,15x9,21x13 --rates 1000,2000 --json
//   netrec-sim-bench --convergence --nets 11x7,21x13 --rates 1000,2000   # run each catch until
//       the swing settles and print the convergence figures (peak tension raw / after the load
//       cell's anti-alias path, impulse, steady vertical tension; docs/PERFORMANCE.md)
//   netrec-sim-bench --convergence --nets 11x7,21x13 --hysteresis-loss 0.5 --seeds 1,2,3
//       # the same with the knotted twine's hysteresis switched on, over seeds
//   netrec-sim-bench --convergence --nets 21x13 --perturb-m 0,1e-9,1e-6,1e-3
//       # the same catch with the aircraft's start moved sideways by each offset: how much a
//       # perturbation far below any resolution moves the peak (the arrest vs the later snaps)
//   netrec-sim-bench --convergence --nets 11x7,21x13 --set hooks.snag_spacing_m=0
//       # any simulator key of the scenario files (docs/SIMULATOR.md), here the hooks-only model
//   netrec-sim-bench --paced 1 --duration 20    # real-time pacing: overruns, jitter
// Figures are CPU time of this process (getrusage), so other load on the machine inflates them
// less than wall time would; both are printed.
#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "catch_fixture.h"
#include "catch_metrics.h"
#include "netrec/cli/cli.h"
#include "netrec/scenario/cli_options.h"
#include "netrec/sim/pacer.h"
#include "netrec/sim/world.h"

namespace {

double cpu_s() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) + 1e-6 * static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}

struct Result {
  int nx, ny;
  double rate_hz, sim_s, cpu_s, wall_s;
  std::string outcome;
  int hooks;
  std::size_t sensor_bytes;
};

Result run(netrec::sim::SimConfig cfg, int nx, int ny, double rate_hz, double sim_s, bool rigid, double hysteresis_loss) {
  if (hysteresis_loss >= 0) cfg.net.material.hysteresis_loss = hysteresis_loss;
  cfg.net.nodes_across = nx;
  cfg.net.nodes_down = ny;
  cfg.net.model = rigid ? netrec::sim::NetModel::kRigid : netrec::sim::NetModel::kSoft;
  cfg.world.physics_rate_hz = rate_hz;
  cfg.sensors.gnss.format = netrec::sim::GnssOutputFormat::kBoth;
  netrec::sim::World w(cfg, 1);
  netrec::sim::test::TestFormationController ctl(cfg);
  std::size_t bytes = 0;
  const double c0 = cpu_s();
  const auto w0 = std::chrono::steady_clock::now();
  while (w.time_s() < sim_s - 1e-9) {
    ctl.update(w);
    w.step(0.01);
    const auto b = w.take_sensor_output();
    bytes += 3 * b.adc.size() + 4 * b.spi.size();
    for (const auto& g : b.gnss) bytes += g.bytes.size();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return {nx, ny, rate_hz, sim_s, cpu_s() - c0, wall, to_string(w.truth().state), w.truth().hooks_engaged, bytes};
}

// Convergence: each (net, rate) catch until the swing settles, with the metered figures.
nlohmann::json run_convergence(netrec::sim::SimConfig cfg, int nx, int ny, double rate_hz, const std::string& trace_path,
                               std::uint64_t seed, double hysteresis_loss, double perturb_m) {
  cfg.aircraft.start_ned_m[1] += perturb_m;  // sideways, across the runway
  if (hysteresis_loss >= 0) cfg.net.material.hysteresis_loss = hysteresis_loss;
  cfg.net.nodes_across = nx;
  cfg.net.nodes_down = ny;
  cfg.world.physics_rate_hz = rate_hz;
  const double c0 = cpu_s();
  std::FILE* trace = nullptr;
  if (!trace_path.empty()) {
    const std::string path = trace_path + "-" + std::to_string(nx) + "x" + std::to_string(ny) + "-" +
                             std::to_string(static_cast<int>(rate_hz)) + "-s" + std::to_string(seed) +
                             (perturb_m != 0.0 ? "-dy" + std::to_string(perturb_m) : std::string()) + ".csv";
    trace = std::fopen(path.c_str(), "w");
    if (trace == nullptr) throw std::runtime_error("cannot write " + path);
    std::fprintf(trace, "t_s,tension0_n,tension1_n,fz0_n,fz1_n,aircraft_vx_mps,aircraft_vz_mps,net_vx_mps,mr0_x_m,mr0_z_m,"
                        "mr1_x_m,mr1_z_m,hooks,aircraft_x_m,aircraft_z_m,aircraft_pitch_deg\n");
  }
  auto on_step = [trace](const netrec::sim::World& w) {
    if (trace == nullptr) return;
    const auto& t = w.truth();
    const auto& q = t.aircraft.attitude_q_wxyz;
    const double pitch_deg = std::asin(std::clamp(2.0 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0)) * 180.0 / M_PI;
    std::fprintf(trace, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.4f,%.4f,%.2f\n", t.t_s, t.wires[0].tension_n,
                 t.wires[1].tension_n, t.wires[0].force_ned_n[2], t.wires[1].force_ned_n[2], t.aircraft.velocity_ned_mps[0],
                 t.aircraft.velocity_ned_mps[2], t.net_velocity_ned_mps[0], t.multirotors[0].position_ned_m[0],
                 t.multirotors[0].position_ned_m[2], t.multirotors[1].position_ned_m[0], t.multirotors[1].position_ned_m[2],
                 t.hooks_engaged, t.aircraft.position_ned_m[0], t.aircraft.position_ned_m[2], pitch_deg);
  };
  const auto m = netrec::sim::test::fly_metered_catch(cfg, seed, 90.0, on_step);
  if (trace != nullptr) std::fclose(trace);
  const double cpu = cpu_s() - c0;
  return {{"net", std::to_string(nx) + "x" + std::to_string(ny)}, {"rate_hz", rate_hz}, {"seed", seed},
          {"hysteresis_loss", cfg.net.material.hysteresis_loss}, {"caught", m.caught},
          {"peak_tension_n", {m.peak_tension_n[0], m.peak_tension_n[1]}},
          {"peak_tension_filtered_n", {m.peak_tension_filtered_n[0], m.peak_tension_filtered_n[1]}},
          {"perturb_m", perturb_m},
          {"arrest_peak_tension_n", {m.arrest_peak_tension_n[0], m.arrest_peak_tension_n[1]}},
          {"arrest_peak_tension_filtered_n", {m.arrest_peak_tension_filtered_n[0], m.arrest_peak_tension_filtered_n[1]}},
          {"arrest_end_s", m.arrest_end_s},
          {"net_impulse_ns", m.net_impulse_ns}, {"model_impulse_ns", m.model_impulse_ns}, {"impact_dt_s", m.impact_dt_s},
          {"taut_reach_m", m.taut_reach_m},
          {"steady_vertical_n", {m.steady_vertical_n[0], m.steady_vertical_n[1]}}, {"settled", m.settled},
          {"settled_t_s", m.settled_t_s}, {"sim_s", m.sim_s}, {"cpu_s", cpu}, {"rtf_cpu", m.sim_s / cpu}};
}

// Real-time mode: the same loop paced to the wall clock, one controller step (10 ms) per period.
int run_paced(const netrec::sim::SimConfig& cfg, double speed, double sim_s, bool json) {
  netrec::sim::World w(cfg, 1);
  netrec::sim::test::TestFormationController ctl(cfg);
  netrec::sim::SteadyClock clock;
  netrec::sim::Pacer pacer(clock, 0.01, speed);
  while (w.time_s() < sim_s - 1e-9) {
    pacer.wait_next();
    ctl.update(w);
    w.step(0.01);
    (void)w.take_sensor_output();
  }
  const auto s = pacer.stats();
  if (json) {
    std::printf("%s\n", nlohmann::json{{"speed", speed}, {"iterations", s.iterations}, {"overruns", s.overruns},
                                        {"late_mean_us", s.mean_late_s * 1e6}, {"late_p99_us", s.p99_late_s * 1e6},
                                        {"late_max_us", s.max_late_s * 1e6}, {"work_max_us", s.max_work_s * 1e6},
                                        {"real_time_factor", s.real_time_factor}}.dump(2).c_str());
  } else {
    std::printf("paced x%.1f: %llu periods of 10 ms, %llu overruns, late mean %.0f us p99 %.0f us max %.0f us, "
                "longest step %.0f us, achieved %.3fx\n",
                speed, static_cast<unsigned long long>(s.iterations), static_cast<unsigned long long>(s.overruns),
                s.mean_late_s * 1e6, s.p99_late_s * 1e6, s.max_late_s * 1e6, s.max_work_s * 1e6, s.real_time_factor);
  }
  return 0;
}

std::vector<std::pair<int, int>> parse_nets(const std::string& s) {
  std::vector<std::pair<int, int>> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int a = 0, b = 0;
    if (std::sscanf(item.c_str(), "%dx%d", &a, &b) != 2 || a < 3 || b < 3) throw CLI::ValidationError("--nets", "bad net size '" + item + "' (want e.g. 11x7)");
    out.emplace_back(a, b);
  }
  return out;
}


// The bench flies the simulator alone: a --set outside its tables (a controller or scenario key)
// would be ignored, so it is an error.
void reject_non_sim_keys(const toml::table& root) {
  const auto& tables = netrec::sim::kSimConfigTables;
  for (const auto& [key, node] : root) {
    (void)node;
    const std::string k(key.str());
    if (std::find(tables.begin(), tables.end(), k) != tables.end()) continue;
    std::string known;
    for (const char* t : tables) known += std::string(known.empty() ? "" : ", ") + "[" + t + "]";
    throw netrec::scenario::ConfigError("--set " + k + ".*: not a simulator key (the bench reads " + known + ")");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Lockstep real-time factor of the simulated catch (paper scenario, test-fixture controller)"};
  std::string nets = "11x7";
  std::vector<double> rates{1000};
  double sim_s = 30;
  bool json = false, rigid = false, convergence = false;
  std::string trace;
  app.add_option("--nets", nets, "comma-separated net resolutions, nodes across x down")->capture_default_str();
  app.add_option("--rates", rates, "physics rates to try, Hz")->delimiter(',')->check(CLI::Range(100.0, 20000.0))->capture_default_str();
  app.add_flag("--convergence", convergence, "run each catch until the swing settles and print the convergence figures");
  std::vector<std::uint64_t> seeds{1};
  app.add_option("--seeds", seeds, "with --convergence: seeds to run each catch with")->delimiter(',')->capture_default_str();
  double hysteresis_loss = -1;
  app.add_option("--hysteresis-loss", hysteresis_loss, "net.material.hysteresis_loss instead of the default (the "
                                                       "sensitivity table of docs/SIMULATOR.md)")
      ->check(CLI::Range(0.0, 0.6));
  std::vector<double> perturb{0.0};
  app.add_option("--perturb-m", perturb, "with --convergence: run each catch once per sideways offset of the "
                                         "aircraft's start, m")
      ->delimiter(',')->check(CLI::Range(-1.0, 1.0))->capture_default_str();
  app.add_option("--trace", trace, "with --convergence: write every physics step's wire tensions and body states "
                                   "to PREFIX-NETxNET-RATE.csv");
  app.add_option("--duration", sim_s, "simulated seconds (the catch happens at ~12 s)")->check(CLI::Range(1.0, 3600.0))->capture_default_str();
  app.add_flag("--rigid", rigid, "rigid-plate net instead of the cloth");
  app.add_flag("--json", json, "print the results as JSON on stdout");
  double paced = 0;
  app.add_option("--paced", paced, "instead: run paced to the wall clock at this speed (1 = real time) and print "
                                   "the pacing statistics")->check(CLI::Range(0.01, 1000.0));
  netrec::scenario::ConfigOptions co;  // --set / --print-config over the paper's defaults
  netrec::scenario::add_options(app, co);
  NETREC_CLI_PARSE(app, argc, argv);
  netrec::sim::SimConfig base;
  try {
    const netrec::scenario::Effective eff = netrec::scenario::load("", co.sets);
    reject_non_sim_keys(eff.root);
    if (co.print_config) return netrec::scenario::print(eff);
    base = eff.read(netrec::sim::parse_sim_config);
  } catch (const netrec::scenario::ConfigError& e) {
    std::fprintf(stderr, "netrec-sim-bench: %s\n", e.what());
    return 2;
  }
  if (paced > 0) return run_paced(base, paced, sim_s, json);
  std::vector<std::pair<int, int>> net_list;
  try {
    net_list = parse_nets(nets);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  nlohmann::json out = nlohmann::json::array();
  if (convergence) {
    if (!json)
      std::printf("%-7s %6s %4s %8s %17s %17s %17s %6s %9s %9s %7s %17s %8s %8s\n", "net", "rate", "seed", "dy [m]", "peak raw [N]",
                  "peak filt. [N]", "arrest raw [N]", "end", "J [N s]", "dt [s]", "reach", "steady z [N]", "settled", "cpu RTF");
    for (const auto& [nx, ny] : net_list)
      for (double r : rates)
        for (std::uint64_t seed : seeds)
          for (double dy : perturb) {
            std::fprintf(stderr, "running %dx%d at %.0f Hz, seed %llu, offset %g m, until settled ...\n", nx, ny, r,
                         static_cast<unsigned long long>(seed), dy);
            const nlohmann::json c = run_convergence(base, nx, ny, r, trace, seed, hysteresis_loss, dy);
            out.push_back(c);
            if (!json)
              std::printf("%-7s %6.0f %4llu %8.1e %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %6.3f %9.3f %9.3f %7.3f %8.3f %8.3f %5s@%.0fs %7.1fx\n",
                          c["net"].get<std::string>().c_str(), r, static_cast<unsigned long long>(seed), dy, c["peak_tension_n"][0].get<double>(),
                          c["peak_tension_n"][1].get<double>(), c["peak_tension_filtered_n"][0].get<double>(),
                          c["peak_tension_filtered_n"][1].get<double>(), c["arrest_peak_tension_n"][0].get<double>(),
                          c["arrest_peak_tension_n"][1].get<double>(), c["arrest_end_s"].get<double>(), c["net_impulse_ns"].get<double>(),
                          c["impact_dt_s"].get<double>(), c["taut_reach_m"].get<double>(), c["steady_vertical_n"][0].get<double>(),
                          c["steady_vertical_n"][1].get<double>(), c["settled"].get<bool>() ? "yes" : "no",
                          c["settled_t_s"].get<double>(), c["rtf_cpu"].get<double>());
          }
    if (json) std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  if (!json) std::printf("%-7s %7s %9s %9s %10s %10s  %s\n", "net", "rate", "cpu RTF", "wall RTF", "us/step", "bytes", "outcome");
  for (const auto& [nx, ny] : net_list)
    for (double rate_hz : rates) {
      std::fprintf(stderr, "running %dx%d at %.0f Hz ...\n", nx, ny, rate_hz);
      const Result r = run(base, nx, ny, rate_hz, sim_s, rigid, hysteresis_loss);
      const double steps = r.sim_s * r.rate_hz;
      if (json) {
        out.push_back({{"net", std::to_string(nx) + "x" + std::to_string(ny)}, {"rate_hz", rate_hz},
                       {"sim_s", r.sim_s}, {"cpu_s", r.cpu_s}, {"wall_s", r.wall_s}, {"rtf_cpu", r.sim_s / r.cpu_s},
                       {"rtf_wall", r.sim_s / r.wall_s}, {"us_per_step_cpu", r.cpu_s / steps * 1e6},
                       {"sensor_bytes", r.sensor_bytes}, {"outcome", r.outcome}, {"hooks", r.hooks}});
      } else {
        std::printf("%-7s %7.0f %8.1fx %8.1fx %10.2f %10zu  %s (%d hooks)\n",
                    (std::to_string(nx) + "x" + std::to_string(ny)).c_str(), rate_hz, r.sim_s / r.cpu_s,
                    r.sim_s / r.wall_s, r.cpu_s / steps * 1e6, r.sensor_bytes, r.outcome.c_str(), r.hooks);
      }
    }
  if (json) std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
