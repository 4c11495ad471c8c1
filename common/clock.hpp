#pragma once
// Wall-clock timing for phase reports (summary.json, benchmarks).
#include <chrono>

namespace nmmkit {

using Clock = std::chrono::steady_clock;

/// Seconds elapsed since t0.
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace nmmkit
