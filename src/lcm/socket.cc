#include "steerfeel/lcm/socket.h"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <algorithm>

#include <lcm/lcm-cpp.hpp>

#include "steerfeel/lcm/timing.h"

namespace steerfeel::lcmio {

int TuneLcmSocket(::lcm::LCM& lcm) {
  const int fd = lcm.getFileno();
  if (fd < 0) return fd;
  int type = 0;
  socklen_t len = sizeof type;
  if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_STREAM) return fd;
  int one = 1;
  (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // not TCP (unix): no-op
  return fd;
}

bool HandleOneFor(::lcm::LCM& lcm, int* fd, double wait_s) {
  if (lcm.getFileno() != *fd) *fd = TuneLcmSocket(lcm);  // reconnected
  if (*fd < 0) return false;  // tcpq: the hub is not reachable
  switch (WaitReadable(*fd, std::max(0.0, wait_s))) {
    case WaitResult::kTimeout: return true;
    case WaitResult::kFailed: return false;
    case WaitResult::kReadable: break;
  }
  return lcm.handle() == 0;
}

}  // namespace steerfeel::lcmio
