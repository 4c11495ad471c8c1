#pragma once
// The mathematical cover: a graded triangle mesh of the outer polygon. It follows the
// outer boundary (so no sliver is cut off there) but ignores holes and joints, which
// cut it later (geometry/cut.hpp).
#include <array>
#include <functional>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::geometry {

struct TriangleMesh {
  std::vector<Vec2> nodes;
  std::vector<std::array<Id, 3>> triangles;  // counter-clockwise node ids
  /// For each triangle and local edge k (nodes k -> k+1): the outer-polygon edge it lies
  /// on, or -1 for an interior edge.
  std::vector<std::array<Id, 3>> outer_edge;
};

/// Size field h(x) in metres: the target edge length near x.
using SizeField = std::function<double(const Vec2&)>;

/// Delaunay mesh of the counter-clockwise polygon `outer` with triangles whose longest
/// edge is at most about h(centroid) and no angle below about 20 degrees. Triangles come
/// in Z order of their centroids and nodes in order of first use, so that what is near in
/// space is near in memory (elements, covers and particles follow this order).
TriangleMesh mesh_polygon(const Polygon& outer, const SizeField& h);

}  // namespace nmmkit::geometry
