#pragma once
// The two kinds of error every disnode library throws, so that the program maps them to exit
// statuses in one place: bad input the user can correct (exit 2) and a failure while running
// (exit 1). Each library derives its own types from one of them; what() is one sentence for
// the user, naming the file, line, key or option where there is one.

#include <stdexcept>

namespace disnode {

// Bad input: a file, an option or a setting that is wrong, found before or while it is used.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure at run time that no input of the user's caused: a write that failed (disk full, a
// closed pipe), a socket or library that stopped working.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace disnode
