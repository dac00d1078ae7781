// GoogleTest main for Quell's tests: first moves the test process (and so every process it
// starts) into a private network namespace with only `lo` up, so that nothing a DDS test
// does can leave the machine. Where that is not permitted (not root), the tests still run on
// the loopback-only DDS configuration, and this is said once.
#include <gtest/gtest.h>
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

bool bring_loopback_up() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  ifreq request{};
  std::strncpy(request.ifr_name, "lo", IFNAMSIZ - 1);
  bool ok = ioctl(fd, SIOCGIFFLAGS, &request) == 0;
  if (ok) {
    request.ifr_flags = static_cast<short>(request.ifr_flags | IFF_UP);
    ok = ioctl(fd, SIOCSIFFLAGS, &request) == 0;
  }
  close(fd);
  return ok;
}

void enter_private_network() {
  if (std::getenv("QUELL_TEST_SHARED_NETWORK") != nullptr) return;  // opt out, e.g. for tshark
  if (unshare(CLONE_NEWNET) != 0) {
    std::fprintf(stderr, "note: no private network namespace (%s); DDS stays on loopback by configuration\n",
                 std::strerror(errno));
    return;
  }
  if (!bring_loopback_up()) {
    std::fprintf(stderr, "error: in a private network namespace but could not bring lo up\n");
    std::exit(1);
  }
  // Tests that count this namespace's traffic look for it.
  setenv("QUELL_TEST_PRIVATE_NETWORK", "1", 1);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Discovery (--gtest_list_tests) needs no network.
  if (!::testing::GTEST_FLAG(list_tests)) enter_private_network();
  return RUN_ALL_TESTS();
}
