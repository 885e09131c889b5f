#pragma once
// Bad input from the command line or the environment (an unwritable path, a bad address): the
// program prints what() and exits with status 2, like a configuration file error.

#include "dynamics/error.hpp"

namespace disnode::node {

class UsageError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace disnode::node
