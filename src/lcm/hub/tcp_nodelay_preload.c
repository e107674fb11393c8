/* LD_PRELOAD shim for LCM's Java TCP hub (lcm.lcm.TCPService), used by tools/lcm-hub and the
 * tests: sets TCP_NODELAY on every socket the hub accepts.
 *
 * Why: LCM 1.3.1's hub writes each forwarded message with several small writes (a
 * DataOutputStream straight on the socket) and never disables Nagle's algorithm, so each small
 * write after the first waits for the receiver's delayed ACK: measured here 44-89 ms per round
 * trip of a state and its answer. With TCP_NODELAY on the hub's sockets and on the clients'
 * (lcmio::TuneLcmSocket), the same round trip takes about 0.3 ms. The hub itself is unchanged. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

static void no_delay(int fd) {
  if (fd >= 0) {
    int one = 1;
    (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one); /* not TCP: harmless */
  }
}

int accept(int s, struct sockaddr* addr, socklen_t* len) {
  static int (*real)(int, struct sockaddr*, socklen_t*);
  if (!real) *(void**)&real = dlsym(RTLD_NEXT, "accept");
  const int fd = real(s, addr, len);
  no_delay(fd);
  return fd;
}

int accept4(int s, struct sockaddr* addr, socklen_t* len, int flags) {
  static int (*real)(int, struct sockaddr*, socklen_t*, int);
  if (!real) *(void**)&real = dlsym(RTLD_NEXT, "accept4");
  const int fd = real(s, addr, len, flags);
  no_delay(fd);
  return fd;
}
