// Polygon moments, orientation, point-in-polygon and distances.
//
// Tolerances: the moment formulas are exact, so results differ from the closed forms by
// rounding only. Each check uses a relative tolerance of 1e-13 (a few hundred ulps,
// enough for sums of a few dozen terms), scaled by the size of the quantity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fixtures.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::geometry {
namespace {

using namespace test;

void expect_moments_near(const Moments& got, const Moments& want, double rel = 1e-13) {
  const double scale_area = std::abs(want.area) + 1e-300;
  const double scale1 = std::max({std::abs(want.x), std::abs(want.y), scale_area});
  const double scale2 =
      std::max({std::abs(want.xx), std::abs(want.xy), std::abs(want.yy), scale_area});
  EXPECT_NEAR(got.area, want.area, rel * scale_area);
  EXPECT_NEAR(got.x, want.x, rel * scale1);
  EXPECT_NEAR(got.y, want.y, rel * scale1);
  EXPECT_NEAR(got.xx, want.xx, rel * scale2);
  EXPECT_NEAR(got.xy, want.xy, rel * scale2);
  EXPECT_NEAR(got.yy, want.yy, rel * scale2);
}

// ∫ over [x0, x1] × [y0, y1]: products of the 1D integrals
// ∫ x^k dx = (x1^{k+1} - x0^{k+1}) / (k+1).
Moments rectangle_moments(double x0, double x1, double y0, double y1) {
  auto i0 = [](double a, double b) { return b - a; };
  auto i1 = [](double a, double b) { return (b * b - a * a) / 2; };
  auto i2 = [](double a, double b) { return (b * b * b - a * a * a) / 3; };
  Moments m;
  m.area = i0(x0, x1) * i0(y0, y1);
  m.x = i1(x0, x1) * i0(y0, y1);
  m.y = i0(x0, x1) * i1(y0, y1);
  m.xx = i2(x0, x1) * i0(y0, y1);
  m.xy = i1(x0, x1) * i1(y0, y1);
  m.yy = i0(x0, x1) * i2(y0, y1);
  return m;
}

TEST(Moments, RectangleMatchesClosedForm) {
  expect_moments_near(moments(rectangle(1, 4, 2, 7)), rectangle_moments(1, 4, 2, 7));
}

TEST(Moments, RectangleFarFromOriginKeepsPrecision) {
  // Taken about the first vertex, the sums do not cancel: the unit square at 1e6 keeps
  // its area to rounding of the coordinates (1e-10 ≈ ulp(1e6)).
  const Moments m = moments(rectangle(1e6, 1e6 + 1, -2e6, -2e6 + 1));
  EXPECT_NEAR(m.area, 1.0, 1e-10);
  EXPECT_NEAR(m.centroid().x(), 1e6 + 0.5, 1e-9);
  EXPECT_NEAR(m.centroid().y(), -2e6 + 0.5, 1e-9);
}

TEST(Moments, TriangleMatchesClosedForm) {
  const Vec2 p0(0.3, -1.2), p1(4.1, 0.7), p2(1.5, 3.3);
  const double a = ((p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x()) / 2;
  // Simplex integration: ∫x = A x̄, ∫x² = A/6 (Σ xᵢ² + Σ_{i<j} xᵢxⱼ),
  // ∫xy = A/12 (2 Σ xᵢyᵢ + Σ_{i≠j} xᵢyⱼ).
  const double x[3] = {p0.x(), p1.x(), p2.x()}, y[3] = {p0.y(), p1.y(), p2.y()};
  Moments want;
  want.area = a;
  want.x = a * (x[0] + x[1] + x[2]) / 3;
  want.y = a * (y[0] + y[1] + y[2]) / 3;
  want.xx =
      a / 6 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[0] * x[1] + x[1] * x[2] + x[0] * x[2]);
  want.yy =
      a / 6 * (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[0] * y[1] + y[1] * y[2] + y[0] * y[2]);
  double cross = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cross += (i == j ? 2 : 1) * x[i] * y[j];
  }
  want.xy = a / 12 * cross;
  expect_moments_near(moments({p0, p1, p2}), want);
}

TEST(Moments, RegularPolygonMatchesExactPolygonFormulas) {
  // Regular n-gon of radius 1 (a polygonal unit disc), Δ = 2π/n. Summing the triangles
  // (0, pₖ, pₖ₊₁): A = n/2 sin Δ, ∫x² = ∫y² = (A/6)(1 + cos Δ / 2), ∫x = ∫y = ∫xy = 0.
  // Moved to centre c: ∫x = cₓA, ∫x² = I + cₓ²A, ∫xy = cₓ c_y A.
  for (int n : {8, 64, 1000}) {
    const double delta = 2 * kPi / n;
    const double area = n / 2.0 * std::sin(delta);
    const double second = area / 6 * (1 + std::cos(delta) / 2);
    const Vec2 c(3, -2);
    Moments want;
    want.area = area;
    want.x = c.x() * area;
    want.y = c.y() * area;
    want.xx = second + c.x() * c.x() * area;
    want.yy = second + c.y() * c.y() * area;
    want.xy = c.x() * c.y() * area;
    // Vertices are rounded cos/sin, so allow 1e-12 relative (n terms of rounding).
    expect_moments_near(moments(regular_polygon(n, 1, c)), want, 1e-12);
  }
  // And the many-sided polygon approaches the disc: A → π, ∫x² → π/4 (error ~ Δ²).
  const Moments disc = moments(regular_polygon(1000, 1));
  EXPECT_NEAR(disc.area, kPi, 1e-4);
  EXPECT_NEAR(disc.xx, kPi / 4, 1e-4);
}

TEST(Moments, WeaklySimpleRingWithBridgeEqualsSquareMinusHole) {
  // Square [0,4]² with the hole [1,2]×[1,3] (clockwise), joined by the bridge
  // (0,2) -> (1,2) traversed both ways.
  const Polygon ring{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 2}, {1, 2},
                     {1, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  Moments want = rectangle_moments(0, 4, 0, 4);
  const Moments hole = rectangle_moments(1, 2, 1, 3);
  want.area -= hole.area, want.x -= hole.x, want.y -= hole.y;
  want.xx -= hole.xx, want.xy -= hole.xy, want.yy -= hole.yy;
  expect_moments_near(moments(ring), want);
  EXPECT_DOUBLE_EQ(signed_area(ring), 14.0);

  EXPECT_TRUE(contains(ring, {3, 3}));
  EXPECT_TRUE(contains(ring, {0.5, 1}));
  EXPECT_TRUE(contains(ring, {0.5, 2}));   // on the bridge line: still material
  EXPECT_FALSE(contains(ring, {1.5, 2}));  // in the hole
  EXPECT_FALSE(contains(ring, {5, 2}));
}

TEST(Moments, ClockwiseRingIsNegative) {
  Polygon ring = rectangle(1, 4, 2, 7);
  std::reverse(ring.begin(), ring.end());
  const Moments m = moments(ring), want = rectangle_moments(1, 4, 2, 7);
  Moments negated;
  negated.area = -want.area, negated.x = -want.x, negated.y = -want.y;
  negated.xx = -want.xx, negated.xy = -want.xy, negated.yy = -want.yy;
  expect_moments_near(m, negated);
  EXPECT_DOUBLE_EQ(signed_area(ring), -15.0);
}

TEST(Moments, PlusEqualsAddsEachIntegral) {
  Moments a = rectangle_moments(0, 1, 0, 2);
  const Moments b = rectangle_moments(1, 3, 0, 2);
  a += b;
  expect_moments_near(a, rectangle_moments(0, 3, 0, 2));
}

TEST(Moments, DegenerateRingsAreZero) {
  EXPECT_EQ(moments({}).area, 0.0);
  EXPECT_EQ(moments({{0, 0}, {1, 1}}).area, 0.0);
  EXPECT_EQ(signed_area({{0, 0}, {1, 1}}), 0.0);
}

TEST(Contains, ConvexAndNonConvex) {
  const Polygon l_shape{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(contains(l_shape, {0.5, 0.5}));
  EXPECT_TRUE(contains(l_shape, {1.5, 0.5}));
  EXPECT_TRUE(contains(l_shape, {0.5, 1.5}));
  EXPECT_FALSE(contains(l_shape, {1.5, 1.5}));
  EXPECT_FALSE(contains(l_shape, {-0.1, 0.5}));
  EXPECT_FALSE(contains(l_shape, {0.5, 2.1}));
  EXPECT_FALSE(contains({}, {0, 0}));
}

TEST(Contains, PointOnSharedEdgeFallsInExactlyOneOfTwoTriangles) {
  // Two triangles sharing the diagonal (0,0)-(1,1) with opposite orientation along it:
  // the half-open rule evaluated from the lower endpoint gives one and only one.
  const Polygon lower{{0, 0}, {1, 0}, {1, 1}}, upper{{0, 0}, {1, 1}, {0, 1}};
  for (double t : {0.1, 0.25, 0.3, 0.5, 0.7, 0.9}) {
    const Vec2 p(t, t);
    EXPECT_EQ(int(contains(lower, p)) + int(contains(upper, p)), 1) << t;
  }
}

TEST(BBoxOf, CoversAllVertices) {
  const BBox b = bbox({{1, 2}, {-3, 5}, {4, -1}});
  EXPECT_EQ(b.min, Vec2(-3, -1));
  EXPECT_EQ(b.max, Vec2(4, 5));
  EXPECT_DOUBLE_EQ(b.width(), 7.0);
  EXPECT_DOUBLE_EQ(b.height(), 6.0);
}

TEST(DistanceToSegment, InteriorEndsAndDegenerate) {
  const Vec2 a(0, 0), b(4, 0);
  EXPECT_DOUBLE_EQ(distance2_to_segment({2, 3}, a, b), 9.0);    // foot inside
  EXPECT_DOUBLE_EQ(distance2_to_segment({-3, 4}, a, b), 25.0);  // beyond a
  EXPECT_DOUBLE_EQ(distance2_to_segment({5, 1}, a, b), 2.0);    // beyond b
  EXPECT_DOUBLE_EQ(distance2_to_segment({1, 1}, a, a), 2.0);    // zero-length segment
}

}  // namespace
}  // namespace nmmkit::geometry
