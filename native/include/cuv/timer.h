#pragma once
// Wall-clock timings: seconds since a point, and stage timings for the report.

#include <chrono>
#include <map>
#include <string>

namespace cuv {

// Seconds from `start` to now.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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
