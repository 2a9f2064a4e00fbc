// The messages between the ranks of a campaign (private to campaign/): length-prefixed fields in
// one byte string, the outcome of a step as the CLI's exit codes, and run lists as ranges.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "isim/base/errors.hpp"

namespace isim::campaign {

// Length-prefixed fields in one byte string: the messages between ranks.
class Packer {
 public:
  Packer& Str(const std::string& s) {
    bytes_ += std::to_string(s.size()) + ":" + s;
    return *this;
  }
  Packer& Int(long long v) { return Str(std::to_string(v)); }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::string& bytes) : b_(bytes) {}
  std::string Str() {
    const std::size_t colon = b_.find(':', pos_);
    ISIM_CHECK(colon != std::string::npos, "batch message truncated");
    const std::size_t n = std::stoull(b_.substr(pos_, colon - pos_));
    ISIM_CHECK(colon + 1 + n <= b_.size(), "batch message truncated");
    std::string s = b_.substr(colon + 1, n);
    pos_ = colon + 1 + n;
    return s;
  }
  long long Int() { return std::stoll(Str()); }

 private:
  const std::string& b_;
  std::size_t pos_ = 0;
};

// The outcome of a step on one rank: 0 ok, 1 runtime failure, 2 bad input (the CLI's codes).
struct Status {
  int code = 0;
  std::string message;
};

inline Status StatusOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    return {2, x.what()};
  } catch (const std::exception& x) {
    return {1, x.what()};
  } catch (...) {
    return {1, "unknown exception"};
  }
}

inline std::string Pack(const Status& s) { return Packer().Int(s.code).Str(s.message).take(); }
inline Status UnpackStatus(Unpacker& u) {
  Status s;
  s.code = static_cast<int>(u.Int());
  s.message = u.Str();
  return s;
}

// Rethrows a failure another rank reported, as the same kind of exception.
[[noreturn]] inline void Throw(const Status& s) {
  if (s.code == 2) throw InputError(s.message);
  throw std::runtime_error(s.message);
}

// Run lists as ranges of consecutive runs (a fresh campaign is one range, a resumed one nearly so).
inline void PackRuns(Packer* p, const std::vector<int>& runs) {
  std::vector<std::pair<int, int>> ranges;  // (first, count)
  for (int i : runs) {
    if (!ranges.empty() && ranges.back().first + ranges.back().second == i) ++ranges.back().second;
    else ranges.push_back({i, 1});
  }
  p->Int(static_cast<long long>(ranges.size()));
  for (const auto& [first, count] : ranges) p->Int(first).Int(count);
}

inline std::vector<int> UnpackRuns(Unpacker& u) {
  std::vector<int> runs;
  for (long long n = u.Int(); n > 0; --n) {
    const int first = static_cast<int>(u.Int()), count = static_cast<int>(u.Int());
    for (int i = 0; i < count; ++i) runs.push_back(first + i);
  }
  return runs;
}

}  // namespace isim::campaign
