// In-process CAN bus for lockstep runs and tests: every endpoint attached to a bus of the same
// name receives every frame sent by the other endpoints (like SocketCAN with loopback on and
// recv_own_msgs off), in send order, with the sender's t_us as its receive time. Nothing here
// reads a clock: lockstep runs are bit-for-bit reproducible.
//
// Buses are created on first attach and live as long as an endpoint holds them. Thread-safe:
// one mutex per bus. Each endpoint's queue is bounded (frames over it are dropped and counted).
#pragma once

#include <memory>
#include <string>

#include "netrec/can/transport.h"

namespace netrec::can {

std::unique_ptr<Transport> make_inproc_endpoint(const std::string& bus_name, size_t queue_limit = 65536);

}  // namespace netrec::can
