#include "steerfeel/lcm/socket.h"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <lcm/lcm-cpp.hpp>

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

}  // namespace steerfeel::lcmio
