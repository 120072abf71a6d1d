// TruthPipeline: ideal controller inputs from the simulator's truth (see sensor_pipeline.h).
#include <cmath>

#include "netrec/io/channels.h"
#include "netrec/lcmlog/message_bus.h"
#include "netrec/runner/sensor_pipeline.h"
#include "netrec/vehicle_state_t.hpp"
#include "netrec/wire_tension_t.hpp"

namespace netrec::runner {
namespace {

class TruthPipeline final : public SensorPipeline {
 public:
  explicit TruthPipeline(const Scenario& sc) : faults_(sc.faults) {}

  void process(const sim::SensorBatch&, const sim::Truth& t, std::vector<Emitted>& out) override {
    const int64_t t_us = static_cast<int64_t>(std::llround(t.t_s * 1e6));
    const sim::BodyTruth* bodies[3] = {&t.aircraft, &t.multirotors[0], &t.multirotors[1]};
    for (int v = 0; v < 3; ++v) {
      netrec::vehicle_state_t s{};
      s.header.t_us = t_us;
      s.header.seq = seq_state_[v]++;
      s.header.source_id = "sim/truth";
      s.vehicle_id = static_cast<int8_t>(v);
      for (int k = 0; k < 3; ++k) {
        s.position_ned_m[k] = bodies[v]->position_ned_m[static_cast<size_t>(k)];
        s.velocity_ned_mps[k] = bodies[v]->velocity_ned_mps[static_cast<size_t>(k)];
        s.angular_rate_body_radps[k] = bodies[v]->angular_rate_body_radps[static_cast<size_t>(k)];
      }
      for (int k = 0; k < 4; ++k) s.attitude_q_wxyz[k] = bodies[v]->attitude_q_wxyz[static_cast<size_t>(k)];
      const bool float_fault = faults_.gnss_float_after_s >= 0.0 && t.t_s >= faults_.gnss_float_after_s;
      s.quality = float_fault ? netrec::vehicle_state_t::QUALITY_RTK_FLOAT : netrec::vehicle_state_t::QUALITY_RTK_FIXED;
      s.valid = t.finite;
      out.push_back({t_us, io::state_channel(v), lcmlog::encode(s)});
    }
    for (int i = 0; i < 2; ++i) {
      if (faults_.tension_silent_after_s >= 0.0 && i == faults_.tension_silent_wire && t.t_s >= faults_.tension_silent_after_s) {
        continue;
      }
      const auto& w = t.wires[i];
      netrec::wire_tension_t m{};
      m.header.t_us = t_us;
      m.header.seq = seq_wire_[i]++;
      m.header.source_id = "sim/truth";
      m.vehicle_id = static_cast<int8_t>(i + 1);
      m.tension_n = w.tension_n;
      m.gimbal_phi_rad = w.gimbal_phi_rad;
      m.gimbal_theta_rad = w.gimbal_theta_rad;
      for (int k = 0; k < 3; ++k) {
        m.force_body_n[k] = w.force_body_n[static_cast<size_t>(k)];
        m.force_ned_n[k] = w.force_ned_n[static_cast<size_t>(k)];
      }
      m.valid = true;
      out.push_back({t_us, io::tension_channel(i), lcmlog::encode(m)});
      ++stats_.tension_samples;
    }
  }
  PipelineStats stats() const override { return stats_; }
  std::string describe() const override { return "truth"; }

 private:
  FaultConfig faults_;
  int64_t seq_state_[3] = {0, 0, 0};
  int64_t seq_wire_[2] = {0, 0};
  PipelineStats stats_;
};

}  // namespace

std::unique_ptr<SensorPipeline> make_truth_pipeline(const Scenario& sc) { return std::make_unique<TruthPipeline>(sc); }

}  // namespace netrec::runner
