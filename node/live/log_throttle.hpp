#pragma once
// One kind of log line at most once a second: a peer that floods the node with something worth a
// line (malformed datagrams, entities joining and leaving, a clashing identity) cannot flood its
// log. The lines held back are counted and said in the next line written, or at the end.

#include <cstdint>

namespace disnode::node {

class LogThrottle {
 public:
  // Whether a line may be written at unix_s: yes when none was in the last second (and then
  // held_back() says how many were not written since the last one), else it is counted.
  bool allow(double unix_s) {
    if (unix_s - last_unix_s_ < 1.0) {
      ++pending_;
      return false;
    }
    last_unix_s_ = unix_s;
    held_back_ = pending_;
    pending_ = 0;
    return true;
  }

  // Lines not written between the one allow() just let through and the one before it.
  std::uint64_t held_back() const { return held_back_; }

  // Lines not written since the last one written.
  std::uint64_t pending() const { return pending_; }

 private:
  double last_unix_s_ = -1e300;
  std::uint64_t held_back_ = 0;
  std::uint64_t pending_ = 0;
};

}  // namespace disnode::node
