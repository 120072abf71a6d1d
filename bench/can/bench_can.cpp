// CAN pipeline throughput: frames decoded + calibrated per second, against the physical limit
// of a 1 Mbit/s classic CAN bus (~8,700 8-byte frames/s with standard ids and stuffing).
// Run: build/bench/bench_can --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "netrec/can/candump.h"
#include "netrec/can/dbc.h"
#include "netrec/can/fw_bridge.h"
#include "netrec/fw/host_node.h"
#include "netrec/tension/frontend.h"
#include "netrec_sensor_node_dbc.h"

using namespace netrec;

namespace {

// One second of real node traffic (1000 tension + 250 angle + 10 heartbeat frames), from the
// firmware itself under a moving stimulus.
const std::vector<can::TimedFrame>& node_traffic() {
  static const std::vector<can::TimedFrame> frames = [] {
    fw::HostNode node{fw::NodeConfig{}};
    std::vector<can::TimedFrame> v;
    for (int ms = 1; ms <= 1000; ++ms) {
      node.set_bridge_mv_per_v(0.0123 + 0.15 * (ms % 100) / 100.0);
      node.set_encoder_angle_deg(0, 170.0 + ms % 20);
      node.set_encoder_angle_deg(1, 185.0 - ms % 10);
      node.advance_to(static_cast<uint64_t>(ms) * 1000);
      for (const auto& f : node.take_frames()) v.push_back(can::from_firmware(f));
    }
    return v;
  }();
  return frames;
}

void BM_FrontendDecodeCalibrateVector(benchmark::State& state) {
  tension::FrontendConfig cfg;
  cfg.calibration.coefficients = {-1.37, 111.2, 0.05};
  tension::TensionFrontend fe(cfg);
  const auto& frames = node_traffic();
  double sink = 0;
  for (auto _ : state) {
    for (const auto& f : frames) {
      fe.feed(f);
      if (fe.take_new_sample()) {
        fe.set_attitude(f.t_us, 0.01, -0.02, 1.0);
        sink += fe.sample(f.t_us).force_ned_n.z();
      }
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.size()));
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * frames.size()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrontendDecodeCalibrateVector);

void BM_DbcRuntimeDecode(benchmark::State& state) {
  std::string err;
  auto db = can::DbcDatabase::load(NETREC_SOURCE_DIR "/firmware/dbc/netrec_sensor_node.dbc", err);
  const auto& frames = node_traffic();
  std::vector<can::DecodedSignal> sig;
  const can::DbcMessage* m = nullptr;
  for (auto _ : state)
    for (const auto& f : frames) {
      db->decode(f.frame, m, sig);
      benchmark::DoNotOptimize(sig.data());
    }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.size()));
}
BENCHMARK(BM_DbcRuntimeDecode);

void BM_GeneratedUnpackTension(benchmark::State& state) {
  const auto& frames = node_traffic();
  fw::dbc::TensionSample m;
  for (auto _ : state)
    for (const auto& f : frames) {
      fw::dbc::unpack(f.frame.data.data(), f.frame.len, m);
      benchmark::DoNotOptimize(m);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.size()));
}
BENCHMARK(BM_GeneratedUnpackTension);

void BM_CandumpParseTruckLog(benchmark::State& state) {
  const char* d = std::getenv("NETREC_TEST_DATA");
  const std::string path = std::string(d ? d : NETREC_SOURCE_DIR "/../shared/data") +
                           "/candump/remora_candump-2021-07-21_engine-on-big-truck.log";
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.empty()) {
    state.SkipWithError(("missing " + path).c_str());
    return;
  }
  uint64_t n = 0;
  for (auto _ : state) {
    can::CandumpParser p([&](const can::TimedFrame&, uint64_t) { ++n; }, nullptr);
    p.feed(text);
    p.finish();
  }
  state.SetItemsProcessed(static_cast<int64_t>(n));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_CandumpParseTruckLog);

void BM_HostNodeFirmwareOneSecond(benchmark::State& state) {
  // The firmware itself in lockstep: how much faster than real time the HIL node runs.
  for (auto _ : state) {
    fw::HostNode node{fw::NodeConfig{}};
    node.set_encoder_angle_deg(0, 180);
    node.set_encoder_angle_deg(1, 180);
    for (int ms = 1; ms <= 1000; ++ms) {
      node.set_bridge_code(ms * 100);
      node.advance_to(static_cast<uint64_t>(ms) * 1000);
      benchmark::DoNotOptimize(node.take_frames());
    }
  }
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HostNodeFirmwareOneSecond);

}  // namespace

BENCHMARK_MAIN();
