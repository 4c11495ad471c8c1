// Static stages: one solve of K Δd = R, with the open-close iteration of joints and
// contacts, and for PNMM models the quasi-static fracture cascade.
#include <stdexcept>

#include "common/clock.hpp"
#include "common/format.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

StageReport Stepper::static_stage() {
  StageReport report;
  report.kind = Stage::Kind::Static;
  enter_explicit_mode(false);
  if (m_.excavation_hold && m_.excavation_hold->factor(m_.time) > 0) {
    // A static stage has no time to relax over: the excavation's tractions go at once.
    if (log_)
      log_(LogLevel::Info, "static stage: the excavation of line " + std::to_string(m_.excavation_hold->line) +
                               " releases what its relax time still held (" +
                               fmt_g(100 * m_.excavation_hold->factor(m_.time)) + " %) at once");
    m_.excavation_hold.reset();
  }
  contact_time_ = m_.time;
  if (has_pnmm() && find_contacts(m_.time)) setup_system();
  double scale = 0;
  // A static stage with fracture is a quasi-static cascade: solve, break the links the
  // new state overloads, split, and solve again with the new topology until no link
  // fails (bounded; each pass is a full solve).
  constexpr int kMaxFracturePasses = 200;
  for (int pass = 0;; ++pass) {
    try {
      prepare();
    } catch (const std::runtime_error& e) {
      // Fracture in an earlier pass freed blocks nothing holds: a static state of loose
      // fragments does not exist, so say that rather than "add bc.fix".
      if (pass == 0) throw;
      throw std::runtime_error(
          "static stage: the fracture of this stage (" + std::to_string(m_.pnmm.n_broken(pnmm::LinkState::Tension) +
                                                                        m_.pnmm.n_broken(pnmm::LinkState::Shear)) +
          " links broken) left blocks that nothing holds, and a static stage has no state for loose fragments (" +
          e.what() + "); run the stage dynamically (model.solve{ time = ... }) or give the material more strength");
    }
    update_internal_force();  // the stress may have been set from outside since
    Eigen::VectorXd R = out_of_balance(m_.time);
    if (pass == 0) scale = std::max(R.norm(), 1e-300);
    solver_.solve_in_place(R);  // R now holds the increment Δd
    if (has_interfaces()) {
      // Open-close: re-solve with the new trial modes until none changes.
      const int limit = interface_iteration_limit(true);
      int iterations = 1;
      for (;; ++iterations) {
        const StateChanges changed = update_interface_states(R);
        if (changed.none()) break;
        if (iterations > 1 && same_solution(R)) {  // flips on rounding only: settled
          if (changed.modes > 0) refresh_interface_stiffness();  // K for the latest states (next prepare)
          break;
        }
        if (iterations >= limit)
          throw std::runtime_error("static stage at t = " + fmt_g(m_.time) + " s: the joint states did not settle in " +
                                   std::to_string(limit) + " open-close iterations (" + std::to_string(changed.modes) +
                                   " interface points still changing between open, stick and slide, " +
                                   std::to_string(changed.tractions) +
                                   " sliding with a changing friction); the load may exceed what the joints can "
                                   "carry, or apply it in smaller stages");
        prev_dd_ = R;
        if (changed.modes > 0) refresh_interface_stiffness();  // only τ changed: same K
        prepare();
        R = out_of_balance(m_.time);
        solver_.solve_in_place(R);
      }
      commit_interface_states();
      report.max_open_close = std::max(report.max_open_close, iterations);
      report.total_open_close += iterations;
    }
    const auto t0 = Clock::now();
    apply_increment(R);
    report.stress_s += seconds_since(t0);
    if (!has_pnmm()) break;
    contacts_.record_wall_forces(m_, total(), contact_time_);
    if (!fracture_after_step(0)) break;
    if (pass + 1 >= kMaxFracturePasses) {
      if (log_)
        log_(LogLevel::Warn, "static stage: fracture still spreading after " + std::to_string(kMaxFracturePasses) +
                                 " passes; the stage ends with the last state (apply the load in smaller stages)");
      break;
    }
    if (find_contacts(m_.time)) setup_system();
  }
  m_.velocity.setZero();  // equilibrium: at rest
  m_.acceleration.setZero();
  report.residual_ratio = out_of_balance(m_.time).norm() / scale;
  report.time = m_.time;
  report.assemble_s = sys_.assemble_s;
  return report;
}

}  // namespace nmmkit::coupling
