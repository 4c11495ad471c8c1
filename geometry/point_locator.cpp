#include "geometry/point_locator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "geometry/polygon.hpp"

namespace nmmkit::geometry {
namespace {

BBox element_bbox(const CutResult& cut, const ManifoldElement& element) {
  BBox box;
  for (Id a : element.atoms) {
    for (const Vec2& p : cut.atoms[a].ring) box.add(p);
  }
  return box;
}

}  // namespace

// A uniform grid of square cells over the union of element bounding boxes, with about
// one element per cell: cell² = W H / n_elements. Each element is listed in every cell
// its bounding box touches (CSR: cell c holds cell_items_[cell_start_[c] ..
// cell_start_[c+1]), in increasing element order).
PointLocator::PointLocator(const CutResult& cut) : cut_(&cut) {
  const std::size_t n = cut.elements.size();
  std::vector<BBox> boxes(n);
  for (std::size_t e = 0; e < n; ++e) {
    boxes[e] = element_bbox(cut, cut.elements[e]);
    if (boxes[e].width() < 0) continue;  // an element without atoms covers no cell
    box_.add(boxes[e].min);
    box_.add(boxes[e].max);
  }
  if (box_.width() < 0) {  // nothing to find
    cell_start_.assign(2, 0);
    return;
  }
  const double w = box_.width(), h = box_.height();
  // cell² = W H / n, but at least max(W, H) / n so that a long thin (or degenerate)
  // box still gets no more than about 2n cells.
  cell_ =
      std::max(std::sqrt(w * h / static_cast<double>(n)), std::max(w, h) / static_cast<double>(n));
  if (!(cell_ > 0)) cell_ = 1;  // all elements are one point
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));

  const std::size_t n_cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_start_.assign(n_cells + 1, 0);
  auto for_each_cell = [&](const BBox& b, auto&& visit) {
    const int i0 = cell_of(b.min.x(), box_.min.x(), nx_),
              i1 = cell_of(b.max.x(), box_.min.x(), nx_);
    const int j0 = cell_of(b.min.y(), box_.min.y(), ny_),
              j1 = cell_of(b.max.y(), box_.min.y(), ny_);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) visit(static_cast<std::size_t>(j) * nx_ + i);
    }
  };
  for (std::size_t e = 0; e < n; ++e) {
    for_each_cell(boxes[e], [&](std::size_t c) { ++cell_start_[c + 1]; });
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(cell_start_[n_cells]);
  std::vector<Id> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t e = 0; e < n; ++e) {
    for_each_cell(boxes[e], [&](std::size_t c) { cell_items_[fill[c]++] = static_cast<Id>(e); });
  }
}

int PointLocator::cell_of(double v, double lo, int n) const {
  const int c = static_cast<int>(std::floor((v - lo) / cell_));
  return std::clamp(c, 0, n - 1);
}

Id PointLocator::locate(const Vec2& p) const {
  if (cell_items_.empty() || !box_.contains(p)) return -1;
  const std::size_t c = static_cast<std::size_t>(cell_of(p.y(), box_.min.y(), ny_)) * nx_ +
                        cell_of(p.x(), box_.min.x(), nx_);
  for (Id k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Id e = cell_items_[k];
    for (Id a : cut_->elements[e].atoms) {
      if (contains(cut_->atoms[a].ring, p)) return e;
    }
  }
  // A point on the domain boundary (a tip, a support) may fail the parity test: take
  // the element whose boundary passes within a rounding distance of it.
  const double tolerance2 = std::pow(1e-9 * cell_, 2);
  Id best = -1;
  double best_d2 = tolerance2;
  for (Id k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Id e = cell_items_[k];
    for (Id a : cut_->elements[e].atoms) {
      const Polygon& ring = cut_->atoms[a].ring;
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const double d2 = distance2_to_segment(p, ring[i], ring[(i + 1) % ring.size()]);
        if (d2 <= best_d2) {
          best_d2 = d2;
          best = e;
        }
      }
    }
  }
  return best;
}

}  // namespace nmmkit::geometry
