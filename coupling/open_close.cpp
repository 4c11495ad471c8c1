// The open-close state machine of joints, cracks and particle contacts (nmm/interface.hpp,
// 5.): trial states from the committed ones at the trial displacement, their stiffness and
// force, and the tests that end an iteration.
#include <algorithm>

#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

void Stepper::add_interface_stiffness(nmm::SparseAssembler& K) const {
  if (!has_interfaces() || explicit_mode_) return;
  const Eigen::VectorXd& d = total();
  pieces_.add_stiffness(m_, d, sys_.interface_slot, K);
  contacts_.add_stiffness(m_, d, contact_time_, sys_.pair_slot, K);
}

void Stepper::add_interface_forces(Eigen::VectorXd& R) const {
  if (!has_interfaces()) return;
  const Eigen::VectorXd& d = total();
  pieces_.add_forces(m_, d, R);
  contacts_.add_forces(m_, d, contact_time_, R);
}

void Stepper::refresh_interface_stiffness() {
  sys_.refresh_interfaces([this](nmm::SparseAssembler& K) { add_interface_stiffness(K); });
  held_ = Held::None;
  frequency_.reset();
}

Stepper::StateChanges Stepper::update_interface_states(const Eigen::VectorXd& dd) {
  dtrial_ = m_.displacement + reset_offset_ + dd;
  StateChanges c;
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const int tractions = c.tractions;
    const int modes = pieces_.update(m_, i, dtrial_, &c.tractions);
    c.modes += modes;
    if (modes > 0 || c.tractions > tractions) c.omega = std::max(c.omega, pieces_.omega(m_, i));
  }
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const int tractions = c.tractions;
    const int modes = contacts_.update(m_, i, dtrial_, contact_time_, &c.tractions);
    c.modes += modes;
    if (modes > 0 || c.tractions > tractions) c.omega = std::max(c.omega, contacts_.omega(m_, i));
  }
  return c;
}

void Stepper::commit_interface_states() {
  pieces_.commit();
  contacts_.commit();
}

void Stepper::reset_interface_states() {
  pieces_.reset_trial();
  contacts_.reset_trial();
}

bool Stepper::same_solution(const Eigen::VectorXd& dd) const {
  return (dd - prev_dd_).norm() <= 1e-8 * std::max(dd.norm(), dtrial_.norm());
}

int Stepper::interface_iteration_limit(bool static_stage) const {
  const int n = std::max(1, m_.scene->contact.max_open_close);
  return static_stage ? std::max(n, 32) : n;
}

}  // namespace nmmkit::coupling
