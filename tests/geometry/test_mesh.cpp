// The mathematical-cover mesher and the point locator.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <random>
#include <utility>

#include "fixtures.hpp"
#include "common/input_error.hpp"
#include "geometry/mesh.hpp"
#include "geometry/point_locator.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::geometry {
namespace {

using namespace test;

const Polygon kLShape{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

Polygon triangle_ring(const TriangleMesh& m, std::size_t t) {
  return {m.nodes[m.triangles[t][0]], m.nodes[m.triangles[t][1]], m.nodes[m.triangles[t][2]]};
}

// Smallest angle of a triangle, in degrees.
double min_angle_deg(const Polygon& tri) {
  double smallest = 180;
  for (int k = 0; k < 3; ++k) {
    const Vec2 u = tri[(k + 1) % 3] - tri[k], v = tri[(k + 2) % 3] - tri[k];
    smallest = std::min(smallest, std::acos(u.dot(v) / (u.norm() * v.norm())) * 180 / kPi);
  }
  return smallest;
}

// Every property mesh_polygon promises, checked on one mesh.
void check_mesh(const TriangleMesh& mesh, const Polygon& outer, const SizeField& h,
                double min_angle_bound_deg = 20.6) {
  ASSERT_FALSE(mesh.triangles.empty());
  ASSERT_EQ(mesh.outer_edge.size(), mesh.triangles.size());
  const double scale = bbox(outer).width() + bbox(outer).height();
  std::vector<int> used(mesh.nodes.size(), 0);
  double area_sum = 0;
  // Undirected edge -> (number of triangles using it, outer-edge tag).
  std::map<std::pair<Id, Id>, std::pair<int, Id>> edges;
  std::vector<double> tagged_length(outer.size(), 0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Polygon tri = triangle_ring(mesh, t);
    const double a = signed_area(tri);
    ASSERT_GT(a, 0) << "triangle " << t << " is not counter-clockwise";
    area_sum += a;
    const Vec2 centroid = (tri[0] + tri[1] + tri[2]) / 3;
    double longest = 0;
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (tri[(k + 1) % 3] - tri[k]).norm());
    // The refinement criterion is exactly "longest edge ≤ h(centroid)"; 1e-12 covers
    // rounding of the lengths.
    EXPECT_LE(longest, h(centroid) * (1 + 1e-12)) << "triangle " << t;
    EXPECT_GE(min_angle_deg(tri), min_angle_bound_deg) << "triangle " << t;
    for (int k = 0; k < 3; ++k) {
      const Id i = mesh.triangles[t][k], j = mesh.triangles[t][(k + 1) % 3];
      used[i] = used[j] = 1;
      auto& entry = edges.try_emplace({std::min(i, j), std::max(i, j)}, 0, -1).first->second;
      ++entry.first;
      entry.second = std::max(entry.second, mesh.outer_edge[t][k]);
      const Id tag = mesh.outer_edge[t][k];
      if (tag < 0) continue;
      ASSERT_LT(tag, static_cast<Id>(outer.size()));
      const Vec2& a0 = outer[tag];
      const Vec2& a1 = outer[(tag + 1) % outer.size()];
      // Boundary Steiner points are rounded midpoints: within 1e-12 relative of the edge.
      EXPECT_LE(std::sqrt(distance2_to_segment(mesh.nodes[i], a0, a1)), 1e-12 * scale);
      EXPECT_LE(std::sqrt(distance2_to_segment(mesh.nodes[j], a0, a1)), 1e-12 * scale);
      tagged_length[tag] += (mesh.nodes[j] - mesh.nodes[i]).norm();
    }
  }
  // Areas: boundary nodes are off the exact edges by rounding only, so 1e-12 relative.
  EXPECT_NEAR(area_sum, signed_area(outer), 1e-12 * signed_area(outer));
  for (int u : used) EXPECT_EQ(u, 1);
  for (const auto& [edge, entry] : edges) {
    // A boundary edge has one triangle and a tag; an interior edge two and no tag.
    if (entry.second >= 0) {
      EXPECT_EQ(entry.first, 1);
    } else {
      EXPECT_EQ(entry.first, 2) << "edge " << edge.first << "-" << edge.second;
    }
  }
  for (std::size_t e = 0; e < outer.size(); ++e) {
    const double length = (outer[(e + 1) % outer.size()] - outer[e]).norm();
    EXPECT_NEAR(tagged_length[e], length, 1e-12 * scale) << "outer edge " << e;
  }
}

TEST(MeshPolygon, UniformSquare) {
  const Polygon square = rectangle(0, 1, 0, 1);
  const SizeField h = [](const Vec2&) { return 0.1; };
  const TriangleMesh mesh = mesh_polygon(square, h);
  check_mesh(mesh, square, h);
  // About 2 / (√3/4 · (0.1 · 0.8)²) triangles; a loose lower bound shows refinement ran.
  EXPECT_GT(mesh.triangles.size(), 150u);
}

// Memory order follows space: triangles in Z order of their centroids, nodes numbered
// by first use. Consecutive triangles are then neighbours or near: the mean distance
// between consecutive centroids of a 2 m x 1 m mesh at h = 0.05 m is 0.044 m, against
// 0.115 m in CGAL's face order (measured; a random order gives about 0.8 m). Bound 2 h;
// and every node appears first in order of its id.
TEST(MeshPolygon, TrianglesAndNodesAreInSpatialOrder) {
  const Polygon block = rectangle(0, 2, 0, 1);
  const double hh = 0.05;
  const TriangleMesh mesh = mesh_polygon(block, [&](const Vec2&) { return hh; });
  auto centroid = [&](const std::array<Id, 3>& t) {
    return Vec2((mesh.nodes[t[0]] + mesh.nodes[t[1]] + mesh.nodes[t[2]]) / 3.0);
  };
  double sum = 0;
  for (std::size_t t = 1; t < mesh.triangles.size(); ++t)
    sum += (centroid(mesh.triangles[t]) - centroid(mesh.triangles[t - 1])).norm();
  const double mean = sum / static_cast<double>(mesh.triangles.size() - 1);
  std::printf("mean distance between consecutive triangle centroids: %.4f m (h = %g m)\n", mean, hh);
  EXPECT_LT(mean, 2 * hh);
  Id next = 0;
  for (const auto& t : mesh.triangles)
    for (Id v : t) {
      ASSERT_LE(v, next) << "node " << v << " used before node " << next;
      if (v == next) ++next;
    }
  EXPECT_EQ(next, static_cast<Id>(mesh.nodes.size()));
}

TEST(MeshPolygon, CollinearCornersGetTheirOwnEdgeTags) {
  // Edges 0 and 1 lie on the same line; their pieces must be told apart.
  const Polygon outer{{0, 0}, {1, 0}, {3, 0}, {3, 1}, {0, 1}};
  const SizeField h = [](const Vec2&) { return 0.25; };
  check_mesh(mesh_polygon(outer, h), outer, h);
}

TEST(MeshPolygon, NonConvexLShapeAndPolygonalDisc) {
  const SizeField h = [](const Vec2& p) { return 0.05 + 0.1 * p.norm(); };
  check_mesh(mesh_polygon(kLShape, h), kLShape, h);
  const Polygon disc = regular_polygon(64, 1);
  const SizeField hd = [](const Vec2&) { return 0.08; };
  check_mesh(mesh_polygon(disc, hd), disc, hd);
}

TEST(MeshPolygon, SharpCornerAndManyVertices) {
  // A 5.7° wedge: near a small input angle no mesher can keep 20°, so only the other
  // properties are checked there.
  const Polygon wedge{{0, 0}, {1, 0}, {1, 0.1}};
  const SizeField h = [](const Vec2&) { return 0.02; };
  check_mesh(mesh_polygon(wedge, h), wedge, h, /*min_angle_bound_deg=*/0);
  // A 2000-gon whose edges are much shorter than h.
  const Polygon disc = regular_polygon(2000, 1);
  const SizeField hd = [](const Vec2& p) { return 0.02 + 0.2 * (1 - p.norm()); };
  check_mesh(mesh_polygon(disc, hd), disc, hd);
}

TEST(MeshPolygon, CoarseSizeStillGivesAValidShapeMesh) {
  const SizeField h = [](const Vec2&) { return 100.0; };
  check_mesh(mesh_polygon(kLShape, h), kLShape, h);
}

TEST(MeshPolygon, GradedFieldIsFinerWhereHIsSmaller) {
  const Polygon square = rectangle(0, 1, 0, 1);
  const SizeField h = [](const Vec2& p) { return 0.01 + 0.1 * p.x(); };
  const TriangleMesh mesh = mesh_polygon(square, h);
  check_mesh(mesh, square, h);
  double area_left = 0, area_right = 0;
  int n_left = 0, n_right = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Polygon tri = triangle_ring(mesh, t);
    const double cx = (tri[0].x() + tri[1].x() + tri[2].x()) / 3;
    if (cx < 0.2) area_left += signed_area(tri), ++n_left;
    if (cx > 0.8) area_right += signed_area(tri), ++n_right;
  }
  // h is 0.02 at x = 0.1 and 0.1 at x = 0.9: areas (∝ h²) differ by ~25×; ask for 4×.
  EXPECT_LT(area_left / n_left, 0.25 * area_right / n_right);
}

TEST(MeshPolygon, IsDeterministic) {
  const SizeField h = [](const Vec2& p) { return 0.03 + 0.05 * p.x(); };
  const TriangleMesh a = mesh_polygon(kLShape, h), b = mesh_polygon(kLShape, h);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.outer_edge, b.outer_edge);
  for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_EQ(a.nodes[i], b.nodes[i]);
}

TEST(MeshPolygon, RejectsClockwisePolygonAndBadSize) {
  Polygon cw = rectangle(0, 1, 0, 1);
  std::reverse(cw.begin(), cw.end());
  EXPECT_THROW(mesh_polygon(cw, [](const Vec2&) { return 0.1; }), InputError);
  EXPECT_THROW(mesh_polygon(rectangle(0, 1, 0, 1), [](const Vec2&) { return 0.0; }), InputError);
}

TEST(MeshPolygon, TimingTwoHundredThousandNodes) {
  // Printed, not asserted: the speed depends on the machine.
  const Polygon square = rectangle(0, 1, 0, 1);
  const SizeField h = [](const Vec2&) { return 0.0032; };
  const auto start = std::chrono::steady_clock::now();
  const TriangleMesh mesh = mesh_polygon(square, h);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ timing ] mesh_polygon: " << mesh.nodes.size() << " nodes, "
            << mesh.triangles.size() << " triangles in " << seconds << " s ("
            << mesh.nodes.size() / seconds / 1e3 << "k nodes/s)\n";
  EXPECT_GT(mesh.nodes.size(), 150000u);
}

// ---- Point locator -------------------------------------------------------------------

// A CutResult made by hand: one atom and one element per kept triangle of `mesh`.
CutResult one_element_per_triangle(TriangleMesh mesh, const std::vector<bool>& keep) {
  CutResult cut;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!keep[t]) continue;
    ManifoldElement e;
    e.triangle = static_cast<Id>(t);
    e.atoms = {static_cast<Id>(cut.atoms.size())};
    cut.atoms.push_back({static_cast<Id>(t), triangle_ring(mesh, t)});
    e.area = signed_area(cut.atoms.back().ring);
    cut.elements.push_back(e);
  }
  cut.mesh = std::move(mesh);
  return cut;
}

// Reference answer by scanning every element (unique for points off all edges).
Id locate_by_scan(const CutResult& cut, const Vec2& p) {
  for (std::size_t e = 0; e < cut.elements.size(); ++e) {
    for (Id a : cut.elements[e].atoms) {
      if (contains(cut.atoms[a].ring, p)) return static_cast<Id>(e);
    }
  }
  return -1;
}

// Barycentric-style closeness: p is in the closed triangle up to 1e-12 (rounding).
bool element_touches(const CutResult& cut, Id e, const Vec2& p) {
  for (Id a : cut.elements[e].atoms) {
    const Polygon& ring = cut.atoms[a].ring;
    bool inside = true;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Vec2 d = ring[(k + 1) % ring.size()] - ring[k], q = p - ring[k];
      if (d.x() * q.y() - d.y() * q.x() < -1e-12 * d.norm()) inside = false;
    }
    if (inside) return true;
  }
  return false;
}

TEST(PointLocator, AgreesWithScanAndHandlesEdgesVerticesAndGaps) {
  TriangleMesh mesh = mesh_polygon(kLShape, [](const Vec2&) { return 0.1; });
  // Leave out the triangles near (0.5, 0.5): a gap, like a hole, where nothing is found.
  std::vector<bool> keep(mesh.triangles.size());
  for (std::size_t t = 0; t < keep.size(); ++t) {
    const Polygon tri = triangle_ring(mesh, t);
    keep[t] = ((tri[0] + tri[1] + tri[2]) / 3 - Vec2(0.5, 0.5)).norm() > 0.2;
  }
  const CutResult cut = one_element_per_triangle(mesh, keep);
  const PointLocator locator(cut);

  std::mt19937 rng(42);
  std::uniform_real_distribution<double> coord(-0.2, 2.2);
  for (int i = 0; i < 20000; ++i) {
    const Vec2 p(coord(rng), coord(rng));
    ASSERT_EQ(locator.locate(p), locate_by_scan(cut, p)) << p.transpose();
  }
  EXPECT_EQ(locator.locate({0.5, 0.5}), -1);
  EXPECT_EQ(locator.locate({1.5, 1.5}), -1);
  EXPECT_EQ(locator.locate({-5, 0.5}), -1);

  // Points on shared edges and at shared vertices: some element holding them.
  for (const ManifoldElement& e : cut.elements) {
    const Polygon& ring = cut.atoms[e.atoms[0]].ring;
    for (int k = 0; k < 3; ++k) {
      for (const Vec2& p : {Vec2((ring[k] + ring[(k + 1) % 3]) / 2), ring[k]}) {
        if (std::min({p.x(), p.y(), 2 - p.x(), 2 - p.y()}) < 1e-9) continue;  // boundary
        if ((p - Vec2(0.5, 0.5)).norm() < 0.45) continue;                     // near the gap's rim
        if (p.x() > 1 - 1e-9 && p.y() > 1 - 1e-9) continue;                   // re-entrant boundary
        const Id found = locator.locate(p);
        ASSERT_GE(found, 0) << p.transpose();
        EXPECT_TRUE(element_touches(cut, found, p)) << p.transpose();
      }
    }
  }
}

TEST(PointLocator, ElementWithSeveralAtoms) {
  // Unit square as two triangles; triangle 0 holds two atoms (split from its corner
  // (1,0) to the diagonal's midpoint) in one element, as a partial crack would leave it.
  CutResult cut;
  cut.mesh.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  cut.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  cut.mesh.outer_edge = {{0, 1, -1}, {-1, 2, 3}};
  const Vec2 mid(0.5, 0.5);
  cut.atoms = {
      {0, {{0, 0}, {1, 0}, mid}}, {0, {{1, 0}, {1, 1}, mid}}, {1, {{0, 0}, {1, 1}, {0, 1}}}};
  ManifoldElement lower, upper;
  lower.triangle = 0, lower.atoms = {0, 1}, lower.area = 0.5;
  upper.triangle = 1, upper.atoms = {2}, upper.area = 0.5;
  cut.elements = {lower, upper};
  const PointLocator locator(cut);
  EXPECT_EQ(locator.locate({0.5, 0.1}), 0);    // first atom
  EXPECT_EQ(locator.locate({0.9, 0.5}), 0);    // second atom
  EXPECT_EQ(locator.locate({0.75, 0.25}), 0);  // on the split between the atoms
  EXPECT_EQ(locator.locate({0.2, 0.8}), 1);
  EXPECT_GE(locator.locate({0.3, 0.3}), 0);  // on the diagonal: either element
  EXPECT_EQ(locator.locate({1.5, 0.5}), -1);
}

TEST(PointLocator, EmptyCutFindsNothing) {
  const CutResult cut;
  const PointLocator locator(cut);
  EXPECT_EQ(locator.locate({0, 0}), -1);

  // An element without atoms (nothing left of it) is skipped, not spread over the grid.
  CutResult with_empty;
  with_empty.atoms = {{0, {{0, 0}, {1, 0}, {0, 1}}}};
  with_empty.elements.resize(2);
  with_empty.elements[1].atoms = {0};
  const PointLocator locator2(with_empty);
  EXPECT_EQ(locator2.locate({0.2, 0.2}), 1);
  EXPECT_EQ(locator2.locate({0.8, 0.8}), -1);
}

}  // namespace
}  // namespace nmmkit::geometry
