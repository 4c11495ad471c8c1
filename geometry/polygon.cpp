#include "geometry/polygon.hpp"

#include <algorithm>
#include <cstddef>

namespace nmmkit::geometry {

Moments& Moments::operator+=(const Moments& o) {
  area += o.area;
  x += o.x;
  y += o.y;
  xx += o.xx;
  xy += o.xy;
  yy += o.yy;
  return *this;
}

// Green's theorem turns each area integral into a sum over the ring's edges. For the edge
// (x0, y0) -> (x1, y1) with cross product c = x0 y1 - x1 y0:
//   ∫1  = 1/2  Σ c
//   ∫x  = 1/6  Σ (x0 + x1) c
//   ∫y  = 1/6  Σ (y0 + y1) c
//   ∫x² = 1/12 Σ (x0² + x0 x1 + x1²) c
//   ∫y² = 1/12 Σ (y0² + y0 y1 + y1²) c
//   ∫xy = 1/24 Σ (2 x0 y0 + x0 y1 + x1 y0 + 2 x1 y1) c
// Each edge term is the exact integral over the triangle (origin, p0, p1), so the sums
// are exact for any ring; a doubled bridge edge cancels itself. To avoid cancellation
// for rings far from the origin, the sums are taken about the first vertex o and then
// moved back: ∫x = ∫x' + oₓ A, ∫x² = ∫x'² + 2 oₓ ∫x' + oₓ² A,
// ∫xy = ∫x'y' + oₓ ∫y' + o_y ∫x' + oₓ o_y A (x = x' + oₓ, y = y' + o_y).
Moments moments(const Polygon& ring) {
  Moments m;
  const std::size_t n = ring.size();
  if (n < 3) return m;
  const Vec2 o = ring[0];
  double a = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p0 = ring[i] - o;
    const Vec2 p1 = ring[(i + 1) % n] - o;
    const double x0 = p0.x(), y0 = p0.y(), x1 = p1.x(), y1 = p1.y();
    const double c = x0 * y1 - x1 * y0;
    a += c;
    sx += (x0 + x1) * c;
    sy += (y0 + y1) * c;
    sxx += (x0 * x0 + x0 * x1 + x1 * x1) * c;
    syy += (y0 * y0 + y0 * y1 + y1 * y1) * c;
    sxy += (2 * x0 * y0 + x0 * y1 + x1 * y0 + 2 * x1 * y1) * c;
  }
  const double area = a / 2, mx = sx / 6, my = sy / 6;  // moments about o
  const double mxx = sxx / 12, myy = syy / 12, mxy = sxy / 24;
  const double ox = o.x(), oy = o.y();
  m.area = area;
  m.x = mx + ox * area;
  m.y = my + oy * area;
  m.xx = mxx + 2 * ox * mx + ox * ox * area;
  m.yy = myy + 2 * oy * my + oy * oy * area;
  m.xy = mxy + ox * my + oy * mx + ox * oy * area;
  return m;
}

// Shoelace formula about the first vertex: A = 1/2 Σ (p_i - o) × (p_{i+1} - o).
double signed_area(const Polygon& ring) {
  const std::size_t n = ring.size();
  if (n < 3) return 0;
  double twice_area = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = ring[i] - ring[0], b = ring[i + 1] - ring[0];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  return twice_area / 2;
}

// Crossing parity with a rightward ray from p. An edge counts when it straddles the line
// y = p.y (half-open: one endpoint strictly above) and meets it right of p. The crossing
// abscissa is always computed from the lower endpoint, so an edge shared by two rings
// (traversed in opposite directions) gives both rings the same answer, and a point on a
// shared edge falls into at least one of them.
bool contains(const Polygon& ring, const Vec2& p) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2* lo = &ring[j];
    const Vec2* hi = &ring[i];
    if (lo->y() > hi->y()) std::swap(lo, hi);
    if (!(lo->y() <= p.y() && p.y() < hi->y())) continue;
    const double t = (p.y() - lo->y()) / (hi->y() - lo->y());
    const double x_cross = lo->x() + t * (hi->x() - lo->x());
    if (p.x() < x_cross) inside = !inside;
  }
  return inside;
}

BBox bbox(const Polygon& ring) {
  BBox box;
  for (const Vec2& p : ring) box.add(p);
  return box;
}

// Closest point a + t (b - a) with t = clamp((p - a)·(b - a) / |b - a|², 0, 1).
double distance2_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

}  // namespace nmmkit::geometry
