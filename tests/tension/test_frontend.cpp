// End to end in-process: the real firmware (HostNode) -> CAN frames -> TensionFrontend ->
// wire tension vector, against the stimulus it was given. Gaps, staleness, overload, encoder
// errors and tare are checked through the public APIs only.
#include <gtest/gtest.h>

#include <cmath>

#include "netrec/can/fw_bridge.h"
#include "netrec/fw/host_node.h"
#include "netrec/tension/frontend.h"
#include "netrec/tension/lcm_adapter.h"

using namespace netrec;
using namespace netrec::tension;

namespace {
constexpr double kGain = 111.2, kZero = 0.0123;  // N per mV/V, mV/V at 0 N
constexpr double kDeg = M_PI / 180.0;

FrontendConfig config() {
  FrontendConfig c;
  c.calibration.coefficients = {-kZero * kGain, kGain};
  return c;
}

struct Rig {
  fw::HostNode node{fw::NodeConfig{}};
  TensionFrontend fe{config()};
  int64_t t = 0;
  // Runs the node to t_us, feeding every frame (except the dropped ones) to the frontend.
  void run_to(int64_t t_us, int drop_every = 0) {
    node.advance_to(static_cast<uint64_t>(t_us));
    int i = 0;
    for (const auto& f : node.take_frames()) {
      auto tf = can::from_firmware(f, "inproc:test");
      tf.t_us += 120;  // bus + driver latency
      if (drop_every && (tf.frame.id & ~0xFu) == 0x100 && ++i % drop_every == 0) continue;
      fe.feed(tf);
    }
    t = t_us;
    fe.set_attitude(t_us, 0.0, 0.0, 90 * kDeg);
  }
  void set_force(double n) { node.set_bridge_mv_per_v(kZero + n / kGain); }
};
}  // namespace

TEST(TensionFrontend, StatusBitsAreTheLcmMessageBits) {
  EXPECT_EQ(kStatusOverload, netrec::wire_tension_t::STATUS_OVERLOAD);
  EXPECT_EQ(kStatusAdcSaturated, netrec::wire_tension_t::STATUS_ADC_SATURATED);
  EXPECT_EQ(kStatusEncoder1Error, netrec::wire_tension_t::STATUS_ENCODER1_ERROR);
  EXPECT_EQ(kStatusEncoder2Error, netrec::wire_tension_t::STATUS_ENCODER2_ERROR);
  EXPECT_EQ(kStatusSequenceGap, netrec::wire_tension_t::STATUS_SEQUENCE_GAP);
  EXPECT_EQ(kStatusStale, netrec::wire_tension_t::STATUS_STALE);
  EXPECT_EQ(kStatusNotCalibrated, netrec::wire_tension_t::STATUS_NOT_CALIBRATED);
  EXPECT_EQ(kStatusNoAttitude, netrec::wire_tension_t::STATUS_NO_ATTITUDE);
}

TEST(TensionFrontend, FirmwareToForceVectorMatchesTheStimulus) {
  Rig r;
  r.set_force(18.0);                        // the paper's steady wire tension (Fig. 10)
  r.node.set_encoder_angle_deg(0, 180.0);   // phi = 0
  r.node.set_encoder_angle_deg(1, 200.0);   // theta = +20 deg
  r.run_to(500'000);
  ASSERT_TRUE(r.fe.take_new_sample());
  const WireTension w = r.fe.sample(r.t);
  EXPECT_EQ(w.status, 0);
  EXPECT_TRUE(w.valid);
  EXPECT_NEAR(w.tension_n / 18.0, 1.0, 1e-4);
  EXPECT_NEAR(w.gimbal_theta_rad, 20 * kDeg, 360.0 / 16384 * kDeg);
  EXPECT_NEAR(w.force_body_n.x(), 18.0 * std::sin(20 * kDeg), 0.01);
  EXPECT_NEAR(w.force_body_n.z(), 18.0 * std::cos(20 * kDeg), 0.01);
  // yaw 90 deg: body x -> east
  EXPECT_NEAR(w.force_ned_n.y(), w.force_body_n.x(), 1e-9);
  EXPECT_NEAR(w.force_ned_n.z(), w.force_body_n.z(), 1e-9);
  EXPECT_EQ(w.seq, 499);  // 500 samples, numbered from 0
  // Sample time: the node's window centre mapped to the receiver clock (+120 us latency).
  EXPECT_EQ(w.t_us, 500'000 - 1500 + 120);
  EXPECT_EQ(r.fe.counters().tension_lost, 0u);
  EXPECT_EQ(r.fe.counters().angle_lost, 0u);
  EXPECT_TRUE(r.fe.health().seen);
  EXPECT_EQ(r.fe.health().state, 1);
  auto m = to_lcm(w, 1, "inproc:test/node1", 7);
  EXPECT_EQ(m.header.t_us, w.t_us);
  EXPECT_EQ(m.vehicle_id, 1);
  EXPECT_TRUE(m.valid);
  EXPECT_DOUBLE_EQ(m.force_ned_n[1], w.force_ned_n.y());
}

TEST(TensionFrontend, SequenceGapsAreCountedAndFlaggedOnce) {
  Rig r;
  r.set_force(30.0);
  r.node.set_encoder_angle_deg(0, 180.0);
  r.node.set_encoder_angle_deg(1, 180.0);
  r.run_to(100'000, /*drop_every=*/10);
  // Frames 9, 19, ..., 99 dropped; the last loss is not visible until a later frame arrives.
  EXPECT_EQ(r.fe.counters().tension_lost, 9u);
  EXPECT_EQ(r.fe.counters().tension_frames, 90u);
  EXPECT_EQ(r.fe.sample(r.t).seq, 98);  // numbering counts the lost samples
  r.run_to(101'000);
  EXPECT_EQ(r.fe.counters().tension_lost, 10u);
  EXPECT_TRUE(r.fe.sample(r.t).status & kStatusSequenceGap);  // on the first sample after the loss
  r.run_to(102'000);
  EXPECT_FALSE(r.fe.sample(r.t).status & kStatusSequenceGap);
}

TEST(TensionFrontend, StaleWhenFramesStop) {
  Rig r;
  r.set_force(30.0);
  r.node.set_encoder_angle_deg(0, 180.0);
  r.node.set_encoder_angle_deg(1, 180.0);
  r.run_to(100'000);
  EXPECT_TRUE(r.fe.sample(r.t).valid);
  const WireTension w = r.fe.sample(r.t + 50'000);  // nothing for 50 ms
  EXPECT_TRUE(w.status & kStatusStale);
  EXPECT_FALSE(w.valid);
}

TEST(TensionFrontend, EncoderFieldErrorInvalidatesTheVector) {
  Rig r;
  r.set_force(30.0);
  r.node.set_encoder_angle_deg(0, 180.0);
  r.node.set_encoder_word(1, 0x0022);  // MTS-360 #2: field too weak (magnet lost)
  r.run_to(100'000);
  const WireTension w = r.fe.sample(r.t);
  EXPECT_TRUE(w.status & kStatusEncoder2Error);
  EXPECT_FALSE(w.status & kStatusEncoder1Error);
  EXPECT_FALSE(w.valid);
  EXPECT_EQ(w.force_body_n, Eigen::Vector3d::Zero());  // never silently used
  EXPECT_NEAR(w.tension_n, 30.0, 0.01);                // the magnitude is still reported
}

TEST(TensionFrontend, OverloadAndSaturationFlagged) {
  Rig r;
  r.node.set_encoder_angle_deg(0, 180.0);
  r.node.set_encoder_angle_deg(1, 180.0);
  r.set_force(240.0);  // above the LSB200's 222.4 N
  r.run_to(50'000);
  WireTension w = r.fe.sample(r.t);
  EXPECT_TRUE(w.status & kStatusOverload);
  EXPECT_FALSE(w.valid);
  r.node.set_bridge_mv_per_v(100.0);
  r.run_to(100'000);
  w = r.fe.sample(r.t);
  EXPECT_TRUE(w.status & kStatusAdcSaturated);
  EXPECT_TRUE(w.status & kStatusOverload);
}

TEST(TensionFrontend, NodeTareThroughCommandAndAck) {
  Rig r;
  r.set_force(12.0);  // rigging weight to tare out
  r.node.set_encoder_angle_deg(0, 180.0);
  r.node.set_encoder_angle_deg(1, 180.0);
  r.run_to(100'000);
  const can::Frame cmd = TensionFrontend::make_tare_command(1, 9, 32);
  r.node.receive_can(can::to_firmware(cmd), 100'000);
  r.run_to(200'000);
  ASSERT_TRUE(r.fe.last_ack());
  EXPECT_EQ(r.fe.last_ack()->token, 9);
  EXPECT_EQ(r.fe.last_ack()->result, 0);
  EXPECT_NEAR(r.fe.sample(r.t).tension_n, 0.0, 0.01);
  r.set_force(12.0 + 25.0);
  r.run_to(300'000);
  EXPECT_NEAR(r.fe.sample(r.t).tension_n, 25.0, 0.01);
}

TEST(TensionFrontend, NotCalibratedAndNoAttitudeAreFlagged) {
  FrontendConfig c;  // no coefficients
  TensionFrontend fe(c);
  fw::HostNode node{fw::NodeConfig{}};
  node.set_encoder_angle_deg(0, 180.0);
  node.set_encoder_angle_deg(1, 180.0);
  node.advance_to(50'000);
  for (const auto& f : node.take_frames()) fe.feed(can::from_firmware(f));
  const WireTension w = fe.sample(50'000);
  EXPECT_TRUE(w.status & kStatusNotCalibrated);
  EXPECT_TRUE(w.status & kStatusNoAttitude);
  EXPECT_FALSE(w.valid);
  // Frames of another node are ignored.
  can::TimedFrame other;
  other.frame = can::make_frame(0x102, "0000000000000000");
  EXPECT_FALSE(fe.feed(other));
}
