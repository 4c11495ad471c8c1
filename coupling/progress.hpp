#pragma once
// A progress line for long stages, at most once per interval (default 1 s), through the
// Logger. Checking whether a line is due costs one clock read; nothing is formatted or
// allocated between lines.
#include <chrono>
#include <cstdio>
#include <string>

#include "coupling/log.hpp"

namespace nmmkit::coupling {

class ProgressMeter {
 public:
  using Clock = std::chrono::steady_clock;

  ProgressMeter(const Logger& log, std::string label, long steps, double interval_s = 1.0)
      : log_(log), label_(std::move(label)), steps_(steps), interval_(interval_s) {}

  /// True when a line should be printed now (a logger exists and the interval passed).
  bool due() const { return log_ && seconds(last_) >= interval_; }

  /// Prints "label step k/n (p%)  t = ..  dt = ..  open-close ..  energy ..  elapsed ..
  /// remaining ..". The remaining time is the elapsed time per step times the steps left.
  /// With converted >= 0 (a zone.adaptive waits or converted), the elements converted in
  /// all and since the last line come after the energy.
  void report(long step, double t, double dt, int open_close, double energy, long converted = -1) {
    last_ = Clock::now();
    if (!log_) return;
    const double elapsed = seconds(start_);
    const double remaining = step > 0 ? elapsed / static_cast<double>(step) * static_cast<double>(steps_ - step) : 0;
    char conv[96] = "";
    if (converted >= 0) {
      std::snprintf(conv, sizeof conv, "converted %ld elements (+%ld)  ", converted, converted - last_converted_);
      last_converted_ = converted;
    }
    char buf[420];
    std::snprintf(buf, sizeof buf,
                  "%s step %ld/%ld (%.0f%%)  t = %.6g s  dt = %.3g s  open-close %d  energy %.6g J  %s"
                  "elapsed %.1f s  remaining %.1f s",
                  label_.c_str(), step, steps_, 100.0 * static_cast<double>(step) / static_cast<double>(steps_), t,
                  dt, open_close, energy, conv, elapsed, remaining);
    log_(LogLevel::Info, buf);
  }

  double elapsed() const { return seconds(start_); }

 private:
  static double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  Logger log_;
  std::string label_;
  long steps_;
  double interval_;
  long last_converted_ = 0;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

}  // namespace nmmkit::coupling
