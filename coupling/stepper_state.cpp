// Stepper::save_state / load_state (stepper.hpp): what a checkpoint holds of the stepper.
// Written and read in the same order, field by field; io/checkpoint.cpp puts it in the
// file after the model's state (coupling/model_state.hpp).
#include <stdexcept>

#include "coupling/stepper.hpp"

namespace nmmkit::coupling {
namespace {

void put_report(ArchiveWriter& out, const StageReport& r) {
  out.put(r.kind);
  out.put(r.scheme), out.put(r.mass), out.put(r.initial_acceleration);
  for (double x : {r.time, r.residual_ratio, r.assemble_s, r.stress_s, r.dt, r.critical_dt, r.rhs_s, r.solve_s,
                   r.update_s, r.observe_s, r.wall_s, r.energy_start, r.energy_end, r.min_explicit_substep,
                   r.added_mass, r.fracture_damping_beta, r.min_substep})
    out.put(x);
  for (long x : {r.steps, r.explicit_substeps, r.scaled_dofs, r.capped_contacts, r.total_open_close, r.step_cuts,
                 r.substeps, r.coarse_steps, r.subcycled_steps, r.max_fine_dofs, r.max_active_elements,
                 r.subcycle_early_ends, r.subcycle_undamped, r.base_substeps})
    out.put(x);
  for (int x : {r.factorizations, r.solves, r.max_open_close}) out.put(x);
  out.put(r.factor_reused), out.put(r.dt_auto);
  out.put(r.budget);
}

void get_report(ArchiveReader& in, StageReport& r) {
  in.get(r.kind);
  in.get(r.scheme), in.get(r.mass), in.get(r.initial_acceleration);
  for (double* x : {&r.time, &r.residual_ratio, &r.assemble_s, &r.stress_s, &r.dt, &r.critical_dt, &r.rhs_s,
                    &r.solve_s, &r.update_s, &r.observe_s, &r.wall_s, &r.energy_start, &r.energy_end,
                    &r.min_explicit_substep, &r.added_mass, &r.fracture_damping_beta, &r.min_substep})
    in.get(*x);
  for (long* x : {&r.steps, &r.explicit_substeps, &r.scaled_dofs, &r.capped_contacts, &r.total_open_close,
                  &r.step_cuts, &r.substeps, &r.coarse_steps, &r.subcycled_steps, &r.max_fine_dofs,
                  &r.max_active_elements, &r.subcycle_early_ends, &r.subcycle_undamped, &r.base_substeps})
    in.get(*x);
  for (int* x : {&r.factorizations, &r.solves, &r.max_open_close}) in.get(*x);
  in.get(r.factor_reused), in.get(r.dt_auto);
  in.get(r.budget);
}

/// Reads a vector that must have `size` entries (the model's dofs, or the pattern's).
void get_sized(ArchiveReader& in, Eigen::VectorXd& v, Eigen::Index size, const char* what) {
  in.get(v);
  if (v.size() != size)
    throw std::runtime_error(std::string("checkpoint does not fit this model: ") + what + " has " +
                             std::to_string(v.size()) + " entries, the model " + std::to_string(size));
}

}  // namespace

void Stepper::save_state(ArchiveWriter& out) const {
  out.section("stepper");
  out.put(explicit_mode_), out.put(pattern_free_);
  pieces_.save(out);
  contacts_.save(out);
  out.put(reset_offset_), out.put(fint_);
  out.put(fint_valid_), out.put(last_mass_lumped_);
  out.put(contact_time_), out.put(contact_damping_);
  out.put(fracture_events_), out.put(unsettled_steps_);
  // The matrices' values: updated in place by conversions (SystemMatrices::
  // update_element_stiffness) and by open-close refreshes, so an assembly from scratch
  // would differ from them in the last bits.
  // Without interface terms (explicit mode) kel is kel0 and kfull0 is kfull, bit for bit:
  // stored once (a third of the file of the tunnel example). Without a pattern there are
  // none: the bounds' columns (ElementRows) are computed afresh from the elements each
  // time, so a restart computes the same bits.
  const bool values = sys_.assembled && sys_.has_pattern;
  out.put(values);
  if (values) {
    const bool kel_own = sys_.kel != sys_.kel0, kfull0_own = sys_.kfull0 != sys_.kfull;
    out.put(kel_own), out.put(kfull0_own);
    out.put(sys_.kel0), out.put(sys_.kfull);
    if (kel_own) out.put(sys_.kel);
    if (kfull0_own) out.put(sys_.kfull0);
  }
  // The explicit scheme's masses, bounds and budget. The elements' rows are those of the
  // last explicit_masses, which subcycling reads until the next one: kept, not recomputed.
  out.put(mexp_), out.put(piece_rows_), out.put(contact_rows_), out.put(element_rows_);
  out.put(max_capped_contacts_), out.put(omega_el2_);
  out.put(scaling_.mass), out.put(scaling_.added), out.put(scaling_.target_dt), out.put(scaling_.scaled_dofs);
  out.put(explicit_totals_), out.put(budget_);
  // The stage under way.
  out.section("stage run");
  const StageRun& r = run_;
  out.put(r.active), out.put(r.step);
  put_report(out, r.report);
  out.put(r.t0), out.put(r.dt), out.put(r.h), out.put(r.n);
  out.put(r.level), out.put(r.divisions), out.put(r.rescaled_at), out.put(r.beta_f);
  out.put(r.f_ext), out.put(r.pull), out.put(r.pull_energy), out.put(r.wall_prev);
  out.put(r.cut), out.put(r.settled_run);
}

void Stepper::load_state(ArchiveReader& in) {
  in.section("stepper");
  in.get(explicit_mode_);
  set_pattern_free(in.take<bool>());
  pieces_.load(in);
  if (pieces_.size() != m_.interfaces.size())
    throw std::runtime_error("checkpoint does not fit this model: " + std::to_string(pieces_.size()) +
                             " interface states for " + std::to_string(m_.interfaces.size()) + " pieces");
  contacts_.load(in);
  setup_system();  // the pattern of the restored mode and contacts; work vectors sized
  const Eigen::Index n = m_.n_dofs();
  get_sized(in, reset_offset_, n, "the reset displacement");
  get_sized(in, fint_, n, "the internal force");
  in.get(fint_valid_), in.get(last_mass_lumped_);
  in.get(contact_time_), in.get(contact_damping_);
  in.get(fracture_events_), in.get(unsettled_steps_);
  if (in.take<bool>()) {
    ensure_assembled();
    const Eigen::Index nnz = sys_.kel0.size();
    const bool kel_own = in.take<bool>(), kfull0_own = in.take<bool>();
    get_sized(in, sys_.kel0, nnz, "a matrix");
    get_sized(in, sys_.kfull, nnz, "a matrix");
    if (kel_own)
      get_sized(in, sys_.kel, nnz, "a matrix");
    else
      sys_.kel = sys_.kel0;
    if (kfull0_own)
      get_sized(in, sys_.kfull0, nnz, "a matrix");
    else
      sys_.kfull0 = sys_.kfull;
  }
  held_ = Held::None;
  effective_.reset();
  frequency_.reset();
  explicit_.invalidate();
  in.get(mexp_), in.get(piece_rows_), in.get(contact_rows_), in.get(element_rows_);
  element_level_.clear();  // derived from element_rows_ and mexp_ at the next subcycled step
  refresh_spring_dofs();
  in.get(max_capped_contacts_), in.get(omega_el2_);
  in.get(scaling_.mass), in.get(scaling_.added), in.get(scaling_.target_dt), in.get(scaling_.scaled_dofs);
  in.get(explicit_totals_), in.get(budget_);
  in.section("stage run");
  StageRun& r = run_;
  in.get(r.active), in.get(r.step);
  get_report(in, r.report);
  in.get(r.t0), in.get(r.dt), in.get(r.h), in.get(r.n);
  in.get(r.level), in.get(r.divisions), in.get(r.rescaled_at), in.get(r.beta_f);
  in.get(r.f_ext), in.get(r.pull), in.get(r.pull_energy), in.get(r.wall_prev);
  in.get(r.cut), in.get(r.settled_run);
  r.resume = r.active;
}

}  // namespace nmmkit::coupling
