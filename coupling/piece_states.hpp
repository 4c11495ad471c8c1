#pragma once
// The open / stick / slide states of the joint and crack interface pieces of a model
// (Model::interfaces, nmm/interface.hpp) during a run: committed (the last accepted step)
// and trial (the step in progress). Fracture appends crack pieces; the states of the
// pieces that existed are kept.
#include <Eigen/Core>
#include <vector>

#include "common/archive.hpp"

#include "coupling/model.hpp"
#include "nmm/interface.hpp"
#include "nmm/sparse_assembler.hpp"

namespace nmmkit::coupling {

class PieceStates {
 public:
  /// One state per piece of the model (new pieces start closed and intact).
  void resize(size_t n);
  size_t size() const { return committed_.size(); }
  const std::vector<nmm::InterfaceState>& committed() const { return committed_; }
  const std::vector<nmm::InterfaceState>& trial() const { return trial_; }
  std::vector<nmm::InterfaceState>& committed() { return committed_; }
  std::vector<nmm::InterfaceState>& trial() { return trial_; }
  void commit() { committed_ = trial_; }
  void reset_trial() { trial_ = committed_; }

  /// Adds the stiffness of piece i for its trial state to slot interface_slot + i.
  void add_stiffness(const Model& m, const Eigen::VectorXd& d_total, Id interface_slot, nmm::SparseAssembler& K) const;
  /// R −= f (the pieces' internal force for the trial states at d_total).
  void add_forces(const Model& m, const Eigen::VectorXd& d_total, Eigen::VectorXd& R) const;
  /// Trial state of piece i from its committed one at d_total (nmm::update_state): the
  /// number of points whose mode changed; changed sliding τ counted in *tractions.
  int update(const Model& m, size_t i, const Eigen::VectorXd& d_total, int* tractions);
  /// ω = sqrt(k · length · t / m) of piece i (rad/s), k = max(kn, ks), m the lighter
  /// element's mass (its particles' for a PNMM element); +inf in a model without PNMM.
  double omega(const Model& m, size_t i) const;

  /// Explicit scheme: R −= f of every piece at total displacement d and velocity v, the
  /// committed states updated at once (nmm::explicit_interface_force) with a normal
  /// dashpot of `damping` × the critical one of each piece (kn · t · L on the lighter
  /// element). Energies into totals.
  void explicit_forces(const Model& m, const Eigen::VectorXd& d, const Eigen::VectorXd& v, double damping,
                       Eigen::VectorXd& R, nmm::ExplicitTotals& totals);
  /// The Gershgorin row bound of every piece with both springs closed (N/m per dof).
  void add_rows(const Model& m, Eigen::VectorXd& rows) const;
  /// Explicit: scales down the penalties of crack pieces inside the PNMM zone (both
  /// elements PNMM; joints keep theirs) where their rows would give a dof row_i / m_i >
  /// omega2_cap (as ContactSet::explicit_forces); 0 removes the caps. Returns the pieces
  /// capped. Used by explicit_forces and add_rows until the next call.
  long cap_pnmm_cracks(const Model& m, const Eigen::VectorXd& mass, double omega2_cap);

  /// Checkpoints: the states and the caps.
  void save(ArchiveWriter& out) const;
  void load(ArchiveReader& in);

 private:
  std::vector<nmm::InterfaceState> committed_, trial_;
  std::vector<double> scale_;  // per piece: its penalties' factor (1: the law's), empty: none
  nmm::InterfaceLaw law_of(const Model& m, size_t i) const;
};

}  // namespace nmmkit::coupling
