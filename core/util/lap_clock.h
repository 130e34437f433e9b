#pragma once
// Milliseconds of consecutive stages: each Lap() returns the time since the previous Lap (or
// since construction) on the steady clock, so a sequence of laps never overlaps and sums to at
// most the time the whole sequence took.
#include <chrono>

namespace affordance::core {

class LapClock {
 public:
  double Lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace affordance::core
