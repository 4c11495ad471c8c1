// The implicit Newmark scheme (stepper.hpp) with the open-close iteration of joints and
// contacts in every step and DDA-like step cuts for steps whose states do not settle.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/clock.hpp"
#include "common/format.hpp"
#include "coupling/progress.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

// Newmark is unconditionally stable for β ≥ γ/2, so a long step runs, but resolves only
// periods of about 10 Δt and up (average acceleration: period error (ω Δt)²/12, 3 % at
// 10 steps per period), waves of 10 Δt c_p and longer. When that is longer than the
// model, no wave that fits in it is followed: the stage is quasi-static in effect, the
// deck may not intend it (tests/extremes: the bar's pulse of 1e-3 s at dt = 1e-3 s kept
// 4 % of its energy), so say so.
void Stepper::warn_if_waves_unresolved(const Stage& stage, double dt) const {
  if (!log_ || m_.n_elements() == 0) return;
  double cp = 0;
  Vec2 lo = m_.element_centroid(0), hi = lo;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    cp = std::max(cp, p_wave_speed(*m_.element_material[e], m_.scene->plane));
    const Vec2 c = m_.element_centroid(e);
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  }
  const double extent = (hi - lo).maxCoeff();  // m, between the outermost element centroids
  const double shortest = 10 * dt * cp;       // m, the shortest wave the step follows
  if (!(shortest > extent)) return;
  log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) + "): dt = " + fmt_g(dt) +
                           " s follows only periods above about 10 dt = " + fmt_g(10 * dt) +
                           " s, P waves longer than " + fmt_g(shortest) + " m (c_p = " + fmt_g(cp) +
                           " m/s), and the model is " + fmt_g(extent) +
                           " m across: no wave that fits in it is resolved and the stage is quasi-static in effect. "
                           "For waves use dt <= " + fmt_g(extent / (10 * cp)) +
                           " s (or scheme = \"explicit\"); for slow loading this is what you want");
}

// A load table is followed by the step only where each of its segments takes enough
// steps. Measured on the cavern wave (tests/extremes: a 2 ms triangle pulse, segments of
// 1 ms; the displacement peaks 10 m and 20 m above the crown against the time-converged
// run): 10 steps per segment keep them within 1 %, 5 steps let the 20 m peak drift by
// 5 % (the period error (ω Δt)²/12 grows with the distance the pulse travels), 1 step
// takes 25 % off, and a 2 ms step samples the pulse at its zeros only, so the model never
// moves. The deck rarely means that; say so. (A function of time states no time scale and
// is not checked.) 10 steps per segment is also what warn_if_waves_unresolved assumes.
constexpr double kStepsPerRamp = 10;
void Stepper::warn_if_loads_unresolved(const Stage& stage, double t0, double dt) const {
  if (!log_) return;
  const double t1 = t0 + stage.time;
  double ramp = std::numeric_limits<double>::infinity();
  int line = 0;
  auto consider = [&](const Value& v, int at) {
    const double r = v.shortest_ramp(t0, t1);
    if (r < ramp) ramp = r, line = at;
  };
  for (const auto& l : m_.loads)
    if (l.active)
      for (const Value& v : l.values) consider(v, l.line);
  for (const auto& p : m_.penalties)
    if (p.active) {
      if (p.ux) consider(*p.ux, p.line);
      if (p.uy) consider(*p.uy, p.line);
    }
  if (!(dt > ramp / kStepsPerRamp)) return;
  log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) + "): the load at line " +
                           std::to_string(line) + " changes over " + fmt_g(ramp) +
                           " s (its table's shortest segment) and dt = " + fmt_g(dt) + " s takes " +
                           fmt_g(ramp / dt) + " steps over it: the load's shape is not followed. Use dt <= " +
                           fmt_g(ramp / kStepsPerRamp) + " s (" + fmt_g(kStepsPerRamp) +
                           " steps per segment) or scheme = \"explicit\"");
}

// The start of a Newmark stage: the initial acceleration, the effective matrix for the
// first step, and the warnings about the stage's settings.
void Stepper::newmark_start(const Stage& stage, bool lumped, bool damped, StageReport& report) {
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  const double t0 = run_.t0, dt = run_.dt, h = run_.h;
  const double b = stage.beta, g = stage.gamma;
  Eigen::VectorXd& d_v = m_.velocity;
  Eigen::VectorXd& d_a = m_.acceleration;
  update_internal_force();

  // Initial acceleration: M a0 = R(t0) − C v0, unless the state already satisfies it (at
  // rest in equilibrium, or continuing a stage with the same mass).
  residual(t0, R_);
  if (damped) damping_times_add(lumped, alpha, beta_r, d_v, R_, -1), add_support_rate_damping(beta_r, t0, t0 + h, R_);
  w_ = R_;
  sys_.mass_times_add(lumped, d_a, w_, -1);
  double scale = fint_.norm();
  tmp_.setZero();
  force_->add(t0, tmp_);
  scale += tmp_.norm() + R_.norm();
  if (w_.norm() <= 1e-9 * scale) {
    report.initial_acceleration = d_v.isZero(0) && d_a.isZero(0) ? "at rest" : "kept";
  } else {
    report.initial_acceleration = "solved";
    if (lumped) {
      d_a.array() = R_.array() / sys_.mlump.array();
    } else {
      const int before = solver_.stats().factorizations;
      factorize_held(Held::Mass);
      report.factorizations += solver_.stats().factorizations - before;
      d_a = R_;
      solver_.solve_in_place(d_a);
    }
  }
  setup_dynamic(stage, h, &report);
  report.energy_start = total_energy();

  if (has_pnmm() && g <= 0.5 && log_)
    log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) +
                             "): a PNMM model with gamma = 0.5 has no numerical damping; penalty supports and "
                             "fragments in contact then ring undamped and can break links spuriously: consider "
                             "gamma = 0.6, beta = 0.3025");
  if (2 * b < g && log_) {  // conditionally stable: ω Δt ≤ (γ/2 − β)^(−1/2)
    const double omega = critical_time_step().omega_max;
    const double limit = 1 / (omega * std::sqrt(g / 2 - b));
    if (dt > limit)
      log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) + "): beta = " + fmt_g(b) +
                               " < gamma/2 is stable only for dt <= " + fmt_g(limit) + " s here, and dt = " +
                               fmt_g(dt) + " s; use beta >= gamma/2 (e.g. the default 0.25, 0.5)");
  }
  warn_if_waves_unresolved(stage, dt);
  warn_if_loads_unresolved(stage, t0, dt);
}

StageReport Stepper::newmark(const Stage& stage, const StepObserver& observe) {
  const auto t_stage = Clock::now();
  const bool resume = begin_stage_run();
  StageReport& report = run_.report;
  const long n = step_count(stage);
  const double dt = stage.time / static_cast<double>(n);
  if (!resume) {
    report.kind = Stage::Kind::Dynamic;
    report.scheme = "newmark";
    report.mass = stage.mass;
    report.steps = n;
    report.dt = dt;
    run_.t0 = m_.time;
    run_.n = n;
    run_.dt = dt;
    run_.h = dt;  // the step in use: dt, or dt / 2^cut while contact states do not settle
  }
  const bool lumped = stage.mass == "lumped";
  const double alpha = stage.damping_alpha, beta_r = stage.damping_beta;
  ensure_matrices(lumped);
  last_mass_lumped_ = lumped;
  // PNMM crack and particle contacts: a dashpot β_c K_contact with β_c = Δt on every
  // closed contact. Contacts between fragments of a few particles are stiff springs on
  // small masses (ω Δt ≫ 1); without dissipation the open-close switching of hundreds of
  // them pumped energy into a fractured bar without bound (tension bar, 2316 particles:
  // kinetic + strain energy 88 J -> 5e6 J in 200 steps); with it the energy decays. The
  // ratio of this damping at frequency ω is ξ = ω Δt / 2: critical and above only for
  // modes the step does not resolve anyway.
  contact_damping_ = has_pnmm() ? dt : 0.0;  // β_c = Δt of the stage, sub-steps too
  const bool damped = alpha != 0 || beta_r != 0 || sys_.has_cdash || contact_damping_ > 0;
  const int solves0 = solver_.stats().solves;
  const double t0 = run_.t0;
  Eigen::VectorXd& d_v = m_.velocity;
  Eigen::VectorXd& d_a = m_.acceleration;
  double& h = run_.h;
  if (resume) {
    setup_dynamic(stage, h, &report);
    if (log_)
      log_(LogLevel::Info, "newmark stage (line " + std::to_string(stage.line) + "): continued from step " +
                               std::to_string(run_.step) + " of " + std::to_string(n) + " at t = " + fmt_g(m_.time) +
                               " s");
  } else {
    newmark_start(stage, lumped, damped, report);
  }
  const double b = stage.beta, g = stage.gamma;
  const double a2 = 1 / (2 * b) - 1, a3 = 1 - g / b;
  const int oc_limit = interface_iteration_limit(false);
  // Time-step control (as DDA's): a step whose contact states do not settle in oc_limit
  // open-close iterations is redone from its start as two half steps, down to
  // dt / 2^max_cuts, or until ω h ≤ 1 for the points still changing: only then is a
  // PNMM step accepted unsettled (an NMM joint model stops at the floor). An unsettled
  // step accepts states its displacement does not satisfy: a point
  // left open while it penetrates, a slide whose τmax lags σn. That lag is an explicit
  // coupling of the contact stiffness k; on a fragment of mass m it grows like
  // (ω h)² per step, ω² = k/m, and a one-particle fragment under a Brazilian disc's
  // platen (ω dt ≈ 70 at dt = 5 µs) blew up within a few steps. Smaller steps settle:
  // the inertia term M/(β h²) dominates K_eff, so each contact point decouples from the
  // others, and where they still chatter the lag is harmless once ω h ≤ 1 (cutting on to
  // the floor cost 130 s per step in the fragmenting disc). Sub-steps are counted in
  // ticks of dt / 2^max_cuts; after two settled sub-steps the step doubles again where
  // the coarser grid allows. Links are checked after every sub-step: a crack runs at a
  // good fraction of the wave speed, and checked once per Δt the Brazilian disc's main
  // crack came out as a diffuse band (the first 100 links spanned 0.29 D, not 0.45 D).
  const int max_cuts = has_pnmm() || !m_.interfaces.empty() ? m_.scene->contact.max_step_halvings : 0;
  const long ticks = 1L << max_cuts;
  int& cut = run_.cut;
  int& settled_run = run_.settled_run;
  if (!resume) report.min_substep = dt;
  ProgressMeter meter(log_, "newmark", n, run_.step);
  // Makes the system for the step in use. The contact dashpot keeps β_c = Δt in
  // sub-steps: a model property of the stage, so a cut step damps the fragments as its
  // uncut neighbours do (β_c = h let a tension bar's fragments ring 4 % above σt).
  auto use_step = [&](double step) {
    if (step == h) return;
    h = step;
    setup_dynamic(stage, h, &report);
  };
  // After fracture or a new set of particle pairs the system is set up again.
  auto reprepare = [&] {
    ensure_matrices(lumped);
    setup_dynamic(stage, h, &report);
  };
  for (long s = run_.step + 1; s <= n; ++s) {
    int open_close = 0;  // open-close iterations of the step's last sub-step
    for (long pos = 0; pos < ticks;) {
      while (cut > 0 && settled_run >= 2 && pos % (ticks >> (cut - 1)) == 0) --cut, settled_run = 0;
      const long len = ticks >> cut;
      const double t1 = t0 + (static_cast<double>(s - 1) + static_cast<double>(pos + len) / static_cast<double>(ticks)) * dt;
      auto tc = Clock::now();
      use_step(dt / static_cast<double>(1L << cut));
      const double c0 = 1 / (b * h * h), a1 = 1 / (b * h), a4 = h * (1 - g / (2 * b));
      contact_time_ = t1;
      if (has_pnmm()) {
        if (find_contacts(t1)) setup_system();
        if (held_ != Held::Effective) reprepare();
      }
      open_close = 0;
      bool final_pass = false;  // the re-solve of an accepted unsettled step
      bool settled = true;      // the states settled (else the step was accepted or is redone)
      bool redo = false;        // the sub-step is redone as two halves
      for (;;) {
        residual(t1, R_);  // state n, loads at t_{n+1}
        if (contact_damping_ > 0) contacts_.add_wall_dashpot_loads(m_, total(), contact_time_, contact_damping_, R_);
        w_.noalias() = a1 * d_v + a2 * d_a;
        sys_.mass_times_add(lumped, w_, R_, 1);
        if (damped) {
          u_.noalias() = a3 * d_v + a4 * d_a;
          damping_times_add(lumped, alpha, beta_r, u_, R_, -1);
          add_support_rate_damping(beta_r, t1 - h, t1 + h, R_);  // ū̇ at t_{n+1}, where C v_{n+1} acts
        }
        report.rhs_s += seconds_since(tc);
        tc = Clock::now();
        solver_.solve_in_place(R_);  // R_ = Δd
        report.solve_s += seconds_since(tc);
        tc = Clock::now();
        if (!has_interfaces() || final_pass) break;
        ++open_close;
        // Modes changed: new K_eff. Only sliding τ changed (implicit friction, see
        // nmm/interface.hpp, 5.): the same K_eff, solved again with the new loads.
        const StateChanges changed = update_interface_states(R_);
        if (changed.none()) break;
        if (open_close > 1 && same_solution(R_)) {  // flips on rounding only: settled
          if (changed.modes > 0) {
            refresh_interface_stiffness();  // K_eff for the latest states
            setup_dynamic(stage, h, &report);
          }
          break;
        }
        if (open_close >= oc_limit) {
          settled = false;
          // Redone as two half steps while the lag could grow: ω h > 1 for the stiffest
          // point still changing (an explicit coupling is stable below ω h ≈ 2).
          if (cut < max_cuts && changed.omega * h > 1) {
            if (log_)
              log_(LogLevel::Debug, "newmark step " + std::to_string(s) + ", t = " + fmt_g(t1) + " s: " +
                                        std::to_string(changed.modes + changed.tractions) +
                                        " contact points still changing after " + std::to_string(oc_limit) +
                                        " open-close iterations, the stiffest at omega h = " +
                                        fmt_g(changed.omega * h) + ": the step " + fmt_g(h) + " s is halved");
            redo = true;
            break;
          }
          if (!has_pnmm())
            throw std::runtime_error(
                "newmark stage (line " + std::to_string(stage.line) + "): step " + std::to_string(s) +
                " at t = " + fmt_g(t1) + " s: the joint states did not settle in " + std::to_string(oc_limit) +
                " open-close iterations (" + std::to_string(changed.modes + changed.tractions) +
                " interface points still changing)" +
                (max_cuts > 0 ? ", even with the step cut to " + fmt_g(h) + " s" : "") +
                "; use a smaller dt or raise contact.params{ max_open_close = ..., max_step_halvings = ... }");
          // Fragments rattling in contact: accept the step with the last states (as
          // discrete-element codes do) and report it, rather than stop a fracture run.
          if (unsettled_steps_++ == 0 && log_)
            log_(LogLevel::Warn, "newmark stage (line " + std::to_string(stage.line) + "): step " +
                                     std::to_string(s) + " at t = " + fmt_g(t1) +
                                     " s: contact states did not settle in " + std::to_string(oc_limit) +
                                     " open-close iterations (" + std::to_string(changed.modes + changed.tractions) +
                                     " points still changing, the stiffest at omega h = " +
                                     fmt_g(changed.omega * h) + " with h = " + fmt_g(h) +
                                     " s); the step is accepted with the last states. Further such steps are "
                                     "counted in summary.json (unsettled_contact_steps)");
          // One more solve with the accepted states, so that the step's displacement is
          // the one those states give (not the solve before their last update).
          if (changed.modes > 0) {
            refresh_interface_stiffness();
            setup_dynamic(stage, h, &report);
          }
          final_pass = true;
          continue;
        }
        prev_dd_ = R_;
        if (changed.modes > 0) {
          refresh_interface_stiffness();  // a mode changed: new K_eff values, same pattern
          setup_dynamic(stage, h, &report);
        }
        report.update_s += seconds_since(tc);
        tc = Clock::now();
      }
      report.max_open_close = std::max(report.max_open_close, open_close);
      report.total_open_close += open_close;
      if (redo) {
        // Back to the states at the start of the sub-step (nothing else moved yet).
        reset_interface_states();
        refresh_interface_stiffness();
        ++cut;
        settled_run = 0;
        ++report.step_cuts;
        report.update_s += seconds_since(tc);
        continue;
      }
      if (has_interfaces()) commit_interface_states();
      // a_{n+1} = c0 Δd − a1 v_n − a2 a_n;  v_{n+1} = v_n + h ((1−γ) a_n + γ a_{n+1}).
      w_ = c0 * R_ - w_;
      d_v += h * ((1 - g) * d_a + g * w_);
      d_a.swap(w_);
      apply_increment(R_);
      m_.time = t1;
      if (has_pnmm()) {
        contacts_.record_wall_forces(m_, total(), contact_time_);
        if (fracture_after_step(h)) reprepare();
      }
      ++report.substeps;
      report.min_substep = std::min(report.min_substep, h);
      pos += len;
      settled_run = settled ? settled_run + 1 : 0;
      report.update_s += seconds_since(tc);
      check_bounded(stage, s, t1);
    }
    run_.step = s;
    const auto tc = Clock::now();
    if (observe) observe({s, n, m_.time, dt, open_close, s == n});
    if (meter.due()) meter.report(s, m_.time, h, open_close, total_energy(), converted_for_progress());
    report.observe_s += seconds_since(tc);
  }
  report.solves += solver_.stats().solves - solves0;
  report.energy_end = total_energy();
  report.time = m_.time;
  report.assemble_s = sys_.assemble_s;
  report.wall_s += seconds_since(t_stage);
  run_.active = false;
  return report;
}

}  // namespace nmmkit::coupling
