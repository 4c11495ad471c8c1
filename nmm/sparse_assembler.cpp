#include "nmm/sparse_assembler.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace nmmkit::nmm {

SparseAssembler::SparseAssembler(Id n_dofs, const DofSets& sets) {
  const Id n_sets = sets.count();
  for (Id s = 0; s < n_sets; ++s)
    for (Id k = 0; k < sets.size(s); ++k)
      if (sets.dofs(s)[k] >= n_dofs)
        throw std::invalid_argument("SparseAssembler: set " + std::to_string(s) +
                                    " has dof " + std::to_string(sets.dofs(s)[k]) +
                                    " of only " + std::to_string(n_dofs));

  // Sets that touch each dof, in CSR form (dof → sets), counted then filled.
  std::vector<std::size_t> first_set(n_dofs + 1, 0);
  for (Id s = 0; s < n_sets; ++s)
    for (Id k = 0; k < sets.size(s); ++k)
      if (sets.dofs(s)[k] >= 0) ++first_set[sets.dofs(s)[k] + 1];
  for (Id i = 0; i < n_dofs; ++i) first_set[i + 1] += first_set[i];
  std::vector<Id> set_of(first_set[n_dofs]);
  {
    std::vector<std::size_t> fill(first_set.begin(), first_set.end() - 1);
    for (Id s = 0; s < n_sets; ++s)
      for (Id k = 0; k < sets.size(s); ++k)
        if (sets.dofs(s)[k] >= 0) set_of[fill[sets.dofs(s)[k]]++] = s;
  }

  // Column j holds every dof of every set that contains j, plus the diagonal.
  std::vector<Index> outer(n_dofs + 1, 0), inner;
  std::vector<Id> stamp(n_dofs, -1);  // stamp[r] == j: row r is already in column j
  for (Id j = 0; j < n_dofs; ++j) {
    const std::size_t begin = inner.size();
    inner.push_back(j);
    stamp[j] = j;
    for (std::size_t q = first_set[j]; q < first_set[j + 1]; ++q) {
      const Id s = set_of[q];
      for (Id k = 0; k < sets.size(s); ++k) {
        const Id r = sets.dofs(s)[k];
        if (r >= 0 && stamp[r] != j) {
          stamp[r] = j;
          inner.push_back(r);
        }
      }
    }
    std::sort(inner.begin() + static_cast<std::ptrdiff_t>(begin), inner.end());
    outer[j + 1] = static_cast<Index>(inner.size());
  }

  A_.resize(n_dofs, n_dofs);
  A_.resizeNonZeros(static_cast<Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A_.innerIndexPtr());
  zero();

  slot_size_.resize(n_sets);
  first_position_.resize(n_sets);
  std::size_t total = 0;
  for (Id s = 0; s < n_sets; ++s) {
    slot_size_[s] = sets.size(s);
    first_position_[s] = total;
    total += static_cast<std::size_t>(sets.size(s)) * sets.size(s);
  }
  // Position of local entry (i, j) of every set: column by column, the rows of column j
  // are spread into a dense row -> value index array (`where`), and each set holding dof
  // j reads its rows from it: O(nonzeros + Σ set sizes²), no search. (A binary search per
  // entry took a quarter of a fracturing tunnel run, which rebuilds the pattern at every
  // fracture event.)
  positions_.assign(total, -1);
  std::vector<Index> where(n_dofs, -1);
  for (Id j = 0; j < n_dofs; ++j) {
    for (Index p = outer[j]; p < outer[j + 1]; ++p) where[inner[p]] = p;
    for (std::size_t q = first_set[j]; q < first_set[j + 1]; ++q) {
      const Id s = set_of[q];
      const Id n = sets.size(s);
      const Id* d = sets.dofs(s);
      Index* p = positions_.data() + first_position_[s];
      for (Id jl = 0; jl < n; ++jl) {
        if (d[jl] != j) continue;
        for (Id i = 0; i < n; ++i) p[i + jl * n] = d[i] < 0 ? -1 : where[d[i]];
      }
    }
  }
  // The diagonal, by binary search in its column (once per dof).
  auto position = [&](Id r, Id c) -> Index {
    const Index* first = inner.data() + outer[c];
    const Index* last = inner.data() + outer[c + 1];
    return static_cast<Index>(std::lower_bound(first, last, r) - inner.data());
  };
  diagonal_.resize(n_dofs);
  for (Id i = 0; i < n_dofs; ++i) diagonal_[i] = position(i, i);
}

void SparseAssembler::add_diagonal(const Eigen::VectorXd& diag, double scale) {
  assert(diag.size() == static_cast<Eigen::Index>(diagonal_.size()));
  double* v = A_.valuePtr();
  for (std::size_t i = 0; i < diagonal_.size(); ++i)
    v[diagonal_[i]] += scale * diag[static_cast<Eigen::Index>(i)];
}

void SparseAssembler::zero() { std::fill_n(A_.valuePtr(), A_.nonZeros(), 0.0); }

}  // namespace nmmkit::nmm
