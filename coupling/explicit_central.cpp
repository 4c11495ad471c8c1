// The explicit central-difference scheme (stepper.hpp, explicit_system.hpp).
#include <cstdio>

#include "common/clock.hpp"
#include "coupling/progress.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

StageReport Stepper::explicit_central(const Stage& stage, const StepObserver& observe) {
  const auto t_stage = Clock::now();
  StageReport report;
  report.kind = Stage::Kind::Dynamic;
  report.scheme = "explicit";
  report.mass = "lumped";
  const long n = step_count(stage);
  const double dt = stage.time / static_cast<double>(n);
  report.steps = n;
  report.dt = dt;
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  const CriticalStep crit = critical_time_step(beta_r);
  report.critical_dt = crit.dt;
  if (log_) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "explicit stage (line %d): dt = %.3g s, critical %.3g s (Gershgorin bound, limited at (%.4g, "
                  "%.4g)); h_min/c_p = %.3g s",
                  stage.line, dt, crit.dt, crit.centroid.x(), crit.centroid.y(), crit.h_over_cp);
    log_(LogLevel::Info, buf);
  }
  setup_dynamic(stage, dt, &report);
  last_mass_lumped_ = true;
  const bool damped = alpha != 0 || beta_r != 0 || sys_.has_cdash;
  const int solves0 = explicit_.stats().solves;
  const double t0 = m_.time;
  Eigen::VectorXd& d_v = m_.velocity;
  Eigen::VectorXd& d_a = m_.acceleration;
  update_internal_force();

  // Initial acceleration from the scheme's own equation: A* a0 = R(t0) − C v0.
  residual(t0, R_);
  if (damped) damping_times_add(true, alpha, beta_r, d_v, R_, -1);
  explicit_.solve(R_, d_a);
  report.initial_acceleration = "solved";
  report.energy_start = total_energy();

  ProgressMeter meter(log_, "explicit", n);
  for (long s = 1; s <= n; ++s) {
    const double t1 = t0 + static_cast<double>(s) * dt;
    auto tc = Clock::now();
    u_.noalias() = d_v + (dt / 2) * d_a;  // v_{n+½}
    dd_.noalias() = dt * u_;
    apply_increment(dd_);
    m_.time = t1;
    report.update_s += seconds_since(tc);
    tc = Clock::now();
    residual(t1, R_);
    if (damped) damping_times_add(true, alpha, beta_r, u_, R_, -1);
    report.rhs_s += seconds_since(tc);
    tc = Clock::now();
    explicit_.solve(R_, d_a);
    d_v.noalias() = u_ + (dt / 2) * d_a;
    report.solve_s += seconds_since(tc);
    tc = Clock::now();
    check_bounded(stage, s, t1);
    if (observe) observe({s, n, t1, dt, 0, s == n});
    if (meter.due()) meter.report(s, t1, dt, 0, total_energy());
    report.observe_s += seconds_since(tc);
  }
  report.solves = explicit_.stats().solves - solves0;
  report.energy_end = total_energy();
  report.time = m_.time;
  report.assemble_s = sys_.assemble_s;
  report.wall_s = seconds_since(t_stage);
  return report;
}

}  // namespace nmmkit::coupling
