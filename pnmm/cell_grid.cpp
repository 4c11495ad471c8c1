// Uniform cell grid for disc neighbour search (pnmm/cell_grid.hpp).
#include "pnmm/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace nmmkit::pnmm {

namespace {

/// Slack on the cell side so that two centres closer than the cell side never land two
/// cells apart by rounding in (x - origin) / cell (the bound is strict in exact
/// arithmetic; the slack only makes the cells a hair larger).
constexpr double kCellSlack = 1e-9;

}  // namespace

CellGrid::CellGrid(const std::vector<Vec2>& centres, const std::vector<double>& radii, double margin)
    : c_(centres), r_(radii), margin_(margin) {
  if (centres.size() != radii.size())
    throw std::invalid_argument("CellGrid: " + std::to_string(centres.size()) + " centres but " +
                                std::to_string(radii.size()) + " radii");
  if (!(margin >= 0) || !std::isfinite(margin))
    throw std::invalid_argument("CellGrid: margin must be finite and >= 0, got " + std::to_string(margin));
  const std::size_t n = centres.size();
  if (n == 0) {
    cell_start_.assign(1, 0);
    return;
  }
  double r_max = 0;
  BBox box;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(radii[i] >= 0) || !std::isfinite(radii[i]))
      throw std::invalid_argument("CellGrid: radius " + std::to_string(i) + " must be finite and >= 0, got " +
                                  std::to_string(radii[i]));
    if (!centres[i].allFinite())
      throw std::invalid_argument("CellGrid: centre " + std::to_string(i) + " is not finite");
    r_max = std::max(r_max, radii[i]);
    box.add(centres[i]);
  }
  origin_ = box.min;
  // Any pair within reach has |Δx|, |Δy| < 2 r_max + margin ≤ cell: same or adjacent
  // cells. A zero reach finds no pair (the test is strict), any cell side is right then.
  const double reach = 2 * r_max + margin;
  cell_ = reach > 0 ? reach * (1 + kCellSlack) : 1.0;
  // Bound the grid to O(n) cells: tiny discs spread far apart would otherwise give a
  // huge, almost empty grid. Larger cells stay correct (they only hold more discs).
  const double max_cells = 4.0 * static_cast<double>(n) + 16;
  auto count = [&](double h) { return (std::floor(box.width() / h) + 1) * (std::floor(box.height() / h) + 1); };
  while (count(cell_) > max_cells) cell_ *= 2;
  nx_ = static_cast<int>(std::floor(box.width() / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(box.height() / cell_)) + 1;

  // Counting sort of the discs by cell (stable: ascending ids inside a cell).
  std::vector<Id> cell_of(n);
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = std::min(nx_ - 1, static_cast<int>((centres[i].x() - origin_.x()) / cell_));
    const int iy = std::min(ny_ - 1, static_cast<int>((centres[i].y() - origin_.y()) / cell_));
    cell_of[i] = static_cast<Id>(iy) * nx_ + ix;
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  items_.resize(n);
  std::vector<Id> next(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items_[next[cell_of[i]]++] = static_cast<Id>(i);
}

void CellGrid::for_each_pair(const std::function<bool(Id, Id)>& accept,
                             const std::function<void(Id, Id)>& visit) const {
  const Id n = static_cast<Id>(c_.size());
  std::vector<Id> candidates;  // j > i from the 3 × 3 neighbourhood of i, reused
  for (Id i = 0; i < n; ++i) {
    const int ix = std::min(nx_ - 1, static_cast<int>((c_[i].x() - origin_.x()) / cell_));
    const int iy = std::min(ny_ - 1, static_cast<int>((c_[i].y() - origin_.y()) / cell_));
    candidates.clear();
    for (int y = std::max(0, iy - 1); y <= std::min(ny_ - 1, iy + 1); ++y)
      for (int x = std::max(0, ix - 1); x <= std::min(nx_ - 1, ix + 1); ++x) {
        const Id k = static_cast<Id>(y) * nx_ + x;
        for (Id m = cell_start_[k]; m < cell_start_[k + 1]; ++m) {
          const Id j = items_[m];
          if (j <= i) continue;
          // |c_i − c_j| < reach, decided on the squares outside a band of 1e-12 around
          // reach² (no square root for most of the neighbourhood) and by the norm inside
          // it: the norm's own decision either way (its square root is correctly
          // rounded).
          const double reach = r_[i] + r_[j] + margin_, d2 = (c_[i] - c_[j]).squaredNorm(), r2 = reach * reach;
          if (d2 > r2 * (1 + 1e-12)) continue;
          if (d2 < r2 * (1 - 1e-12) || std::sqrt(d2) < reach) candidates.push_back(j);
        }
      }
    // Visit in ascending j: the order is by i, then j, whatever the cell layout. (Only
    // the discs in reach are sorted: sorting all of the neighbourhood's was a third of
    // the search.)
    std::sort(candidates.begin(), candidates.end());
    for (Id j : candidates) {
      if (accept && !accept(i, j)) continue;
      visit(i, j);
    }
  }
}

}  // namespace nmmkit::pnmm
