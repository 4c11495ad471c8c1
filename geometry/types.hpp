#pragma once
// Plain geometric types shared by every layer. No third-party type (CGAL) appears here.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace nmmkit {

using Vec2 = Eigen::Vector2d;
/// A closed ring of vertices, counter-clockwise, without the repeated closing vertex.
/// May be weakly simple (a ring with a hole is joined to it by a doubled "bridge" edge),
/// which changes neither its moments nor point-in-polygon parity.
using Polygon = std::vector<Vec2>;
using Id = std::int32_t;

struct BBox {
  Vec2 min{1e300, 1e300};
  Vec2 max{-1e300, -1e300};
  void add(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool contains(const Vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
};

}  // namespace nmmkit
