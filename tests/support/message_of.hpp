// Test helper: the message of the exception a call throws.
#pragma once

#include <string>

#include <gtest/gtest.h>

namespace isim::testing {

// Runs f, expects an exception of type E, returns its message (a test failure if none).
template <class E, class F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception of the expected type";
  return "";
}

}  // namespace isim::testing
