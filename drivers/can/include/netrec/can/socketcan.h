// Linux SocketCAN raw-socket transport (PF_CAN / SOCK_RAW / CAN_RAW).
//   - filters (CAN_RAW_FILTER), error frames (CAN_RAW_ERR_FILTER, CAN_ERR_MASK),
//   - kernel receive timestamps (SO_TIMESTAMP, read from the recvmsg control message),
//   - kernel rx drops (SO_RXQ_OVFL counter) reported in counters().drops,
//   - CAN FD (CAN_RAW_FD_FRAMES) when options.fd is set.
// On a kernel without AF_CAN, open_socketcan() fails with a message saying so (errno 97,
// EAFNOSUPPORT) — the tests under label `vm` exercise it inside a qemu guest with vcan.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "netrec/can/transport.h"

namespace netrec::can {

struct SocketCanOptions {
  std::string iface = "can0";
  bool fd = false;
  struct Filter {
    uint32_t id = 0;
    uint32_t mask = 0;
    bool extended = false;
  };
  std::vector<Filter> filters;  // empty = receive all
  bool error_frames = true;
  bool loopback = true;         // CAN_RAW_LOOPBACK (other local sockets see our frames)
  bool recv_own = false;        // CAN_RAW_RECV_OWN_MSGS
  int rcvbuf_bytes = 0;         // 0 = kernel default
};

// Returns nullptr and sets error (naming the interface and errno text) on failure.
std::unique_ptr<Transport> open_socketcan(const SocketCanOptions& options, std::string& error);

}  // namespace netrec::can
