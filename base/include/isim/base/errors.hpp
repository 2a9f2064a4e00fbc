// Error types shared by every InterceptSim library.
//
// Three tiers (conventions #9): debug asserts for developer assumptions, ISIM_CHECK for
// always-on invariants (throws InvariantError), and InputError for anything a user wrote.
#pragma once

#include <stdexcept>
#include <string>

namespace isim {

// Bad user input: malformed or out-of-range configuration, missing file. CLI exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A broken internal invariant (a bug, not bad input). CLI exit code 1.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace isim

#define ISIM_CHECK(cond, msg)                                                          \
  do {                                                                                 \
    if (!(cond))                                                                       \
      throw ::isim::InvariantError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                   ": check failed: " #cond ": " + (msg));             \
  } while (0)
