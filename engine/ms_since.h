#pragma once
// Stage timings of the engine's answers (StageTiming, SceneResult): wall-clock milliseconds on the
// steady clock.
#include <chrono>

namespace affordance::engine {

using Clock = std::chrono::steady_clock;

inline double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace affordance::engine
