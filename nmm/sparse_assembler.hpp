#pragma once
// Assembly of a symmetric global matrix (stiffness, mass, damping) straight into the
// values of a fixed sparse pattern (docs/design.md "Performance principles": never reallocate
// per step). The pattern is built once from dof sets (one per element, plus any extra
// sets for terms that couple elements, such as joints); each set couples all its dofs.
// For every set ("slot") the assembler keeps where each local entry (i, j) lives in the
// value array, so add() is a gather-free scatter: no triplets, no search, no allocation.
//
// Storage: FULL symmetric, compressed column (CSC), rows sorted within each column;
// every diagonal entry is present (so diagonal terms can always be added). Products
// A * x work directly; LinearSolver reads only the lower triangle.
//
// add() is not thread-safe for slots that share entries; a parallel assembly must colour
// the slots or reduce per thread.
#include <Eigen/Sparse>
#include <cassert>
#include <cstddef>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::nmm {

/// Small lists of global dofs in flat storage; set s is dofs(s)[0 .. size(s)).
/// A negative dof is a placeholder: its rows and columns are left out of the pattern
/// and anything added to them is dropped.
class DofSets {
 public:
  template <class Range>
  Id add(const Range& dofs) {
    for (auto d : dofs) dofs_.push_back(static_cast<Id>(d));
    offsets_.push_back(dofs_.size());
    return count() - 1;
  }
  Id count() const { return static_cast<Id>(offsets_.size() - 1); }
  Id size(Id s) const { return static_cast<Id>(offsets_[s + 1] - offsets_[s]); }
  const Id* dofs(Id s) const { return dofs_.data() + offsets_[s]; }
  void reserve(std::size_t sets, std::size_t dofs) {
    offsets_.reserve(sets + 1);
    dofs_.reserve(dofs);
  }

 private:
  std::vector<std::size_t> offsets_{0};
  std::vector<Id> dofs_;
};

class SparseAssembler {
 public:
  using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices
  using Index = SparseMatrix::StorageIndex;

  SparseAssembler() = default;
  /// n_dofs × n_dofs pattern of the sets; slot s is set s. Throws std::invalid_argument
  /// for a dof ≥ n_dofs. Deterministic: the pattern depends only on the sets.
  SparseAssembler(Id n_dofs, const DofSets& sets);

  Id n_slots() const { return static_cast<Id>(slot_size_.size()); }
  Id slot_size(Id slot) const { return slot_size_[slot]; }

  /// A += m on the slot's dofs; m is slot_size × slot_size in the set's local order
  /// (e.g. a Matrix6d for an element's CoverSpace::dofs).
  template <class Derived>
  void add(Id slot, const Eigen::MatrixBase<Derived>& m, double scale = 1.0) {
    const Index n = slot_size_[slot];
    assert(m.rows() == n && m.cols() == n);
    const Index* p = positions_.data() + first_position_[slot];
    double* v = A_.valuePtr();
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < n; ++i, ++p)
        if (*p >= 0) v[*p] += scale * m(i, j);
  }

  /// A += m on a subset of the slot's dofs: m(a, b) goes to the slot's local entry
  /// (local[a], local[b]); `local` is any indexable list of local dof indices.
  template <class Locals, class Derived>
  void add(Id slot, const Locals& local, const Eigen::MatrixBase<Derived>& m,
           double scale = 1.0) {
    const Index n = slot_size_[slot];
    const Index* p = positions_.data() + first_position_[slot];
    double* v = A_.valuePtr();
    for (Index b = 0; b < m.cols(); ++b)
      for (Index a = 0; a < m.rows(); ++a) {
        assert(local[a] >= 0 && local[a] < n && local[b] >= 0 && local[b] < n);
        const Index q = p[static_cast<Index>(local[a]) + static_cast<Index>(local[b]) * n];
        if (q >= 0) v[q] += scale * m(a, b);
      }
  }

  /// values += scale · m on the slot's entries of a value array of this pattern (one of
  /// A's value arrays kept elsewhere, e.g. an assembled stiffness to update in place).
  template <class Derived>
  void add_to(double* values, Id slot, const Eigen::MatrixBase<Derived>& m, double scale = 1.0) const {
    const Index n = slot_size_[slot];
    assert(m.rows() == n && m.cols() == n);
    const Index* p = positions_.data() + first_position_[slot];
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < n; ++i, ++p)
        if (*p >= 0) values[*p] += scale * m(i, j);
  }

  /// A_ii += scale · diag_i for every dof i (e.g. a lumped mass); diag has n_dofs entries.
  void add_diagonal(const Eigen::VectorXd& diag, double scale = 1.0);

  /// Sets every value to zero; the pattern stays.
  void zero();

  const SparseMatrix& matrix() const { return A_; }

 private:
  SparseMatrix A_;
  std::vector<Index> slot_size_;
  std::vector<std::size_t> first_position_;  // slot s: positions_[first .. first + n²)
  std::vector<Index> positions_;  // value index of local (i, j) at i + j n; -1: dropped
  std::vector<Index> diagonal_;   // value index of (i, i)
};

}  // namespace nmmkit::nmm
