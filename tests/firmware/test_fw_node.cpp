// The firmware (host build, fake HAL) under a scripted stimulus: frame rates, sequence numbers,
// timestamps, filter output, tare with ack, overload/saturation, encoder errors, ADC timeout.
#include <gtest/gtest.h>

#include <map>

#include "netrec/fw/host_node.h"
#include "netrec_sensor_node_dbc.h"

using namespace netrec::fw;
namespace g = netrec::fw::dbc;

namespace {

struct Split {
  std::vector<std::pair<uint64_t, g::TensionSample>> tension;
  std::vector<std::pair<uint64_t, g::GimbalAngles>> angles;
  std::vector<std::pair<uint64_t, g::NodeHeartbeat>> heartbeat;
  std::vector<std::pair<uint64_t, g::NodeCommandAck>> acks;
};

Split split(const std::vector<TimedCanFrame>& frames, uint8_t node = 1) {
  Split s;
  for (const auto& f : frames) {
    EXPECT_FALSE(f.frame.extended);
    EXPECT_EQ(f.frame.id & 0xF, node);
    switch (f.frame.id & ~0xFu) {
      case g::TensionSample::kBaseId: {
        g::TensionSample m;
        EXPECT_TRUE(g::unpack(f.frame.data, f.frame.dlc, m));
        s.tension.emplace_back(f.t_us, m);
        break;
      }
      case g::GimbalAngles::kBaseId: {
        g::GimbalAngles m;
        EXPECT_TRUE(g::unpack(f.frame.data, f.frame.dlc, m));
        s.angles.emplace_back(f.t_us, m);
        break;
      }
      case g::NodeHeartbeat::kBaseId: {
        g::NodeHeartbeat m;
        EXPECT_TRUE(g::unpack(f.frame.data, f.frame.dlc, m));
        s.heartbeat.emplace_back(f.t_us, m);
        break;
      }
      case g::NodeCommandAck::kBaseId: {
        g::NodeCommandAck m;
        EXPECT_TRUE(g::unpack(f.frame.data, f.frame.dlc, m));
        s.acks.emplace_back(f.t_us, m);
        break;
      }
      default:
        ADD_FAILURE() << "unexpected id " << f.frame.id;
    }
  }
  return s;
}

CanFrame command(uint8_t cmd, uint8_t token, uint16_t samples, uint8_t node = 1) {
  g::NodeCommand c;
  c.command = cmd;
  c.token = token;
  c.tare_samples = samples;
  CanFrame f;
  f.id = g::NodeCommand::kBaseId | node;
  f.dlc = g::NodeCommand::kDlc;
  g::pack(c, f.data);
  return f;
}

}  // namespace

TEST(SensorNode, RatesSequencesAndTimestampsOverTwoSeconds) {
  NodeConfig cfg;
  HostNode node(cfg, 0);
  node.set_bridge_code(1234567);
  node.set_encoder_angle_deg(0, 180.0);
  node.set_encoder_angle_deg(1, 190.0);
  node.advance_to(2'000'000);
  const Split s = split(node.take_frames());
  // 2000 SPS / 2 = 1000 Hz: conversions at 500 us steps, an output every second one.
  ASSERT_EQ(s.tension.size(), 2000u);
  EXPECT_EQ(node.adc_conversions(), 4000u);
  for (size_t i = 0; i < s.tension.size(); ++i) {
    const auto& [t, m] = s.tension[i];
    EXPECT_EQ(t, 1000u * (i + 1));
    EXPECT_EQ(m.seq, static_cast<uint8_t>(i)) << "sequence gap at " << i;
    EXPECT_EQ(m.sample_time, (t - 1500) & 0xFFFFFF);  // window centre: 3 inputs of 500 us earlier, mod 2^24
    EXPECT_EQ(m.filter_settling, i < 3);
    if (i >= 3) {
      EXPECT_EQ(m.bridge_code, 1234567);
    }
    EXPECT_FALSE(m.overload || m.adc_saturated || m.adc_timeout || m.tared);
  }
  // Encoders: a frame every 4 ms (250 Hz), both read 150 us apart, answers valid.
  ASSERT_EQ(s.angles.size(), 499u);
  for (size_t i = 0; i < s.angles.size(); ++i) {
    const auto& [t, m] = s.angles[i];
    EXPECT_EQ(t, 4000u * (i + 1) + 300);
    EXPECT_EQ(m.seq, static_cast<uint8_t>(i));
    EXPECT_EQ(m.sample_time, static_cast<uint16_t>(4000u * (i + 1) + 150));
    EXPECT_TRUE(m.enc1_valid && m.enc2_valid);
    EXPECT_EQ(m.angle1, 8192);
    EXPECT_EQ(m.angle2, 8647);  // round(190/360*16384)
  }
  // Heartbeat at 10 Hz from boot.
  ASSERT_EQ(s.heartbeat.size(), 21u);
  for (size_t i = 0; i < s.heartbeat.size(); ++i) {
    EXPECT_EQ(s.heartbeat[i].first, 100000u * i);
    EXPECT_EQ(s.heartbeat[i].second.seq, i);
    EXPECT_EQ(s.heartbeat[i].second.node_id, 1);
  }
  EXPECT_EQ(s.heartbeat.back().second.state, g::NodeHeartbeat::kStateRunning);
  EXPECT_EQ(s.heartbeat.back().second.uptime, 2);
  EXPECT_EQ(s.heartbeat.back().second.excitation, 200);  // 5.000 V / 0.025
  EXPECT_EQ(s.heartbeat.back().second.adc_error_count, 0);
  EXPECT_TRUE(s.acks.empty());
}

TEST(SensorNode, ConfiguredRatesAndNodeId) {
  NodeConfig cfg;
  cfg.node_id = 5;
  cfg.adc_rate_sps = 1000;
  cfg.decimation = 1;
  cfg.encoder_period_us = 10000;
  cfg.heartbeat_period_us = 1000000;
  HostNode node(cfg, 7'000'000);  // boot at t = 7 s
  node.set_encoder_angle_deg(0, 1);
  node.set_encoder_angle_deg(1, 2);
  node.advance_to(8'000'000);
  const Split s = split(node.take_frames(), 5);
  EXPECT_EQ(s.tension.size(), 1000u);
  EXPECT_EQ(s.angles.size(), 99u);
  EXPECT_EQ(s.heartbeat.size(), 2u);
  for (size_t i = 1; i < s.tension.size(); ++i) EXPECT_EQ(s.tension[i].first - s.tension[i - 1].first, 1000u);
}

TEST(SensorNode, TareOnCommandWithAckThenClear) {
  HostNode node(NodeConfig{}, 0);
  node.set_bridge_code(-250000);
  node.set_encoder_angle_deg(0, 180);
  node.set_encoder_angle_deg(1, 180);
  node.advance_to(100'000);
  node.take_frames();
  node.receive_can(command(g::NodeCommand::kCommandTare, 42, 16), 100'000);
  node.receive_can(command(g::NodeCommand::kCommandTare, 43, 16), 105'000);  // while busy
  node.advance_to(200'000);
  Split s = split(node.take_frames());
  ASSERT_EQ(s.acks.size(), 2u);
  EXPECT_EQ(s.acks[0].second.token, 43);
  EXPECT_EQ(s.acks[0].second.result, g::NodeCommandAck::kResultBusy);
  EXPECT_EQ(s.acks[1].second.token, 42);
  EXPECT_EQ(s.acks[1].second.result, g::NodeCommandAck::kResultOk);
  EXPECT_EQ(s.acks[1].second.tare_code, -250000);
  EXPECT_EQ(s.acks[1].first, 116'000u);  // 16 outputs at 1 kHz after the command
  for (const auto& [t, m] : s.tension) {
    if (t <= 116'000) continue;
    EXPECT_TRUE(m.tared);
    EXPECT_EQ(m.bridge_code, 0);
  }
  EXPECT_EQ(node.firmware().tare_code(), -250000);
  node.receive_can(command(g::NodeCommand::kCommandClearTare, 44, 0), 200'000);
  node.receive_can(command(99, 45, 0), 200'000);
  node.receive_can(command(g::NodeCommand::kCommandTare, 46, 0, 2), 200'000);  // other node: ignored
  node.advance_to(210'000);
  s = split(node.take_frames());
  ASSERT_EQ(s.acks.size(), 2u);
  EXPECT_EQ(s.acks[0].second.result, g::NodeCommandAck::kResultOk);
  EXPECT_EQ(s.acks[0].second.tare_code, 0);
  EXPECT_EQ(s.acks[1].second.result, g::NodeCommandAck::kResultUnknownCommand);
  EXPECT_FALSE(s.tension.back().second.tared);
  EXPECT_EQ(s.tension.back().second.bridge_code, -250000);
}

TEST(SensorNode, OverloadAndSaturationFlagged) {
  NodeConfig cfg;
  HostNode node(cfg, 0);
  node.set_bridge_code(cfg.overload_code + 10);
  node.advance_to(20'000);
  Split s = split(node.take_frames());
  EXPECT_TRUE(s.tension.back().second.overload);
  EXPECT_FALSE(s.tension.back().second.adc_saturated);
  node.set_bridge_mv_per_v(50.0);  // far beyond +FS at gain 128: the ADC clips at the rail
  node.advance_to(21'000);
  s = split(node.take_frames());
  EXPECT_TRUE(s.tension.back().second.adc_saturated);
  node.set_bridge_code(-8388608);
  node.advance_to(40'000);
  s = split(node.take_frames());
  EXPECT_TRUE(s.tension.back().second.adc_saturated);
  EXPECT_TRUE(s.tension.back().second.overload);
  EXPECT_EQ(s.tension.back().second.bridge_code, -8388608);
  // Tare refused while overloaded.
  node.receive_can(command(g::NodeCommand::kCommandTare, 1, 4), 40'000);
  node.advance_to(50'000);
  s = split(node.take_frames());
  ASSERT_EQ(s.acks.size(), 1u);
  EXPECT_EQ(s.acks[0].second.result, g::NodeCommandAck::kResultFailed);
  EXPECT_FALSE(node.firmware().tared());
}

TEST(SensorNode, EncoderFieldErrorsComplementAndDisconnect) {
  HostNode node(NodeConfig{}, 0);
  node.set_encoder_word(0, 0x0012);  // error frame, field too strong
  node.set_encoder_word(1, 0x0022);  // error frame, field too weak
  node.advance_to(10'000);
  Split s = split(node.take_frames());
  ASSERT_FALSE(s.angles.empty());
  auto m = s.angles.back().second;
  EXPECT_FALSE(m.enc1_valid);
  EXPECT_TRUE(m.enc1_error_frame && m.enc1_field_too_strong && !m.enc1_field_too_weak);
  EXPECT_FALSE(m.enc2_valid);
  EXPECT_TRUE(m.enc2_error_frame && m.enc2_field_too_weak && !m.enc2_field_too_strong);
  const uint16_t w = 100u << 2 | 1u;
  node.set_encoder_response(0, {static_cast<uint8_t>(w >> 8), static_cast<uint8_t>(w), 0x00, 0x00});
  node.set_encoder_disconnected(1, true);
  node.advance_to(20'000);
  s = split(node.take_frames());
  m = s.angles.back().second;
  EXPECT_TRUE(m.enc1_complement_error && !m.enc1_valid && m.angle1 == 0);
  EXPECT_TRUE(m.enc2_no_response && !m.enc2_valid);
  node.set_encoder_angle_deg(0, 90);
  node.set_encoder_disconnected(1, false);
  node.set_encoder_angle_deg(1, 270);
  node.advance_to(200'000);
  s = split(node.take_frames());
  m = s.angles.back().second;
  EXPECT_TRUE(m.enc1_valid && m.enc2_valid);
  EXPECT_EQ(m.angle1, 4096);
  EXPECT_EQ(m.angle2, 12288);
  ASSERT_FALSE(s.heartbeat.empty());
  // Periods at 4, 8, 12, 16 ms bad on both encoders; at 20 ms encoder 1 latched its answer at the
  // start sequence (t = 20 ms) before the stimulus changed: 4 x 2 + 1.
  EXPECT_EQ(s.heartbeat.back().second.encoder_error_count, 9);
}

TEST(SensorNode, ReadingTheEncoderTooEarlyGivesNoAnswer) {
  NodeConfig cfg;
  cfg.encoder_wait_us = 50;  // below the MLX90316's ~140 us
  HostNode node(cfg, 0);
  node.set_encoder_angle_deg(0, 10);
  node.set_encoder_angle_deg(1, 10);
  node.advance_to(10'000);
  const Split s = split(node.take_frames());
  ASSERT_FALSE(s.angles.empty());
  EXPECT_TRUE(s.angles.back().second.enc1_no_response);
  EXPECT_FALSE(s.angles.back().second.enc1_valid);
}

TEST(SensorNode, AdcStallTimesOutAndRecovers) {
  HostNode node(NodeConfig{}, 0);
  node.set_bridge_code(1000);
  node.set_encoder_angle_deg(0, 180);
  node.set_encoder_angle_deg(1, 180);
  node.advance_to(50'000);
  node.take_frames();
  node.set_adc_stalled(true);
  node.advance_to(150'000);
  Split s = split(node.take_frames());
  EXPECT_TRUE(s.tension.empty());
  ASSERT_FALSE(s.heartbeat.empty());
  EXPECT_EQ(s.heartbeat.back().second.state, g::NodeHeartbeat::kStateDegraded);
  EXPECT_EQ(s.heartbeat.back().second.adc_error_count, 1);
  node.set_adc_stalled(false);
  node.advance_to(250'000);
  s = split(node.take_frames());
  ASSERT_GT(s.tension.size(), 10u);
  EXPECT_TRUE(s.tension.front().second.adc_timeout);
  EXPECT_TRUE(s.tension.front().second.filter_settling);  // stale history was dropped
  EXPECT_FALSE(s.tension.back().second.adc_timeout);
  EXPECT_EQ(s.heartbeat.back().second.state, g::NodeHeartbeat::kStateRunning);
}

TEST(SensorNode, CanTxBusyIsCountedNotHidden) {
  HostNode node(NodeConfig{}, 0);
  node.set_can_tx_limit(5);
  node.advance_to(10'000);
  EXPECT_EQ(node.take_frames().size(), 5u);
  EXPECT_GT(node.firmware().counters().can_tx_drops, 0u);
  node.set_can_tx_limit(0);
  node.advance_to(100'000);
  const Split s = split(node.take_frames());
  ASSERT_FALSE(s.heartbeat.empty());
  EXPECT_GT(s.heartbeat.back().second.can_tx_drop_count, 0);
}

TEST(SensorNode, MissingAdcReportsFaultAndRetriesInit) {
  HostNode node(NodeConfig{}, 0, /*adc_absent_at_boot=*/true);
  node.set_encoder_angle_deg(0, 180);
  node.set_encoder_angle_deg(1, 180);
  node.advance_to(900'000);
  Split s = split(node.take_frames());
  EXPECT_TRUE(s.tension.empty());
  ASSERT_EQ(s.heartbeat.size(), 10u);  // the node still says it is alive
  EXPECT_EQ(s.heartbeat.back().second.state, g::NodeHeartbeat::kStateFault);
  EXPECT_EQ(s.heartbeat.back().second.adc_error_count, 1);
  EXPECT_FALSE(s.angles.empty());  // the encoders keep working
  node.set_adc_absent(false);       // the ADC answers from now on: the retry at t = 1 s succeeds
  node.set_bridge_code(4242);
  node.advance_to(1'100'000);
  s = split(node.take_frames());
  ASSERT_GT(s.tension.size(), 90u);
  EXPECT_EQ(s.tension.back().second.bridge_code, 4242);
  EXPECT_EQ(s.heartbeat.back().second.state, g::NodeHeartbeat::kStateRunning);
}
