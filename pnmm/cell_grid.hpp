#pragma once
// Uniform cell grid for neighbour search (docs/design.md "PNMM": particle-particle contact by
// cell grid). Discs (centre, radius) are binned by centre into square cells of side
// `cell` ≥ 2 · max radius + margin, so every pair closer than r_a + r_b + margin lies in
// the same or adjacent cells: one pass over the 3×3 neighbourhood of each disc finds all
// of them. Cost O(n) for n discs of bounded density; memory O(n + cells), the grid
// covers the discs' bounding box only.
#include <array>
#include <functional>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::pnmm {

class CellGrid {
 public:
  /// Bins the discs. The grid keeps references to `centres` and `radii`: they must
  /// outlive it and stay unchanged. Throws std::invalid_argument for a negative or
  /// non-finite radius or margin, a non-finite centre, or sizes that disagree. An empty
  /// set gives an empty grid. The cell side is at least 2 · max radius + margin; it is
  /// doubled until the grid has at most 4n + 16 cells (sparse, tiny discs).
  CellGrid(const std::vector<Vec2>& centres, const std::vector<double>& radii, double margin);

  /// Calls visit(i, j) once for every pair i < j with |c_i − c_j| < r_i + r_j + margin
  /// for which accept(i, j) is true (e.g. different blocks; an empty accept takes every
  /// pair). Deterministic order: by i, then j, both ascending.
  void for_each_pair(const std::function<bool(Id, Id)>& accept,
                     const std::function<void(Id, Id)>& visit) const;

  double cell_size() const { return cell_; }
  Id n_cells() const { return static_cast<Id>(nx_) * ny_; }

 private:
  const std::vector<Vec2>& c_;
  const std::vector<double>& r_;
  double margin_ = 0, cell_ = 1;
  Vec2 origin_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<Id> cell_start_, items_;  // CSR: discs of cell k
};

}  // namespace nmmkit::pnmm
