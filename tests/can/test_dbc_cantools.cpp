// Independent reference: PyPI cantools decodes >= 10,000 randomized frames exactly as our
// runtime DBC codec (and, for the sensor-node DBC, as the generated firmware codec).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "netrec/can/candump.h"
#include "netrec/can/dbc.h"
#include "netrec_sensor_node_dbc.h"

using namespace netrec::can;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> run_cantools(const std::string& dbc, const std::string& log) {
  const char* py = std::getenv("NETREC_PYTHON");
  const std::string cmd = std::string(py) + " " NETREC_SOURCE_DIR "/tests/can/cantools_decode.py " + dbc + " " + log;
  std::vector<std::string> lines;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return lines;
  std::string cur;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0)
    for (size_t i = 0; i < n; ++i) {
      if (buf[i] == '\n') {
        lines.push_back(cur);
        cur.clear();
      } else {
        cur += buf[i];
      }
    }
  EXPECT_EQ(pclose(p), 0) << cmd;
  return lines;
}

bool python_ok() {
  const char* py = std::getenv("NETREC_PYTHON");
  if (!py || !fs::exists(py)) return false;
  return std::system((std::string(py) + " -c 'import cantools' >/dev/null 2>&1").c_str()) == 0;
}

// Random frames of the DBC's messages (full DLC, random bits; mux set to a defined value).
std::vector<TimedFrame> random_frames(const DbcDatabase& db, size_t n, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<TimedFrame> v;
  for (size_t i = 0; i < n; ++i) {
    const DbcMessage& m = db.messages()[i % db.messages().size()];
    TimedFrame tf;
    tf.t_us = static_cast<int64_t>(1000000 + i * 100);
    tf.iface = "can0";
    tf.frame.id = m.id;
    tf.frame.extended = m.extended;
    tf.frame.len = m.dlc;
    for (int k = 0; k < m.dlc; ++k) tf.frame.data[k] = static_cast<uint8_t>(rng());
    for (const auto& s : m.signals)
      if (s.is_multiplexer) {
        std::vector<uint32_t> values;
        for (const auto& t : m.signals)
          if (t.multiplexer_value) values.push_back(*t.multiplexer_value);
        if (!values.empty()) dbc_insert_raw(tf.frame.data.data(), tf.frame.len, s, values[rng() % values.size()]);
      }
    v.push_back(tf);
  }
  return v;
}

void compare(const std::string& dbc_path, size_t n, uint32_t seed, bool check_generated) {
  std::string err;
  auto db = DbcDatabase::load(dbc_path, err);
  ASSERT_TRUE(db) << err;
  const auto frames = random_frames(*db, n, seed);
  const fs::path log = fs::temp_directory_path() / ("netrec_cantools_" + std::to_string(::getpid()) + "_" +
                                                    std::to_string(seed) + ".log");
  {
    std::ofstream out(log);
    for (const auto& f : frames) out << format_candump_line(f) << "\n";
  }
  const auto ref = run_cantools(dbc_path, log.string());
  fs::remove(log);
  ASSERT_EQ(ref.size(), frames.size());
  size_t signals_compared = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto j = nlohmann::json::parse(ref[i]);
    ASSERT_FALSE(j.contains("error")) << "frame " << i << ": cantools: " << j["error"];
    const DbcMessage* msg = nullptr;
    std::vector<DecodedSignal> sig;
    ASSERT_TRUE(db->decode(frames[i].frame, msg, sig)) << i;
    ASSERT_EQ(j["name"].get<std::string>(), msg->name);
    ASSERT_EQ(j["raw"].size(), sig.size()) << "frame " << i << " " << msg->name << ": " << ref[i];
    for (const auto& s : sig) {
      ASSERT_TRUE(j["raw"].contains(s.name)) << s.name;
      const auto& r = j["raw"][s.name];
      if (r.is_number_unsigned())
        EXPECT_EQ(r.get<uint64_t>(), s.raw_bits) << msg->name << "." << s.name;
      else
        EXPECT_EQ(r.get<int64_t>(), s.raw) << msg->name << "." << s.name << " frame " << i;
      const auto& p = j["phys"][s.name];
      if (p.is_number_float() || s.raw_bits < (1ull << 53))
        EXPECT_EQ(p.get<double>(), s.value) << msg->name << "." << s.name << " frame " << i;  // bit-exact
      else
        EXPECT_EQ(p.get<uint64_t>(), s.raw_bits);  // 64-bit integers: exact as integers
      ++signals_compared;
    }
    if (check_generated) {
      // The generated (firmware) codec gives the same raw values as both.
      namespace g = netrec::fw::dbc;
      const uint8_t* d = frames[i].frame.data.data();
      auto raw = [&](const char* name) { return j["raw"][name].get<int64_t>(); };
      if (msg->name == "TensionSample") {
        g::TensionSample m;
        ASSERT_TRUE(g::unpack(d, 8, m));
        EXPECT_EQ(m.bridge_code, raw("BridgeCode"));
        EXPECT_EQ(m.seq, raw("Seq"));
        EXPECT_EQ(m.overload, raw("Overload"));
        EXPECT_EQ(m.adc_saturated, raw("AdcSaturated"));
        EXPECT_EQ(m.filter_settling, raw("FilterSettling"));
        EXPECT_EQ(m.sample_time, raw("SampleTime"));
        uint8_t re[8];
        g::pack(m, re);  // repacking keeps the defined bits (bits 37..39 are unused padding)
        for (int k = 0; k < 8; ++k) EXPECT_EQ(re[k] | (k == 4 ? 0xE0 : 0), d[k] | (k == 4 ? 0xE0 : 0));
      } else if (msg->name == "GimbalAngles") {
        g::GimbalAngles m;
        ASSERT_TRUE(g::unpack(d, 8, m));
        EXPECT_EQ(m.angle1, raw("Angle1"));
        EXPECT_EQ(m.angle2, raw("Angle2"));
        EXPECT_EQ(m.enc2_field_too_weak, raw("Enc2FieldTooWeak"));
        EXPECT_EQ(m.seq, raw("Seq"));
        EXPECT_EQ(m.sample_time, raw("SampleTime"));
      } else if (msg->name == "NodeHeartbeat") {
        g::NodeHeartbeat m;
        ASSERT_TRUE(g::unpack(d, 8, m));
        EXPECT_EQ(m.uptime, raw("Uptime"));
        EXPECT_EQ(m.excitation, raw("Excitation"));
        EXPECT_EQ(m.node_id, raw("NodeId"));
      } else if (msg->name == "NodeCommandAck") {
        g::NodeCommandAck m;
        ASSERT_TRUE(g::unpack(d, 6, m));
        EXPECT_EQ(m.tare_code, raw("TareCode"));
        EXPECT_EQ(m.result, raw("Result"));
      } else if (msg->name == "NodeCommand") {
        g::NodeCommand m;
        ASSERT_TRUE(g::unpack(d, 4, m));
        EXPECT_EQ(m.tare_samples, raw("TareSamples"));
      }
    }
  }
  EXPECT_GT(signals_compared, n);
}

}  // namespace

TEST(DbcCantools, SensorNodeDbcTenThousandRandomFrames) {
  if (!python_ok()) GTEST_SKIP() << "NETREC_PYTHON with cantools not available";
  compare(NETREC_SOURCE_DIR "/firmware/dbc/netrec_sensor_node.dbc", 10000, 1, true);
}

TEST(DbcCantools, MotorolaSignedMuxExtendedReferenceDbc) {
  if (!python_ok()) GTEST_SKIP() << "NETREC_PYTHON with cantools not available";
  compare(NETREC_SOURCE_DIR "/tests/can/data/reference.dbc", 10000, 2, false);
}
