#pragma once
// The global matrices of a model over one sparse pattern (docs/design.md "Performance
// principles": never reallocate per step, keep the symbolic factorisation). The pattern
// couples each element's six dofs, each joint or crack interface piece's twelve
// (slot interface_slot + i) and each particle pair in contact's twelve (slot
// pair_slot + k). Matrices over it are value arrays, so K, M and a Newmark K_eff share
// one symbolic analysis:
//   kel0   the elements' elastic stiffness,
//   kel    kel0 + the interface and contact stiffness for the trial states,
//   kfull  kel + the penalty springs of bc.fix and bc.displacement,
//   mcons  the consistent mass,  cdash  the Lysmer dashpots of bc.viscous.
// Besides: the lumped mass per dof (mlump), the penalty springs and dashpots alone as
// compact matrices of the few boundary dofs (Kpen, Cdash), and the consistent mass per
// cover pair (Mcover; M = W ⊗ I₂, the same weight products in x and y).
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <functional>
#include <vector>

#include "coupling/model.hpp"
#include "nmm/sparse_assembler.hpp"

namespace nmmkit::coupling {

/// Adds the interface and contact terms (trial states) into an assembler over the pattern.
using InterfaceAssembly = std::function<void(nmm::SparseAssembler&)>;

struct SystemMatrices {
  nmm::SparseAssembler K;          // assembly scratch; its pattern is the global one
  Eigen::SparseMatrix<double> A;   // the matrix handed to the solver (same pattern)
  std::vector<int> diagonal;       // value index of (i, i) in the pattern
  Id interface_slot = -1, pair_slot = -1;

  Eigen::VectorXd kel0, kel, kfull0, kfull, mcons, cdash;  // value arrays over the pattern
  Eigen::VectorXd mlump;                                   // lumped mass per dof, kg
  Eigen::SparseMatrix<double> Kpen, Cdash, Mcover;
  // The columns of Kpen and Cdash that hold entries, ascending: the boundary's few dofs,
  // so the products and the explicit boundary system read those, not every column of
  // the model (the passes over every column, several per step, were 3 % of the default
  // tunnel's dynamic stage). Made wherever Kpen or Cdash is.
  std::vector<Id> kpen_columns, cdash_columns;
  bool assembled = false, has_mcons = false, has_mlump = false, has_cdash = false;
  // No global pattern (drop_pattern): the explicit scheme's boundary terms (Kpen, Cdash)
  // and lumped mass only; kel0 and the rest, the consistent mass and products with them
  // need set_pattern.
  bool has_pattern = false;
  double assemble_s = 0;  // time spent assembling, s (all calls)

  /// The pattern for the model's elements, its interface pieces (unless !interfaces) and
  /// the particle pairs among `contacts` (every contact with element_b ≥ 0 takes the next
  /// pair slot, in order). Drops every assembled matrix. The explicit scheme assembles no
  /// interface or contact stiffness: its pattern is the elements' alone, and a fracture
  /// event that adds a crack piece does not grow it.
  void set_pattern(const Model& m, const std::vector<pnmm::ContactPoint>& contacts, bool interfaces = true);

  /// No global pattern: drops it and every assembled matrix (the explicit scheme, whose
  /// bounds come from ElementRows: no symbolic work per fracture event). With
  /// `keep_dashpots_of`, a Cdash assembled without a pattern stays, grown to that model's
  /// dofs: the caller knows no viscous piece's element changed (remade per fracture
  /// event, it was 3 % of the default tunnel's burst).
  void drop_pattern(const Model* keep_dashpots_of = nullptr);

  /// kel0, kel, kfull, Kpen (without a pattern: Kpen alone). add_interfaces adds the
  /// interface and contact terms.
  void assemble_stiffness(const Model& m, const InterfaceAssembly& add_interfaces);
  /// kel0, kel, kfull and kfull0 with element e's stiffness for the model's D instead of
  /// D_before (an adaptive zone's conversion: the pattern is the same); nothing before
  /// the first assembly.
  void update_element_stiffness(const Model& m, Id e, const Eigen::Matrix3d& D_before);
  /// kel and kfull with new interface and contact terms (the elements' part is kept).
  void refresh_interfaces(const InterfaceAssembly& add_interfaces);
  void ensure_consistent_mass(const Model& m);
  void ensure_lumped_mass(const Model& m);
  void ensure_dashpots(const Model& m);

  /// y += s · A(values) x over the pattern (full symmetric storage).
  void multiply_add(const Eigen::VectorXd& values, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) const;
  /// y += s · M x with the lumped or the consistent mass.
  void mass_times_add(bool lumped, const Eigen::VectorXd& x, Eigen::VectorXd& y, double s) const;
  /// ½ vᵀ M v (J) with the lumped or the consistent mass (0 when that mass is not made).
  double kinetic_energy(bool lumped, const Eigen::VectorXd& v) const;
  /// ½ dᵀ K_pen d (J): the energy of the fixity springs.
  double spring_energy(const Eigen::VectorXd& d) const;
};

/// The active viscous boundaries' dashpot entries, each times `scale`, as triplets (the
/// nonzero entries of every piece, in piece order).
void add_dashpot_triplets(const Model& m, double scale, std::vector<Eigen::Triplet<double>>& out);

/// y += s · A x for a compressed column matrix A whose entries lie in the columns
/// `columns` (ascending; SystemMatrices::kpen_columns, cdash_columns): the same sums in
/// the same order as over every column.
void sparse_add(const Eigen::SparseMatrix<double>& A, const std::vector<Id>& columns, const Eigen::VectorXd& x,
                Eigen::VectorXd& y, double s);

/// The columns of a compressed column matrix that hold entries, ascending.
std::vector<Id> nonzero_columns(const Eigen::SparseMatrix<double>& A);

}  // namespace nmmkit::coupling
