// Cutting invariants (docs/design.md "Cover cutting"): element areas sum to the domain area,
// the weights form a partition of unity everywhere, a joint that fully crosses a patch
// splits it into two physical covers and one that ends inside does not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/cut.hpp"
#include "geometry/domain.hpp"
#include "geometry/mesh.hpp"
#include "geometry/point_locator.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::geometry {
namespace {

Polygon circle(const Vec2& c, double r, int n) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
  }
  return p;
}

/// A 10 × 10 plate with a circular hole, a hole that cuts the top edge, a joint crossing
/// the whole plate, a partial joint, two crossing joints and a branched joint.
DomainSpec plate_with_everything() {
  DomainSpec d;
  d.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  d.edge_names = {"bottom", "right", "top", "left"};
  d.holes.push_back({circle({7, 7}, 1.0, 40), "tunnel", 1});
  d.holes.push_back({circle({3, 10}, 0.8, 24), "cavern", 2});  // cuts the top edge
  d.joints.push_back({{{0, 2.1}, {10, 3.3}}, "full", "", 3});  // boundary to boundary
  d.joints.push_back({{{6.2, 5.05}, {8.7, 4.4}}, "partial", "", 4});  // ends inside at both tips
  d.joints.push_back({{{1.0, 5.0}, {4.0, 8.0}}, "cross_a", "", 5});
  d.joints.push_back({{{1.0, 8.0}, {4.0, 5.0}}, "cross_b", "", 6});
  d.joints.push_back({{{6.0, 1.0}, {7.5, 1.6}, {9.0, 1.0}}, "branch_main", "", 7});
  d.joints.push_back({{{7.5, 1.6}, {7.6, 2.6}}, "branch_side", "", 8});
  return validate_domain(d);
}

CutResult cut_plate(const DomainSpec& d, double h) {
  return cut(d, mesh_polygon(d.outer, [h](const Vec2& x) { return (x - Vec2(7, 7)).norm() < 2.5 ? h / 2 : h; }));
}

double distance_to_joints(const DomainSpec& d, const Vec2& p) {
  double best = 1e300;
  for (const auto& j : d.joints)
    for (size_t i = 0; i + 1 < j.polyline.size(); ++i)
      best = std::min(best, std::sqrt(distance2_to_segment(p, j.polyline[i], j.polyline[i + 1])));
  return best;
}

TEST(Cutting, ElementAreasSumToDomainArea) {
  const DomainSpec d = plate_with_everything();
  const CutResult r = cut_plate(d, 0.6);
  ASSERT_GT(r.n_cut_triangles, 0);
  double sum = 0;
  for (const auto& e : r.elements) {
    EXPECT_GT(e.area, 0.0);
    sum += e.area;
  }
  // Atoms come from exact intersections rounded to double: a relative error of a few
  // ulps per atom, far below 1e-12 for a few thousand atoms.
  EXPECT_NEAR(sum, domain_area(d), 1e-12 * domain_area(d));
}

TEST(Cutting, WeightsArePartitionOfUnityAtRandomPoints) {
  const DomainSpec d = plate_with_everything();
  const CutResult r = cut_plate(d, 0.6);
  const PointLocator locator(r);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  int inside = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 p(u(rng), u(rng));
    // Points within 1e-9 of a joint or a hole edge may go to either side.
    if (distance_to_joints(d, p) < 1e-9) continue;
    int holders = 0;
    double weight_sum = 0;
    for (Id e = 0; e < static_cast<Id>(r.elements.size()); ++e) {
      bool in = false;
      for (Id a : r.elements[e].atoms) in = in || contains(r.atoms[a].ring, p);
      if (!in) continue;
      ++holders;
      for (double w : triangle_weights(r.mesh, r.elements[e].triangle, p)) weight_sum += w;
      EXPECT_EQ(locator.locate(p), e);
    }
    if (domain_contains(d, p)) {
      ++inside;
      EXPECT_EQ(holders, 1) << "point (" << p.x() << ", " << p.y() << ")";
      EXPECT_NEAR(weight_sum, 1.0, 1e-12);
    } else {
      EXPECT_EQ(holders, 0);
      EXPECT_EQ(locator.locate(p), -1);
    }
  }
  EXPECT_GT(inside, 2500);
}

/// Covers of each mesh node.
std::vector<int> covers_per_node(const CutResult& r) {
  std::vector<int> n(r.mesh.nodes.size(), 0);
  for (const auto& c : r.covers) ++n[c.node];
  return n;
}

bool star_contains(const CutResult& r, Id node, const Vec2& p) {
  for (Id t = 0; t < static_cast<Id>(r.mesh.triangles.size()); ++t) {
    const auto& tri = r.mesh.triangles[t];
    if (tri[0] != node && tri[1] != node && tri[2] != node) continue;
    const auto w = triangle_weights(r.mesh, t, p);
    if (w[0] >= -1e-12 && w[1] >= -1e-12 && w[2] >= -1e-12) return true;
  }
  return false;
}

TEST(Cutting, FullCrossingSplitsPatchPartialDoesNot) {
  DomainSpec d;
  d.outer = {{0, 0}, {10, 0}, {10, 4}, {0, 4}};
  d.joints.push_back({{{0, 1.0}, {4.0, 1.4}}, "through", "", 1});  // crosses stars near it
  d.joints.push_back({{{6.0, 2.0}, {8.0, 2.3}}, "partial", "", 2});
  d = validate_domain(d);
  const CutResult r = cut(d, mesh_polygon(d.outer, [](const Vec2&) { return 0.5; }));
  const auto n = covers_per_node(r);
  int split = 0, tip_stars = 0;
  for (Id node = 0; node < static_cast<Id>(r.mesh.nodes.size()); ++node) {
    const Vec2& x = r.mesh.nodes[node];
    const bool near_through = std::sqrt(distance2_to_segment(x, {0, 1.0}, {4.0, 1.4})) < 0.05;
    if (star_contains(r, node, {6.0, 2.0}) || star_contains(r, node, {8.0, 2.3})) {
      // A tip inside the patch: the crack does not separate the patch.
      ++tip_stars;
      EXPECT_EQ(n[node], 1) << "node at (" << x.x() << ", " << x.y() << ") holds a crack tip";
    }
    // A node whose star the through-joint crosses (it passes within the star, away from
    // the joint's ends) gets two covers; nodes far from every joint get one.
    if (!near_through && x.x() > 0.8 && x.x() < 3.2 && std::abs(x.y() - (1.0 + 0.1 * x.x())) < 0.15) {
      ++split;
      EXPECT_EQ(n[node], 2) << "node at (" << x.x() << ", " << x.y() << ")";
    }
    if (x.x() > 4.8 && x.x() < 5.2) {
      EXPECT_EQ(n[node], 1);
    }
  }
  EXPECT_GT(split, 0);
  EXPECT_GT(tip_stars, 0);
}

TEST(Cutting, HoleCuttingTheBoundaryIsSubtracted) {
  DomainSpec d;
  d.outer = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  d.holes.push_back({circle({0, 0}, 1.0, 64), "tunnel", 1});
  d = validate_domain(d);
  const CutResult r = cut(d, mesh_polygon(d.outer, [](const Vec2&) { return 0.3; }));
  double sum = 0, tunnel_length = 0;
  for (const auto& e : r.elements) {
    sum += e.area;
    for (const auto& s : e.boundary)
      if (r.curves[s.curve].name == "tunnel") tunnel_length += (s.b - s.a).norm();
  }
  EXPECT_NEAR(sum, domain_area(d), 1e-12 * 16);
  // The quarter of a 64-gon of circumradius 1: 16 chords of 2 sin(π/64).
  EXPECT_NEAR(tunnel_length, 16 * 2 * std::sin(M_PI / 64), 1e-12);
}

}  // namespace
}  // namespace nmmkit::geometry

namespace nmmkit::geometry {
namespace {

// A hole vertex a rounding error inside the outer boundary (cos 90° = 6e-17) leaves a
// sliver atom of ~1e-35 m²; its cover would have next to no support and make the
// stiffness singular. The cut drops atoms below 1e-10 of their triangle.
TEST(Cutting, RoundingSliversAreDropped) {
  // A fan of four triangles around (1, 1); the hole's edge x + y = 2 − 2e-15 passes a
  // rounding error below the diagonal (2, 0) – (1, 1) – (0, 2), leaving slivers of
  // ~3e-15 m² in the two lower triangles. Kept, the cover of node (0, 0) would live on
  // them alone: a singular stiffness.
  DomainSpec d;
  d.outer = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const double eps = 2e-15;
  d.holes.push_back({{{-1, -1}, {3 - eps, -1}, {-1, 3 - eps}}, "cut", 1});
  d = validate_domain(d);
  TriangleMesh mesh;
  mesh.nodes = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}};
  mesh.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  mesh.outer_edge = {{0, -1, -1}, {1, -1, -1}, {2, -1, -1}, {3, -1, -1}};
  const CutResult r = cut(d, mesh);
  EXPECT_EQ(r.n_dropped_slivers, 2);
  double sum = 0;
  for (const auto& e : r.elements) {
    sum += e.area;
    EXPECT_GT(e.area, 1e-10);
  }
  EXPECT_NEAR(sum, domain_area(d), 1e-12 * 4);  // the slivers held ~1e-15 of it
  for (const auto& c : r.covers) EXPECT_NE(c.node, 0) << "node (0, 0) keeps a cover";
}

TEST(Cutting, UntouchedTrianglesSkipTheArrangement) {
  DomainSpec d;
  d.outer = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  d = validate_domain(d);
  const CutResult r = cut(d, mesh_polygon(d.outer, [](const Vec2&) { return 0.5; }));
  EXPECT_EQ(r.n_cut_triangles, 0);
  EXPECT_EQ(r.elements.size(), r.mesh.triangles.size());
  EXPECT_EQ(r.covers.size(), r.mesh.nodes.size());
}

}  // namespace
}  // namespace nmmkit::geometry
