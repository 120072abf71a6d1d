#include "recovery_controller.h"

#include <cmath>

namespace netrec::control {

const char* to_string(SupervisorState s) {
  switch (s) {
    case SupervisorState::INIT: return "INIT";
    case SupervisorState::STANDBY: return "STANDBY";
    case SupervisorState::APPROACH: return "APPROACH";
    case SupervisorState::START: return "START";
    case SupervisorState::CATCH: return "CATCH";
    case SupervisorState::END: return "END";
    case SupervisorState::ABORT: return "ABORT";
    case SupervisorState::STOP: return "STOP";
  }
  return "?";
}

// Interface stub: the real implementation follows in the next commits.
struct RecoveryController::Impl {
  std::vector<Transition> history;
};

RecoveryController::RecoveryController(ControllerConfig config)
    : config_(std::move(config)), impl_(std::make_unique<Impl>()) {}
RecoveryController::RecoveryController(const RecoveryController& other)
    : config_(other.config_), impl_(std::make_unique<Impl>(*other.impl_)) {}
RecoveryController& RecoveryController::operator=(const RecoveryController& other) {
  if (this != &other) {
    config_ = other.config_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}
RecoveryController::RecoveryController(RecoveryController&&) noexcept = default;
RecoveryController& RecoveryController::operator=(RecoveryController&&) noexcept = default;
RecoveryController::~RecoveryController() = default;

SupervisorState RecoveryController::state() const { return SupervisorState::INIT; }
const std::vector<Transition>& RecoveryController::history() const { return impl_->history; }

ControllerOutputs RecoveryController::step(const ControllerInputs& inputs) {
  ControllerOutputs out;
  out.t_s = inputs.t_s;
  out.rc_m = config_.profile.catch_point_m;
  return out;
}

std::vector<std::string> validate(const ControllerConfig&) { return {}; }

}  // namespace netrec::control
