// Domain validation, curve naming, exact domain area.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fixtures.hpp"
#include "geometry/domain.hpp"
#include "common/input_error.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::geometry {
namespace {

using namespace test;

DomainSpec square_domain(double size = 10) {
  DomainSpec d;
  d.outer = rectangle(0, size, 0, size);
  d.line = 3;
  return d;
}

// Runs validate_domain, expecting an InputError at `line` whose message has `needle`.
void expect_input_error(const DomainSpec& d, int line, const std::string& needle) {
  try {
    validate_domain(d);
    ADD_FAILURE() << "expected InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(';'), std::string::npos)
        << "message should say how to fix it: " << e.what();
  }
}

TEST(CurvesOf, NamesOuterEdgesThenHolesThenJoints) {
  DomainSpec d = square_domain();
  d.edge_names = {"bottom", "", "top"};  // shorter than the edge list is allowed
  d.holes.push_back({rectangle(1, 2, 1, 2), "tunnel", 5});
  d.holes.push_back({rectangle(3, 4, 3, 4), "", 6});
  d.joints.push_back({{{5, 5}, {6, 6}}, "", "", 7});
  d.joints.push_back({{{5, 6}, {6, 7}}, "fault", "weak", 8});
  const auto curves = curves_of(d);
  ASSERT_EQ(curves.size(), 8u);
  const char* names[] = {"bottom", "edge1", "top", "edge3", "tunnel", "hole1", "joint0", "fault"};
  const CurveKind kinds[] = {CurveKind::OuterEdge, CurveKind::OuterEdge, CurveKind::OuterEdge,
                             CurveKind::OuterEdge, CurveKind::Hole,      CurveKind::Hole,
                             CurveKind::Joint,     CurveKind::Joint};
  const int indices[] = {0, 1, 2, 3, 0, 1, 0, 1};
  for (std::size_t i = 0; i < curves.size(); ++i) {
    EXPECT_EQ(curves[i].name, names[i]);
    EXPECT_EQ(curves[i].kind, kinds[i]);
    EXPECT_EQ(curves[i].index, indices[i]);
  }
}

TEST(ValidateDomain, MakesRingsCounterClockwiseAndKeepsEdgeNamesOnTheirEdges) {
  DomainSpec d;
  d.outer = {{0, 0}, {0, 10}, {10, 10}, {10, 0}};  // clockwise
  d.edge_names = {"left", "top", "right", "bottom"};
  Polygon hole = rectangle(2, 4, 2, 4);
  std::reverse(hole.begin(), hole.end());
  d.holes.push_back({hole, "h", 4});
  const DomainSpec v = validate_domain(d);
  EXPECT_GT(signed_area(v.outer), 0);
  EXPECT_GT(signed_area(v.holes[0].ring), 0);
  ASSERT_EQ(v.edge_names.size(), 4u);
  // Each name still belongs to the edge between the same two corners.
  auto name_of_edge = [&](const Vec2& a, const Vec2& b) {
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec2 &p = v.outer[i], &q = v.outer[(i + 1) % 4];
      if ((p == a && q == b) || (p == b && q == a)) return v.edge_names[i];
    }
    return std::string("?");
  };
  EXPECT_EQ(name_of_edge({0, 0}, {0, 10}), "left");
  EXPECT_EQ(name_of_edge({0, 10}, {10, 10}), "top");
  EXPECT_EQ(name_of_edge({10, 10}, {10, 0}), "right");
  EXPECT_EQ(name_of_edge({10, 0}, {0, 0}), "bottom");
}

TEST(ValidateDomain, AcceptsHoleCuttingTheBoundaryAndJointsCrossingIt) {
  DomainSpec d = square_domain();
  d.holes.push_back({regular_polygon(64, 1), "quarter", 4});   // centred on a corner
  d.joints.push_back({{{-1, 5}, {11, 5}}, "through", "", 5});  // both ends outside
  d.joints.push_back({{{5, 5}, {6, 7}, {8, 8}}, "inside", "", 6});
  EXPECT_NO_THROW(validate_domain(d));
}

TEST(ValidateDomain, RejectsTooFewVertices) {
  DomainSpec d;
  d.outer = {{0, 0}, {1, 0}};
  d.line = 2;
  expect_input_error(d, 2, "at least 3");
}

TEST(ValidateDomain, RejectsSelfIntersectingBowtie) {
  DomainSpec d;
  d.outer = {{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  d.line = 3;
  expect_input_error(d, 3, "outer boundary crosses or touches itself");
}

TEST(ValidateDomain, RejectsZeroLengthEdge) {
  DomainSpec d = square_domain();
  d.outer.insert(d.outer.begin() + 2, d.outer[1]);
  expect_input_error(d, 3, "outer boundary edge 1 has zero length");
  DomainSpec closed = square_domain();
  closed.outer.push_back(closed.outer.front());  // repeated closing vertex
  expect_input_error(closed, 3, "do not repeat the first vertex");
}

TEST(ValidateDomain, RejectsBadHoleRing) {
  DomainSpec d = square_domain();
  d.holes.push_back({{{1, 1}, {3, 3}, {3, 1}, {1, 3}}, "bow", 6});
  expect_input_error(d, 6, "hole 'bow' crosses or touches itself");
}

TEST(ValidateDomain, RejectsHoleOutsideTheDomain) {
  DomainSpec d = square_domain();
  d.holes.push_back({rectangle(20, 21, 20, 21), "x", 7});
  expect_input_error(d, 7, "hole 'x' lies outside the domain");
  // Sharing an edge with the boundary from outside is still outside.
  DomainSpec touching = square_domain();
  touching.holes.push_back({rectangle(10, 12, 2, 4), "", 8});
  expect_input_error(touching, 8, "hole 'hole0' lies outside the domain");
}

TEST(ValidateDomain, RejectsHoleCoveringTheWholeDomain) {
  DomainSpec d = square_domain();
  d.holes.push_back({rectangle(-1, 11, -1, 11), "big", 8});
  expect_input_error(d, 8, "hole 'big' covers the whole domain");
  DomainSpec two = square_domain();
  two.holes.push_back({rectangle(-1, 6, -1, 11), "left", 8});
  two.holes.push_back({rectangle(5, 11, -1, 11), "right", 9});
  expect_input_error(two, 9, "holes together cover the whole domain");
}

TEST(ValidateDomain, RejectsBadJoints) {
  DomainSpec outside = square_domain();
  outside.joints.push_back({{{11, 0}, {12, 5}}, "j", "", 9});
  expect_input_error(outside, 9, "joint 'j' lies outside the domain");

  DomainSpec in_hole = square_domain();
  in_hole.holes.push_back({rectangle(2, 8, 2, 8), "h", 4});
  in_hole.joints.push_back({{{3, 3}, {7, 7}}, "k", "", 10});
  expect_input_error(in_hole, 10, "joint 'k' lies outside the domain");

  DomainSpec along_boundary = square_domain();
  along_boundary.joints.push_back({{{-1, 0}, {11, 0}}, "", "", 11});
  expect_input_error(along_boundary, 11, "joint 'joint0' lies outside the domain");

  DomainSpec short_joint = square_domain();
  short_joint.joints.push_back({{{1, 1}}, "s", "", 12});
  expect_input_error(short_joint, 12, "at least 2");

  DomainSpec zero = square_domain();
  zero.joints.push_back({{{1, 1}, {2, 2}, {2, 2}}, "z", "", 13});
  expect_input_error(zero, 13, "joint 'z' segment 1 has zero length");
}

TEST(DomainArea, SquareMinusInteriorPolygonalCircle) {
  DomainSpec d = square_domain();
  const Polygon circle = regular_polygon(64, 1, {5, 5});
  d.holes.push_back({circle, "c", 4});
  // Exact set operations on the same vertices: equal to the polygon formula up to
  // rounding of the result to double (1e-12 on 100).
  EXPECT_NEAR(domain_area(d), 100 - signed_area(circle), 1e-12);
}

TEST(DomainArea, QuarterPlateHoleCuttingTheBoundary) {
  // Square [0,10]² minus the 64-gon of radius 1 at the origin: the square keeps all but
  // the quarter of the polygon in the first quadrant (64 is a multiple of 4, so the
  // axes are symmetry lines): 100 − A₆₄/4 with A₆₄ = 32 sin(2π/64). The polygon's
  // vertices are rounded cos/sin, so the symmetry holds to ~1e-15; 1e-12 is ample.
  DomainSpec d = square_domain();
  const Polygon circle = regular_polygon(64, 1);
  d.holes.push_back({circle, "tunnel", 4});
  const DomainSpec v = validate_domain(d);
  EXPECT_NEAR(domain_area(v), 100 - signed_area(circle) / 4, 1e-12);
  EXPECT_NEAR(domain_area(v), 100 - 8 * std::sin(2 * kPi / 64), 1e-12);
}

TEST(DomainArea, OverlappingHolesCountOnce) {
  DomainSpec d = square_domain();
  d.holes.push_back({rectangle(1, 4, 1, 4), "a", 4});
  d.holes.push_back({rectangle(3, 6, 3, 6), "b", 5});
  EXPECT_NEAR(domain_area(d), 100 - (9 + 9 - 1), 1e-12);
  EXPECT_NEAR(domain_area(square_domain()), 100, 1e-12);
}

TEST(DomainContains, InsideOuterAndOutsideHoles) {
  DomainSpec d = square_domain();
  d.holes.push_back({rectangle(2, 4, 2, 4), "h", 4});
  EXPECT_TRUE(domain_contains(d, {1, 1}));
  EXPECT_TRUE(domain_contains(d, {5, 3}));
  EXPECT_FALSE(domain_contains(d, {3, 3}));
  EXPECT_FALSE(domain_contains(d, {11, 3}));
  EXPECT_FALSE(domain_contains(d, {-1, -1}));
}

}  // namespace
}  // namespace nmmkit::geometry
