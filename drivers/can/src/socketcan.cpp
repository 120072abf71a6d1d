// SocketCAN raw transport. Written against linux/can.h, linux/can/raw.h and the kernel's
// Documentation/networking/can.rst; exercised for real by the `vm` tests (qemu + vcan), here
// only compiled and checked for its clean failure on a kernel without AF_CAN.
#include "netrec/can/socketcan.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace netrec::can {
namespace {

std::string errno_text(int e) { return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")"; }

class SocketCanTransport final : public Transport {
 public:
  SocketCanTransport(int fd, SocketCanOptions opt) : fd_(fd), opt_(std::move(opt)) {}
  ~SocketCanTransport() override { ::close(fd_); }

  Status send(const TimedFrame& tf) override {
    const Frame& f = tf.frame;
    const std::string why = validate(f);
    if (!why.empty()) return Status::Error(Status::Code::kInvalid, describe() + ": " + why);
    if (f.error) return Status::Error(Status::Code::kInvalid, describe() + ": error frames cannot be sent");
    if (f.fd && !opt_.fd)
      return Status::Error(Status::Code::kInvalid, describe() + ": CAN FD frame on a socket opened without fd=1");
    canid_t id = f.id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    if (f.extended) id |= CAN_EFF_FLAG;
    if (f.remote) id |= CAN_RTR_FLAG;
    ssize_t n;
    size_t want;
    if (f.fd) {
      struct canfd_frame cf;
      std::memset(&cf, 0, sizeof cf);
      cf.can_id = id;
      cf.len = f.len;
      cf.flags = static_cast<__u8>((f.brs ? CANFD_BRS : 0) | (f.esi ? CANFD_ESI : 0));
      std::memcpy(cf.data, f.data.data(), f.len);
      want = CANFD_MTU;
      n = ::write(fd_, &cf, want);
    } else {
      struct can_frame cf;
      std::memset(&cf, 0, sizeof cf);
      cf.can_id = id;
      cf.len = f.len;
      if (!f.remote) std::memcpy(cf.data, f.data.data(), f.len);
      want = CAN_MTU;
      n = ::write(fd_, &cf, want);
    }
    if (n < 0) {
      const int e = errno;
      ++counters_.drops;
      // ENOBUFS: the interface's tx queue is full (txqueuelen); the caller may retry.
      return Status::Error(Status::Code::kIo, describe() + ": write: " + errno_text(e));
    }
    if (static_cast<size_t>(n) != want)
      return Status::Error(Status::Code::kIo, describe() + ": short write");
    ++counters_.sent;
    return Status::Ok();
  }

  Status receive(TimedFrame& out, int timeout_ms) override {
    for (;;) {
      struct pollfd p{fd_, POLLIN, 0};
      const int pr = ::poll(&p, 1, timeout_ms);
      if (pr < 0) {
        if (errno == EINTR) continue;
        return Status::Error(Status::Code::kIo, describe() + ": poll: " + errno_text(errno));
      }
      if (pr == 0) return Status::Error(Status::Code::kTimeout, "");
      struct canfd_frame cf;
      struct iovec iov{&cf, sizeof cf};
      alignas(struct cmsghdr) char ctrl[CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t))];
      struct msghdr msg;
      std::memset(&msg, 0, sizeof msg);
      struct sockaddr_can addr;
      msg.msg_name = &addr;
      msg.msg_namelen = sizeof addr;
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = ctrl;
      msg.msg_controllen = sizeof ctrl;
      const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) continue;
        return Status::Error(Status::Code::kIo, describe() + ": recvmsg: " + errno_text(errno));
      }
      bool have_ts = false;
      for (struct cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMP && c->cmsg_len >= CMSG_LEN(sizeof(struct timeval))) {
          struct timeval tv;
          std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
          out.t_us = static_cast<int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
          have_ts = true;
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
          uint32_t dropped;
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          counters_.drops = dropped;  // the kernel's cumulative count for this socket
        }
      }
      if (!have_ts) {
        // The kernel always sends SCM_TIMESTAMP once SO_TIMESTAMP is on; keep a sane value anyway.
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        out.t_us = static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
      }
      Frame f;
      if (static_cast<size_t>(n) == CANFD_MTU) {
        f.fd = true;
        f.brs = (cf.flags & CANFD_BRS) != 0;
        f.esi = (cf.flags & CANFD_ESI) != 0;
        f.len = cf.len > kMaxFdLen ? kMaxFdLen : cf.len;
      } else if (static_cast<size_t>(n) == CAN_MTU) {
        f.len = cf.len > kMaxClassicLen ? kMaxClassicLen : cf.len;
      } else {
        ++counters_.errors;
        return Status::Error(Status::Code::kIo, describe() + ": unexpected read size " + std::to_string(n));
      }
      if (cf.can_id & CAN_ERR_FLAG) {
        f.error = true;
        f.id = cf.can_id & CAN_ERR_MASK;
        f.len = CAN_ERR_DLC;
        ++counters_.errors;
      } else {
        f.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
        f.remote = (cf.can_id & CAN_RTR_FLAG) != 0;
        f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      }
      std::memcpy(f.data.data(), cf.data, f.len);
      out.frame = f;
      out.iface = opt_.iface;
      ++counters_.received;
      return Status::Ok();
    }
  }

  std::string describe() const override { return "socketcan://" + opt_.iface; }
  Counters counters() const override { return counters_; }

 private:
  int fd_;
  SocketCanOptions opt_;
  Counters counters_;
};

}  // namespace

std::unique_ptr<Transport> open_socketcan(const SocketCanOptions& opt, std::string& error) {
  const std::string where = "socketcan://" + opt.iface + ": ";
  if (opt.iface.empty() || opt.iface.size() >= IFNAMSIZ) {
    error = where + "interface name must have 1.." + std::to_string(IFNAMSIZ - 1) + " characters";
    return nullptr;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    error = where + "socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errno_text(e);
    if (e == EAFNOSUPPORT)
      error += " — this kernel has no AF_CAN (modules can, can-raw missing); run the `vm` tests in qemu";
    return nullptr;
  }
  auto fail = [&](const std::string& what) {
    error = where + what + ": " + errno_text(errno);
    ::close(fd);
    return nullptr;
  };
  const unsigned ifindex = if_nametoindex(opt.iface.c_str());
  if (ifindex == 0) return fail("no such interface (if_nametoindex)");

  if (!opt.filters.empty()) {
    std::vector<struct can_filter> v;
    for (const auto& fl : opt.filters) {
      struct can_filter cf;
      // Include CAN_EFF_FLAG in the mask so an 11-bit filter never matches 29-bit frames.
      cf.can_id = fl.id | (fl.extended ? CAN_EFF_FLAG : 0);
      cf.can_mask = (fl.mask & (fl.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG;
      v.push_back(cf);
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, v.data(),
                     static_cast<socklen_t>(v.size() * sizeof(struct can_filter))) < 0)
      return fail("setsockopt CAN_RAW_FILTER");
  }
  const can_err_mask_t err_mask = opt.error_frames ? CAN_ERR_MASK : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
    return fail("setsockopt CAN_RAW_ERR_FILTER");
  const int loop = opt.loopback ? 1 : 0, own = opt.recv_own ? 1 : 0, one = 1;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loop, sizeof loop) < 0)
    return fail("setsockopt CAN_RAW_LOOPBACK");
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0)
    return fail("setsockopt CAN_RAW_RECV_OWN_MSGS");
  if (opt.fd && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) < 0)
    return fail("setsockopt CAN_RAW_FD_FRAMES (kernel without CAN FD?)");
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) < 0)
    return fail("setsockopt SO_TIMESTAMP");
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0)
    return fail("setsockopt SO_RXQ_OVFL");
  if (opt.rcvbuf_bytes > 0) {
    // FORCE needs CAP_NET_ADMIN (root in the vm tests); fall back to the capped SO_RCVBUF.
    if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &opt.rcvbuf_bytes, sizeof opt.rcvbuf_bytes) < 0 &&
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &opt.rcvbuf_bytes, sizeof opt.rcvbuf_bytes) < 0)
      return fail("setsockopt SO_RCVBUF");
  }
  struct sockaddr_can addr;
  std::memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (::bind(fd, reinterpret_cast<struct sockaddr*>(&addr), sizeof addr) < 0) return fail("bind");
  return std::make_unique<SocketCanTransport>(fd, opt);
}

}  // namespace netrec::can
