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

  /// `first_step`: the steps already done (a stage continued from a checkpoint).
  ProgressMeter(const Logger& log, std::string label, long steps, long first_step = 0, double interval_s = 1.0)
      : log_(log), label_(std::move(label)), steps_(steps), interval_(interval_s), last_step_(first_step) {}

  /// True when a line should be printed now (a logger exists and the interval passed).
  bool due() const { return log_ && seconds(last_) >= interval_; }

  /// Prints "label step k/n (p%)  t = ..  dt = ..  open-close ..  energy ..  elapsed ..
  /// remaining ..". The remaining time is the recent wall time per step times the steps
  /// left: the rate between lines, smoothed over the last few (weight ½ each). A fracture
  /// run slows by ten times or more once its burst begins, and the average since the
  /// start then promised minutes for what took an hour (the tunnel's production size).
  /// With converted >= 0 (a zone.adaptive waits or converted), the elements converted in
  /// all and since the last line come after the energy.
  void report(long step, double t, double dt, int open_close, double energy, long converted = -1) {
    const Clock::time_point now = Clock::now();
    if (step > last_step_) {
      const double per_step = std::chrono::duration<double>(now - last_).count() / static_cast<double>(step - last_step_);
      per_step_ = per_step_ > 0 ? 0.5 * (per_step_ + per_step) : per_step;
      last_step_ = step;
    }
    last_ = now;
    if (!log_) return;
    const double elapsed = seconds(start_);
    const double remaining = per_step_ * static_cast<double>(steps_ - step);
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
  long last_step_;         // the step of the last line (or the first step)
  double per_step_ = 0;    // s of wall time per step, recent
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

}  // namespace nmmkit::coupling
