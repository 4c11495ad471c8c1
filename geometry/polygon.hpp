#pragma once
// Exact integrals over polygons (Green's theorem), point-in-polygon, simple predicates.
#include "geometry/types.hpp"

namespace nmmkit::geometry {

/// Monomial integrals over a polygon's area: ∫1, ∫x, ∫y, ∫x², ∫xy, ∫y² (m², m³, m⁴).
/// Exact up to rounding for any (weakly simple) ring; negative for a clockwise ring.
struct Moments {
  double area = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
  Moments& operator+=(const Moments& o);
  Vec2 centroid() const { return {x / area, y / area}; }
};

Moments moments(const Polygon& ring);
double signed_area(const Polygon& ring);
/// Crossing-parity test; points exactly on an edge may go either way.
bool contains(const Polygon& ring, const Vec2& p);
BBox bbox(const Polygon& ring);
/// Squared distance from p to the segment [a, b].
double distance2_to_segment(const Vec2& p, const Vec2& a, const Vec2& b);

}  // namespace nmmkit::geometry
