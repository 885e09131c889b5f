#pragma once
// The input error of disnode::render: bad settings, a bad snapshot, a file that cannot be
// created, a missing external program. The message says what and where. A write that fails
// part way (a full disk) is a disnode::RunError.

#include <string>

#include "dynamics/error.hpp"

namespace disnode::render {

// Bad input for the renderer (the program prints the message and exits 2).
class Error : public InputError {
 public:
  explicit Error(const std::string& message) : InputError(message) {}
};

}  // namespace disnode::render
