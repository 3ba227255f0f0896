#pragma once
// Wall-clock stage timings for the report.

#include <chrono>
#include <map>
#include <string>

namespace cuv {

class StageTimer {
 public:
  explicit StageTimer(std::map<std::string, double>& timings) : timings_(timings) {}
  // Adds the time since the previous lap (or construction) to `stage`.
  void lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    timings_[stage] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  // Starts the next lap now, leaving the time since the previous one uncounted.
  void skip() { last_ = std::chrono::steady_clock::now(); }

 private:
  std::map<std::string, double>& timings_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace cuv
