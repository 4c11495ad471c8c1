#pragma once
// Hand-built CutResults with a horizontal joint y = 0.5 across the 2 × 1 mesh of
// tests/nmm/fixtures.hpp (grid(2, 1): nodes 0 (0,0), 1 (1,0), 2 (2,0), 3 (0,1), 4 (1,1),
// 5 (2,1); triangles T0 (0,1,4), T1 (0,4,3), T2 (1,2,5), T3 (1,5,4)).
#include <algorithm>

#include "../nmm/fixtures.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::nmm::test {

constexpr double kJointY = 0.5;

/// The part of the convex counter-clockwise ring below (or above) y = y0
/// (Sutherland-Hodgman); points on the line get y = y0 exactly.
inline Polygon clip_y(const Polygon& ring, double y0, bool below) {
  auto inside = [&](const Vec2& p) { return below ? p.y() <= y0 : p.y() >= y0; };
  Polygon out;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& P = ring[i];
    const Vec2& Q = ring[(i + 1) % ring.size()];
    if (inside(P)) out.push_back(P);
    if (inside(P) != inside(Q)) {
      const double x = P.x() + (y0 - P.y()) / (Q.y() - P.y()) * (Q.x() - P.x());
      out.push_back({x, y0});
    }
  }
  return out;
}

/// The edges of a clipped ring on y = y0, in ring order (material on the left).
inline std::vector<geometry::Segment> faces_on_line(const Polygon& ring, double y0, Id curve) {
  std::vector<geometry::Segment> faces;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    if (a.y() == y0 && b.y() == y0) faces.push_back({a, b, curve});
  }
  return faces;
}

inline void add_element(geometry::CutResult& cut, Id t, const Polygon& ring, std::array<Id, 3> covers,
                        std::vector<geometry::Segment> faces) {
  cut.atoms.push_back({t, ring});
  geometry::ManifoldElement e;
  e.triangle = t;
  e.covers = covers;
  e.atoms = {static_cast<Id>(cut.atoms.size() - 1)};
  e.joint_faces = std::move(faces);
  e.area = geometry::signed_area(ring);
  cut.elements.push_back(e);
}

inline Polygon triangle_ring(const geometry::CutResult& cut, Id t) {
  const auto& tri = cut.mesh.triangles[t];
  return {cut.mesh.nodes[tri[0]], cut.mesh.nodes[tri[1]], cut.mesh.nodes[tri[2]]};
}

/// Triangle t cut by the joint into a lower and an upper element with the given covers;
/// `upper_first` adds the upper one first (so it gets the smaller element id).
inline void add_split(geometry::CutResult& cut, Id t, std::array<Id, 3> lower,
                      std::array<Id, 3> upper, bool upper_first) {
  const Polygon ring = triangle_ring(cut, t);
  const Polygon lo = clip_y(ring, kJointY, true), hi = clip_y(ring, kJointY, false);
  if (upper_first) add_element(cut, t, hi, upper, faces_on_line(hi, kJointY, 0));
  add_element(cut, t, lo, lower, faces_on_line(lo, kJointY, 0));
  if (!upper_first) add_element(cut, t, hi, upper, faces_on_line(hi, kJointY, 0));
}

inline geometry::CutResult strip_mesh() {
  geometry::CutResult cut = grid(2, 1, 2, 1);  // mesh only; atoms and elements redone
  cut.atoms.clear();
  cut.elements.clear();
  cut.covers.clear();
  cut.curves = {{geometry::CurveKind::Joint, "joint", 0}};
  return cut;
}

inline void finish(geometry::CutResult& cut) {
  cut.element_block.assign(cut.elements.size(), 0);
  cut.n_blocks = 1;
}

/// The joint y = 0.5 crosses the whole strip from x = 0 to x = 2: every node's star is
/// split, so node n has cover n below and cover 6 + n above. Odd triangles add their
/// upper element first, so element A of a piece is sometimes the lower, sometimes the
/// upper element.
inline geometry::CutResult full_strip() {
  geometry::CutResult cut = strip_mesh();
  for (Id c = 0; c < 12; ++c) cut.covers.push_back({c % 6});
  for (Id t = 0; t < 4; ++t) {
    const auto& tri = cut.mesh.triangles[t];
    add_split(cut, t, {tri[0], tri[1], tri[2]}, {tri[0] + 6, tri[1] + 6, tri[2] + 6}, t % 2 == 1);
  }
  finish(cut);
  return cut;
}

/// The joint y = 0.5 from x = 0 ends at x = 1.25 inside T3 (and inside the patches of
/// nodes 1, 4 and 5). Only the stars of nodes 0 and 3 are split: covers 0..5 (one per
/// node; for nodes 0 and 3 the part below the joint), 6 (node 0, above), 7 (node 3,
/// above). T0 and T1 split into elements whose covers differ at node 0 (and 3); T3 is
/// one element holding the joint's dangling end twice (an antenna); T2 is whole.
inline geometry::CutResult partial_strip() {
  geometry::CutResult cut = strip_mesh();
  for (Id n : {0, 1, 2, 3, 4, 5, 0, 3}) cut.covers.push_back({n});
  add_split(cut, 0, {0, 1, 4}, {6, 1, 4}, false);
  add_split(cut, 1, {0, 4, 3}, {6, 4, 7}, false);
  add_element(cut, 2, triangle_ring(cut, 2), {1, 2, 5}, {});
  const Vec2 edge(1, kJointY), tip(1.25, kJointY);
  add_element(cut, 3, triangle_ring(cut, 3), {1, 5, 4}, {{edge, tip, 0}, {tip, edge, 0}});
  finish(cut);
  return cut;
}

}  // namespace nmmkit::nmm::test
