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

// Bad input found in one field of a config struct, before the file it came from is known: the
// field's key (dotted, relative to the struct the check was given, e.g. "camera.rate_hz") and
// the reason. The loader that knows the file rethrows it with file:line and the full key.
class FieldError : public InputError {
 public:
  FieldError(std::string key, std::string reason)
      : InputError(key + ": " + reason), key_(std::move(key)), reason_(std::move(reason)) {}
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string key_, reason_;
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
