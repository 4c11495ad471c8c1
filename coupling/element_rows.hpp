#pragma once
// The elements' stiffness K (kel0) by columns, for the explicit scheme's bounds only (and
// the lumped mass, dof by dof alike): the
// Gershgorin row sums Σ_j |K_ij| that mass scaling reads and the scaled bound of
// critical_step.hpp. The explicit scheme needs no global matrix for anything else, and a
// fracture event changes the stiffness of a few elements only, so instead of a new global
// pattern and a full assembly per event (a third of a fracturing tunnel run), each update
// recomputes the columns of the elements whose dofs, weight gradients, area or D changed
// (ElementForces::setup finds them as it packs the elements: track_changes).
//
// Every column is computed from scratch, K_ij summed over the elements in element order
// and |K_ij| over the rows in ascending order, exactly as the assembled matrix of
// SystemMatrices would give them: the same bits as gershgorin_bound and row_sums, however
// many updates made the columns.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "coupling/critical_step.hpp"
#include "coupling/element_forces.hpp"
#include "coupling/model.hpp"

namespace nmmkit::coupling {

class ElementRows {
 public:
  /// Brings the columns up to date with the model's elements (ef packed for them, and
  /// tracking its changes since the columns were made): the first update computes every
  /// column, later ones those of the elements ef reports changed or new.
  void update(const Model& m, ElementForces& ef);
  /// Drops every column (the next update computes them all).
  void clear();

  /// Σ_j |K_ij| per dof (N/m): row_sums of the assembled kel0.
  const Eigen::VectorXd& row_sums() const { return sums_; }
  /// The lumped mass per dof (kg): SystemMatrices::ensure_lumped_mass's, each dof summed
  /// over its elements in element order.
  const Eigen::VectorXd& lumped_mass() const { return mass_; }
  /// Gershgorin's bound for the masses m (kg per dof), as gershgorin_bound of the
  /// assembled kel0. `cache` keeps the mass powers and each column's scaled sums: only
  /// the columns that changed, or whose rows' masses did, are summed again.
  FrequencyBound gershgorin(const Eigen::VectorXd& m, MassPowers& cache) const;

 private:
  /// Column j from the elements on dof j (ef's slots, in element order).
  void compute_column(const Model& m, const ElementForces& ef, Id j);

  std::vector<std::vector<int>> rows_;       // column j: its rows, ascending
  std::vector<std::vector<double>> values_;  // ... and K_ij
  Eigen::VectorXd sums_, mass_;
  std::vector<std::uint64_t> version_;  // column j's: a new number each time it is computed
  std::uint64_t counter_ = 0;
  // Scratch of compute_column, all zero / -1 between calls.
  std::vector<double> acc_;
  std::vector<char> mark_;
  std::vector<int> touched_;
};

}  // namespace nmmkit::coupling
