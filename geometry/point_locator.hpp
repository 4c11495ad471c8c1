#pragma once
// Finds the manifold element holding a point with a uniform grid over element bounding
// boxes (no linear scan).
#include <vector>

#include "geometry/cut.hpp"

namespace nmmkit::geometry {

class PointLocator {
 public:
  explicit PointLocator(const CutResult& cut);
  /// The element whose atoms contain p, or -1 when p is outside the domain.
  Id locate(const Vec2& p) const;

 private:
  const CutResult* cut_;
  BBox box_;
  int nx_ = 1, ny_ = 1;
  double cell_ = 1;
  std::vector<Id> cell_start_;  // CSR: cell -> element ids
  std::vector<Id> cell_items_;
  int cell_of(double v, double lo, int n) const;
};

}  // namespace nmmkit::geometry
