// The guest's kernel CAN stack and can-utils as peers, through raw PF_CAN sockets only (no
// netrec code). Runs under scripts/vcan-vm (label vm). When a netrec SocketCAN test fails and
// this one passes, the fault is in netrec, not in the environment.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace {

int open_raw(const char* ifname, bool fd_frames = false) {
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return -errno;
  if (fd_frames) {
    int on = 1;
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) return -errno;
  }
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", ifname);
  if (ioctl(s, SIOCGIFINDEX, &ifr) != 0) return -errno;
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return -errno;
  return s;
}

bool wait_readable(int s, int ms) {
  pollfd p{s, POLLIN, 0};
  return poll(&p, 1, ms) == 1;
}

TEST(KernelCan, AfCanExistsAndVcanInterfacesAreUp) {
  int s = open_raw("vcan0");
  ASSERT_GE(s, 0) << "vcan0: " << std::strerror(-s);
  close(s);
  s = open_raw("vcan1");
  ASSERT_GE(s, 0) << "vcan1: " << std::strerror(-s);
  close(s);
}

TEST(KernelCan, TwoSocketsSeeEachOthersFramesNotOwn) {
  int a = open_raw("vcan0"), b = open_raw("vcan0");
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  can_frame f{};
  f.can_id = 0x123;
  f.len = 3;
  f.data[0] = 1, f.data[1] = 2, f.data[2] = 3;
  ASSERT_EQ(write(a, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  ASSERT_TRUE(wait_readable(b, 2000));
  can_frame g{};
  ASSERT_EQ(read(b, &g, sizeof g), static_cast<ssize_t>(sizeof g));
  EXPECT_EQ(g.can_id, 0x123u);
  EXPECT_EQ(g.len, 3);
  EXPECT_EQ(0, std::memcmp(g.data, f.data, 3));
  EXPECT_FALSE(wait_readable(a, 100)) << "recv_own_msgs is off by default";
  close(a);
  close(b);
}

TEST(KernelCan, FdFramesOnVcan0ButNotOnClassicVcan1) {
  int a = open_raw("vcan0", true), b = open_raw("vcan0", true);
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  canfd_frame f{};
  f.can_id = 0x321;
  f.len = 64;
  f.flags = CANFD_BRS;
  for (int i = 0; i < 64; ++i) f.data[i] = static_cast<uint8_t>(i);
  ASSERT_EQ(write(a, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  ASSERT_TRUE(wait_readable(b, 2000));
  canfd_frame g{};
  ASSERT_EQ(read(b, &g, sizeof g), static_cast<ssize_t>(CANFD_MTU));
  EXPECT_EQ(g.len, 64);
  EXPECT_EQ(0, std::memcmp(g.data, f.data, 64));
  close(a);
  close(b);
  int c = open_raw("vcan1", true);
  ASSERT_GE(c, 0);
  EXPECT_LT(write(c, &f, sizeof f), 0) << "vcan1 has MTU 16 (classic only)";
  EXPECT_EQ(errno, EINVAL);
  close(c);
}

// can-utils cansend (a real peer process) -> our raw socket.
TEST(KernelCan, CansendFramesArriveOnARawSocket) {
  int s = open_raw("vcan0");
  ASSERT_GE(s, 0);
  ASSERT_EQ(0, std::system("cansend vcan0 1ABCDEF0#0102030405060708"));
  ASSERT_TRUE(wait_readable(s, 2000));
  can_frame g{};
  ASSERT_EQ(read(s, &g, sizeof g), static_cast<ssize_t>(sizeof g));
  EXPECT_EQ(g.can_id, 0x1ABCDEF0u | CAN_EFF_FLAG);
  ASSERT_EQ(g.len, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(g.data[i], i + 1);
  close(s);
}

}  // namespace
