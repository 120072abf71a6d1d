// Full bus load through a real kernel (label vm, under scripts/vcan-vm): four firmware host-build
// sensor nodes (ids 1..4, 2000 tension + 250 angle + 10 heartbeat frames/s each = 9,040 frames/s,
// at least the ~8,700 8-byte frames/s a 1 Mbit/s classic bus carries) send on vcan0 in real time
// for NETREC_VM_BUSLOAD_S seconds (default 60), while
//   - the tension driver (SocketCAN backend -> TensionFrontend, one per node) consumes them here,
//   - the recorder (`netrec-bench monitor socketcan://vcan0 --record`, a separate process: the
//     SocketCAN backend -> candump writer) records them and gets SIGTERM half way through.
// Asserts: nothing lost or reordered by our side (received + kernel-reported drops = sent, and
// the received frames are the sent ones in order); the recorder's file is complete after the
// SIGTERM (every line parses, none torn, every frame it acknowledged is in it, in order).
// Kernel drops are reported separately (SO_RXQ_OVFL); the receive buffers are raised.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "netrec/can/candump.h"
#include "netrec/can/fw_bridge.h"
#include "netrec/can/open.h"
#include "netrec/fw/decimator.h"
#include "netrec/fw/host_node.h"
#include "netrec/tension/frontend.h"

namespace can = netrec::can;
namespace fs = std::filesystem;

namespace {

int64_t mono_us() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

double run_seconds() {
  const char* e = std::getenv("NETREC_VM_BUSLOAD_S");
  return e ? std::atof(e) : 60.0;
}

constexpr int kNodes = 4;

// Frames the kernel dropped before any socket saw them: the per-CPU input backlog overflowed
// (netif_rx beyond net.core.netdev_max_backlog; 2nd column of /proc/net/softnet_stat, hex).
uint64_t backlog_drops() {
  std::ifstream in("/proc/net/softnet_stat");
  uint64_t sum = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string processed, dropped;
    if (ls >> processed >> dropped) sum += std::stoull(dropped, nullptr, 16);
  }
  return sum;
}

// Like SO_RCVBUF, the input backlog is a kernel knob a bench PC sets for a busy bus; catch-up
// bursts of the real-time sender (when the guest is starved) exceed the default 1000.
void raise_backlog() {
  std::ofstream f("/proc/sys/net/core/netdev_max_backlog");
  if (f) f << 100000;
}

struct SendResult {
  std::vector<can::Frame> sent;
  uint64_t retries = 0, failures = 0;
  double wall_s = 0, max_lag_ms = 0;
};

// Real-time sender: every 1 ms the nodes run up to the current time and their frames go out in
// time order. Stimulus: a slow ramp of bridge codes per node and fixed encoder angles.
void send_loop(double seconds, SendResult& r, std::atomic<bool>& half, std::atomic<bool>& go) {
  std::string err;
  auto tx = can::open_transport("socketcan://vcan0", err);
  ASSERT_TRUE(tx) << err;
  std::vector<std::unique_ptr<netrec::fw::HostNode>> nodes;
  for (int n = 1; n <= kNodes; ++n) {
    netrec::fw::NodeConfig c;
    c.node_id = static_cast<uint8_t>(n);
    c.decimation = 1;  // 2000 tension frames/s per node
    nodes.push_back(std::make_unique<netrec::fw::HostNode>(c));
    nodes.back()->set_encoder_angle_deg(0, 170.0 + n);
    nodes.back()->set_encoder_angle_deg(1, 190.0 - n);
  }
  r.sent.reserve(static_cast<size_t>(seconds * 9100) + 1000);
  while (!go) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const int64_t t0 = mono_us();
  const auto end_us = static_cast<uint64_t>(seconds * 1e6);
  uint64_t node_t = 0;
  std::vector<netrec::fw::TimedCanFrame> batch;
  while (node_t < end_us) {
    const int64_t now = mono_us() - t0;
    const uint64_t target = std::min<uint64_t>(end_us, static_cast<uint64_t>(now));
    if (target <= node_t) {
      timespec ts{0, 200000};
      nanosleep(&ts, nullptr);
      continue;
    }
    r.max_lag_ms = std::max(r.max_lag_ms, static_cast<double>(now - static_cast<int64_t>(node_t)) / 1000.0);
    node_t = target;
    batch.clear();
    for (int n = 0; n < kNodes; ++n) {
      // Ramp 0..~2 mV/V over 10 s, distinct per node, so decoded values are checkable.
      const int32_t code = static_cast<int32_t>((node_t / 10) % 2000000) + 1000 * n;
      nodes[n]->set_bridge_code(code);
      nodes[n]->advance_to(node_t);
      for (auto& f : nodes[n]->take_frames()) batch.push_back(f);
    }
    std::stable_sort(batch.begin(), batch.end(), [](const auto& a, const auto& b) { return a.t_us < b.t_us; });
    for (const auto& f : batch) {
      const can::TimedFrame tf = can::from_firmware(f);
      for (int attempt = 0;; ++attempt) {
        const can::Status s = tx->send(tf);
        if (s.ok()) {
          r.sent.push_back(tf.frame);
          break;
        }
        if (attempt > 1000) {
          ++r.failures;
          break;
        }
        ++r.retries;  // ENOBUFS: the tx queue is full, wait for it
        timespec ts{0, 50000};
        nanosleep(&ts, nullptr);
      }
    }
    if (node_t >= end_us / 2) half = true;
  }
  r.wall_s = static_cast<double>(mono_us() - t0) * 1e-6;
}

struct Consumer {
  std::vector<can::Frame> received;
  uint64_t kernel_drops = 0;
  uint64_t decoded = 0, lost_by_sequence = 0;
  std::vector<std::pair<uint8_t, int32_t>> bad_values;
};

void consume(std::atomic<bool>& stop, std::atomic<bool>& ready, Consumer& c) {
  std::string err;
  auto rx = can::open_transport("socketcan://vcan0?rcvbuf=16777216", err);
  ASSERT_TRUE(rx) << err;
  std::vector<std::unique_ptr<netrec::tension::TensionFrontend>> fe;
  for (int n = 1; n <= kNodes; ++n) {
    netrec::tension::FrontendConfig cfg;
    cfg.node_id = static_cast<uint8_t>(n);
    cfg.calibration.coefficients = {0.0, 111.2};
    fe.push_back(std::make_unique<netrec::tension::TensionFrontend>(cfg));
  }
  c.received.reserve(600000);
  std::vector<uint64_t> per_node(kNodes, 0);
  ready = true;
  can::TimedFrame f;
  int idle = 0;
  while (!(stop && idle > 5)) {
    if (!rx->receive(f, 100).ok()) {
      ++idle;
      continue;
    }
    idle = 0;
    c.received.push_back(f.frame);
    const int node = static_cast<int>(f.frame.id & 0xF);
    if (node >= 1 && node <= kNodes && fe[node - 1]->feed(f) && fe[node - 1]->take_new_sample()) {
      // The node's FIR starts from an empty history: skip its first outputs (filter settling).
      if (++per_node[node - 1] <= netrec::fw::Decimator::kTaps) continue;
      ++c.decoded;
      const auto w = fe[node - 1]->sample(f.t_us);
      const double code = w.mv_per_v / 1000.0 * 128 * 8388608.0;
      // Codes are ramps offset by 1000 per node: the decoded value must be on this node's ramp.
      const int32_t k = static_cast<int32_t>(std::lround(code)) - 1000 * (node - 1);
      if ((k < 0 || k > 2000000) && c.bad_values.size() < 10) c.bad_values.emplace_back(node, k);
    }
  }
  c.kernel_drops = rx->counters().drops;
  for (const auto& e : fe) c.lost_by_sequence += e->counters().tension_lost;
}

// Checks that `got` is `sent` with exactly `drops` frames missing and nothing reordered or
// altered; returns a description of the first problem or "".
std::string subsequence_check(const std::vector<can::Frame>& sent, size_t from, const std::vector<can::Frame>& got,
                              uint64_t drops, size_t* consumed = nullptr) {
  size_t i = from, missing = 0;
  for (size_t k = 0; k < got.size(); ++k) {
    while (i < sent.size() && !(sent[i] == got[k])) {
      ++i;
      ++missing;
      if (missing > drops) {
        std::ostringstream o;
        o << "received frame " << k << " (id " << std::hex << got[k].id << std::dec << ") is out of order or "
          << "altered: more than the " << drops << " kernel drops skipped in the sent sequence";
        return o.str();
      }
    }
    if (i == sent.size()) return "received frame " + std::to_string(k) + " was never sent";
    ++i;
  }
  if (consumed) *consumed = i - from;
  return "";
}

TEST(BusLoad, FullRateForAMinuteNothingLostByUsAndRecorderCompleteAfterSigterm) {
  const double secs = run_seconds();
  const fs::path dir = fs::path("/tmp") / ("vm_busload_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string rec_log = (dir / "rec.log").string(), rec_json = (dir / "rec.json").string();
  const char* bin = std::getenv("NETREC_BIN");
  ASSERT_TRUE(bin) << "NETREC_BIN (the folder of netrec-bench) not set";
  const std::string bench = std::string(bin) + "/netrec-bench";
  ASSERT_TRUE(fs::exists(bench)) << bench;

  raise_backlog();
  const uint64_t backlog0 = backlog_drops();
  // The recorder process.
  const pid_t rec = fork();
  ASSERT_GE(rec, 0);
  if (rec == 0) {
    freopen(rec_json.c_str(), "w", stdout);
    freopen((dir / "rec.err").c_str(), "w", stderr);
    execl(bench.c_str(), bench.c_str(), "monitor", "socketcan://vcan0?rcvbuf=16777216", "--record", rec_log.c_str(),
          "--iface", "vcan0", "--json", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::atomic<bool> stop{false}, ready{false}, half{false}, go{false};
  Consumer c;
  std::thread cons([&] { consume(stop, ready, c); });
  while (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // Wait until the recorder has its socket (its log file exists once it is open).
  for (int i = 0; i < 300 && !fs::exists(rec_log); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(fs::exists(rec_log)) << "recorder did not start; see " << (dir / "rec.err");
  SendResult s;
  std::thread snd([&] { send_loop(secs, s, half, go); });
  go = true;
  while (!half) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(0, kill(rec, SIGTERM));
  int st = 0;
  ASSERT_EQ(rec, waitpid(rec, &st, 0));
  snd.join();
  stop = true;
  cons.join();
  const uint64_t backlog = backlog_drops() - backlog0;

  // ---- the sender ----
  const double rate = static_cast<double>(s.sent.size()) / secs;
  std::printf("busload: %zu frames in %.1f s of bus time (%.0f frames/s), wall %.1f s, max lag %.1f ms, "
              "%llu ENOBUFS retries\n",
              s.sent.size(), secs, rate, s.wall_s, s.max_lag_ms, static_cast<unsigned long long>(s.retries));
  EXPECT_EQ(s.failures, 0u);
  EXPECT_GE(rate, 8700.0) << "the nodes must fill a 1 Mbit/s bus";

  // ---- the tension driver ----
  std::printf("busload: tension driver received %zu, kernel drops: socket %llu + input backlog %llu; "
              "decoded %llu tension samples\n",
              c.received.size(), static_cast<unsigned long long>(c.kernel_drops),
              static_cast<unsigned long long>(backlog), static_cast<unsigned long long>(c.decoded));
  // Backlog drops happen before the frame is delivered to any socket: each one is missing for
  // every receiver. Our side must account for everything else.
  const uint64_t kernel = c.kernel_drops + backlog;
  EXPECT_EQ(c.received.size() + kernel, s.sent.size()) << "frames lost by our side";
  EXPECT_EQ(subsequence_check(s.sent, 0, c.received, kernel), "");
  EXPECT_LE(c.lost_by_sequence, kernel) << "sequence gaps beyond the kernel's drops";
  EXPECT_TRUE(c.bad_values.empty()) << "decoded tension off the sent ramp, node " << int(c.bad_values[0].first);

  // ---- the recorder, SIGTERMed half way ----
  ASSERT_TRUE(WIFEXITED(st)) << "recorder died of signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  EXPECT_EQ(WEXITSTATUS(st), 0);
  std::ifstream jf(rec_json);
  std::stringstream js;
  js << jf.rdbuf();
  nlohmann::json rj;
  ASSERT_NO_THROW(rj = nlohmann::json::parse(js.str())) << js.str();
  const uint64_t acknowledged = rj["recorded"]["frames"].get<uint64_t>();
  const uint64_t rec_drops = rj["transport"]["drops"].get<uint64_t>();
  can::CandumpFile cf;
  std::string err;
  ASSERT_TRUE(can::read_candump_file(rec_log, cf, err)) << err;
  std::printf("busload: recorder wrote %zu frames (acknowledged %llu, kernel drops %llu) before SIGTERM\n",
              cf.frames.size(), static_cast<unsigned long long>(acknowledged), static_cast<unsigned long long>(rec_drops));
  EXPECT_TRUE(cf.errors.empty()) << "line " << cf.errors.front().line << ": " << cf.errors.front().reason;
  EXPECT_FALSE(cf.truncated) << "the last line is torn";
  EXPECT_EQ(cf.frames.size(), acknowledged) << "every frame the recorder acknowledged is in its file";
  // It ran until half time (a starved recorder may be some seconds behind when it is stopped).
  EXPECT_GT(cf.frames.size(), static_cast<size_t>(rate * secs * 0.25)) << "the recorder ran until half time";
  EXPECT_LT(cf.frames.size(), s.sent.size()) << "and stopped there";
  std::vector<can::Frame> rf;
  for (const auto& t : cf.frames) rf.push_back(t.frame);
  ASSERT_FALSE(rf.empty());
  EXPECT_EQ(subsequence_check(s.sent, 0, rf, rec_drops + backlog), "");
  fs::remove_all(dir);
}

}  // namespace
