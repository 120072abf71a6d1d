#include "netrec/io/wave_off_commander.h"

#include <cmath>

#include "netrec/geodesy/wgs84.h"

namespace netrec::io {
namespace {
const char* result_name(uint8_t r) {
  switch (r) {
    case MAV_RESULT_ACCEPTED: return "ACCEPTED";
    case MAV_RESULT_TEMPORARILY_REJECTED: return "TEMPORARILY_REJECTED";
    case MAV_RESULT_DENIED: return "DENIED";
    case MAV_RESULT_UNSUPPORTED: return "UNSUPPORTED";
    case MAV_RESULT_FAILED: return "FAILED";
    case MAV_RESULT_IN_PROGRESS: return "IN_PROGRESS";
    default: return "result?";
  }
}

uint16_t command_of(WaveOffCommander::Step s) {
  switch (s) {
    case WaveOffCommander::Step::reposition: return MAV_CMD_DO_REPOSITION;
    case WaveOffCommander::Step::climb_rate: return MAV_CMD_GUIDED_CHANGE_ALTITUDE;
    case WaveOffCommander::Step::go_around: return MAV_CMD_DO_GO_AROUND;
    default: return 0;
  }
}
}  // namespace

const char* to_string(WaveOffCommander::Step s) {
  switch (s) {
    case WaveOffCommander::Step::idle: return "idle";
    case WaveOffCommander::Step::reposition: return "reposition";
    case WaveOffCommander::Step::climb_rate: return "climb rate";
    case WaveOffCommander::Step::go_around: return "go-around";
    case WaveOffCommander::Step::done: return "done";
    case WaveOffCommander::Step::failed: return "failed";
  }
  return "?";
}

void WaveOffCommander::start(const WaveOffRequest& r, int64_t now_us) {
  if (step_ != Step::idle) return;
  req_ = r;
  at_start_ = position_;
  // Without a position there is nowhere to reposition to: ArduPlane's own go-around is all that is left.
  enter(at_start_ ? Step::reposition : Step::go_around, now_us);
  if (!at_start_) outcome_ = "no aircraft GLOBAL_POSITION_INT: ";
}

void WaveOffCommander::enter(Step s, int64_t now_us) {
  step_ = s;
  tries_ = 0;
  waiting_final_ = false;
  next_us_ = now_us;
}

void WaveOffCommander::on_ack(const mavlink_command_ack_t& ack, int64_t now_us) {
  if (ack.command != command_of(step_)) return;
  if (ack.result == MAV_RESULT_IN_PROGRESS) {
    waiting_final_ = true;
    next_us_ = now_us + opt_.in_progress_timeout_us;  // the final result's deadline
    return;
  }
  const bool ok = ack.result == MAV_RESULT_ACCEPTED;
  outcome_ += std::string(to_string(step_)) + " " + result_name(ack.result);
  if (step_ == Step::reposition) {
    outcome_ += "; ";
    enter(ok ? Step::climb_rate : Step::go_around, now_us);
    return;
  }
  // Refused climb rate: the aircraft still climbs, at TECS_CLMB_MAX.
  step_ = ok || step_ == Step::climb_rate ? Step::done : Step::failed;
}

std::optional<MavlinkCommand> WaveOffCommander::due(int64_t now_us) {
  if (step_ == Step::idle || step_ == Step::done || step_ == Step::failed) return std::nullopt;
  if (now_us < next_us_) return std::nullopt;
  if (tries_ >= opt_.attempts || waiting_final_) {  // retries used up, or no final result in time
    outcome_ += std::string(to_string(step_)) + " unanswered";
    if (step_ == Step::reposition) {
      outcome_ += "; ";
      enter(Step::go_around, now_us);
    } else {
      step_ = step_ == Step::climb_rate ? Step::done : Step::failed;
      return std::nullopt;
    }
  }
  MavlinkCommand c = build();
  if (!c.is_int) c.long_cmd.confirmation = static_cast<uint8_t>(std::min(tries_, 255));
  ++tries_;
  ++sent_;
  next_us_ = now_us + opt_.retry_us;
  return c;
}

MavlinkCommand WaveOffCommander::build() const {
  MavlinkCommand c;
  const double alt_amsl_m = at_start_ ? at_start_->alt * 1e-3 + req_.climb_m : 0.0;
  if (step_ == Step::go_around) {
    auto& l = c.long_cmd;
    l.target_system = opt_.target_sysid;
    l.target_component = opt_.target_compid;
    l.command = MAV_CMD_DO_GO_AROUND;
    l.param1 = at_start_ ? static_cast<float>(at_start_->relative_alt * 1e-3 + req_.climb_m) : 0.0f;
    return c;
  }
  c.is_int = true;
  auto& i = c.int_cmd;
  i.target_system = opt_.target_sysid;
  i.target_component = opt_.target_compid;
  i.frame = MAV_FRAME_GLOBAL;
  i.z = static_cast<float>(alt_amsl_m);
  if (step_ == Step::climb_rate) {
    i.command = MAV_CMD_GUIDED_CHANGE_ALTITUDE;
    i.param3 = static_cast<float>(req_.climb_rate_mps);
    return c;
  }
  i.command = MAV_CMD_DO_REPOSITION;
  i.param1 = -1.0f;  // speed: the vehicle's default
  i.param2 = static_cast<float>(MAV_DO_REPOSITION_FLAGS_CHANGE_MODE);
  // Straight on along the runway course: the point ahead_m from where the aircraft was.
  const geodesy::NedFrame here(geodesy::geodetic_from_deg(at_start_->lat * 1e-7, at_start_->lon * 1e-7, 0.0));
  const auto g = here.geodetic_from_ned(Eigen::Vector3d(opt_.ahead_m * std::cos(req_.course_rad), opt_.ahead_m * std::sin(req_.course_rad), 0.0));
  i.x = static_cast<int32_t>(std::llround(g.lat_rad / geodesy::kDegToRad * 1e7));
  i.y = static_cast<int32_t>(std::llround(g.lon_rad / geodesy::kDegToRad * 1e7));
  return c;
}

}  // namespace netrec::io
