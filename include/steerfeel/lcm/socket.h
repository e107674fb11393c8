#pragma once
// Client-side tuning of an LCM connection: over tcpq the library (1.3.1) sends each message in
// several small writes with Nagle's algorithm on; TCP_NODELAY makes each go out at once (see
// src/lcm/hub/tcp_nodelay_preload.c for the figures). No-op for other providers (memq).

namespace lcm {
class LCM;
}

namespace steerfeel::lcmio {

/// Sets TCP_NODELAY on the LCM object's socket if it is a TCP socket. Call again after a
/// reconnect (the file descriptor changes). Returns the descriptor it looked at (-1: none).
int TuneLcmSocket(::lcm::LCM& lcm);

/// Waits at most wait_s (< 0: 0) for the LCM socket and handles one message. *fd is the
/// descriptor last tuned; after a reconnect (a new descriptor) the new one is tuned first.
/// True: one message handled or the wait ended; false: no connection or LCM failed.
bool HandleOneFor(::lcm::LCM& lcm, int* fd, double wait_s);

}  // namespace steerfeel::lcmio
