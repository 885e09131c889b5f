#pragma once
// The UNIX clock (CLOCK_REALTIME, std::chrono::system_clock) in seconds since 1970-01-01 00:00
// UTC: the time the node stamps its frames and PDUs with, the kernel stamps received datagrams
// with (Datagram::received_at) and pcap files keep.

#include <chrono>

namespace disnode::node {

// A time of the UNIX clock, s since 1970-01-01 00:00 UTC.
inline double unix_s(std::chrono::system_clock::time_point time) {
  return std::chrono::duration<double>(time.time_since_epoch()).count();
}

// Now on the UNIX clock, s.
inline double unix_now_s() {
  return unix_s(std::chrono::system_clock::now());
}

}  // namespace disnode::node
