#include "geometry/mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/input_error.hpp"
#include "geometry/polygon.hpp"
#include "geometry/internal/size_field_criteria.hpp"

namespace nmmkit::geometry {
namespace {

// Exact predicates keep the triangulation valid; Steiner points need no exactness.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Id, K, CGAL::Delaunay_mesh_vertex_base_2<K>>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;

using Criteria = SizeFieldCriteria<CDT>;

bool is_boundary_edge(const CDT& cdt, CDT::Face_handle f, int opposite_vertex) {
  const CDT::Face_handle other = f->neighbor(opposite_vertex);
  return cdt.is_infinite(other) || !other->is_in_domain();
}

// The point s/m of the way from p to q.
K::Point_2 along(const K::Point_2& p, const K::Point_2& q, int s, int m) {
  return K::Point_2(((m - s) * p.x() + s * q.x()) / m, ((m - s) * p.y() + s * q.y()) / m);
}

// Splits every inside triangle (a, b, c) into m² similar triangles by adding the points
// (i a + j b + k c) / m, i + j + k = m. Similar triangles keep their angles, and the
// constrained Delaunay triangulation of the new points has no smaller minimum angle than
// this split, so the quality survives while the edges become m times shorter. Points on
// the outer boundary go into their constrained edge, which splits the constraint.
void split_inside_triangles(CDT& cdt, int m) {
  std::vector<K::Point_2> new_points;
  std::vector<std::pair<CDT::Vertex_handle, CDT::Vertex_handle>> boundary_edges;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    const K::Point_2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(),
                     &c = f->vertex(2)->point();
    for (int i = 1; i < m; ++i) {
      for (int j = 1; i + j < m; ++j) {
        const int k = m - i - j;
        new_points.emplace_back((i * a.x() + j * b.x() + k * c.x()) / m,
                                (i * a.y() + j * b.y() + k * c.y()) / m);
      }
    }
    for (int e = 0; e < 3; ++e) {
      const CDT::Vertex_handle u = f->vertex(CDT::ccw(e)), w = f->vertex(CDT::cw(e));
      if (f->is_constrained(e)) {
        boundary_edges.emplace_back(u, w);
        continue;
      }
      // An interior edge is seen from both its faces (as u -> w and w -> u): take it once.
      if (u->point() < w->point()) {
        for (int s = 1; s < m; ++s) new_points.push_back(along(u->point(), w->point(), s, m));
      }
    }
  }
  for (const auto& [u, w] : boundary_edges) {
    CDT::Vertex_handle previous = u;
    for (int s = 1; s < m; ++s) {
      CDT::Face_handle f;
      int i = 0;
      if (!cdt.is_edge(previous, w, f, i)) break;
      previous = cdt.insert(along(u->point(), w->point(), s, m), CDT::EDGE, f, i);
    }
  }
  cdt.insert(new_points.begin(), new_points.end());  // spatially sorted insertion
}

/// Interleaves the low 16 bits of x and y (x in the even bits): a Z-order (Morton) key.
std::uint32_t morton_key(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint32_t v) {
    v &= 0xFFFF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

/// The mesh with its triangles in Z order of their centroids and its nodes numbered in
/// order of first use. Every per-element and per-cover array follows this order (the
/// particles of an element are contiguous, its covers are its nodes), so neighbours in
/// space become neighbours in memory. CGAL's face order is only partly spatial: at 1M
/// particles the link check, which reads both particles of each link, ran 1.56-1.78
/// times slower per particle than at 10k, and 1.41-1.43 times in Z order
/// (bench/pnmm_step). Deterministic: the keys come from the coordinates, ties keep
/// CGAL's order.
TriangleMesh spatially_ordered(TriangleMesh mesh) {
  const std::size_t nt = mesh.triangles.size();
  if (nt == 0) return mesh;
  BBox box;
  for (const Vec2& p : mesh.nodes) box.add(p);
  const double w = std::max(box.width(), 1e-300), h = std::max(box.height(), 1e-300);
  std::vector<std::pair<std::uint32_t, std::size_t>> order(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec2 c = (mesh.nodes[tri[0]] + mesh.nodes[tri[1]] + mesh.nodes[tri[2]]) / 3.0;
    const auto qx = static_cast<std::uint32_t>(std::clamp((c.x() - box.min.x()) / w, 0.0, 1.0) * 65535.0);
    const auto qy = static_cast<std::uint32_t>(std::clamp((c.y() - box.min.y()) / h, 0.0, 1.0) * 65535.0);
    order[t] = {morton_key(qx, qy), t};
  }
  std::sort(order.begin(), order.end());
  TriangleMesh out;
  std::vector<Id> new_id(mesh.nodes.size(), -1);
  out.triangles.reserve(nt);
  out.outer_edge.reserve(nt);
  for (const auto& [key, t] : order) {
    std::array<Id, 3> tri = mesh.triangles[t];
    for (Id& v : tri) {
      if (new_id[v] < 0) {
        new_id[v] = static_cast<Id>(out.nodes.size());
        out.nodes.push_back(mesh.nodes[v]);
      }
      v = new_id[v];
    }
    out.triangles.push_back(tri);
    out.outer_edge.push_back(mesh.outer_edge[t]);
  }
  return out;
}

}  // namespace

TriangleMesh mesh_polygon(const Polygon& outer, const SizeField& h) {
  const std::size_t n_outer = outer.size();
  if (n_outer < 3 || signed_area(outer) <= 0) {
    throw InputError(
        "mesh_polygon needs a counter-clockwise polygon with at least 3 "
        "vertices; validate the domain first");
  }

  CDT cdt;
  std::vector<CDT::Vertex_handle> corner(n_outer);
  CDT::Face_handle hint;
  for (std::size_t i = 0; i < n_outer; ++i) {
    corner[i] = cdt.insert(K::Point_2(outer[i].x(), outer[i].y()), hint);
    hint = corner[i]->face();  // consecutive corners are close: walk from the last one
  }
  for (std::size_t i = 0; i < n_outer; ++i) {
    cdt.insert_constraint(corner[i], corner[(i + 1) % n_outer]);
  }
  // Speed: mesh first for 4h, split each triangle into 16 similar ones, then refine for
  // h. Most triangles are already good, so the mesher's priority queue (the costly part
  // of CGAL's refinement) sees few faces. Without seeds the mesher marks the faces inside
  // the constraints as in_domain(), on each call.
  constexpr int kSplit = 4;
  CGAL::refine_Delaunay_mesh_2(cdt, Criteria(h, kSplit));
  split_inside_triangles(cdt, kSplit);
  CGAL::refine_Delaunay_mesh_2(cdt, Criteria(h));

  // Number the vertices used by inside faces, in the triangulation's (deterministic)
  // storage order.
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    for (int k = 0; k < 3; ++k) f->vertex(k)->info() = 0;
  }
  TriangleMesh mesh;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (v->info() < 0) continue;
    v->info() = static_cast<Id>(mesh.nodes.size());
    mesh.nodes.emplace_back(v->point().x(), v->point().y());
  }

  // Triangles (CGAL faces are counter-clockwise). Local edge k runs node k -> k+1, the
  // edge opposite CGAL vertex k+2. A boundary edge has the inside to its left, so
  // boundary_next maps its start node to its end node along the outer boundary.
  std::vector<Id> boundary_next(mesh.nodes.size(), -1);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    const std::array<Id, 3> tri{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::array<Id, 3> on_boundary{-1, -1, -1};
    for (int k = 0; k < 3; ++k) {
      if (!is_boundary_edge(cdt, f, (k + 2) % 3)) continue;
      boundary_next[tri[k]] = tri[(k + 1) % 3];
      on_boundary[k] = 0;  // outer-edge index filled in below
    }
    mesh.triangles.push_back(tri);
    mesh.outer_edge.push_back(on_boundary);
  }

  // Walk the boundary from corner 0 counter-clockwise. Every boundary node between
  // corner e and corner e+1 starts a piece of outer edge e. This is exact and O(n):
  // Steiner points need not lie exactly on their edge's line.
  std::vector<Id> edge_from(mesh.nodes.size(), -1);
  const Id start = corner[0]->info();
  Id node = start;
  std::size_t edge = 0;
  for (std::size_t steps = 0; steps < mesh.nodes.size(); ++steps) {
    edge_from[node] = static_cast<Id>(edge);
    node = boundary_next[node];
    if (node < 0) break;
    if (edge + 1 < n_outer && node == corner[edge + 1]->info()) ++edge;
    if (node == start) break;
  }
  if (node != start || edge + 1 != n_outer) {
    throw std::logic_error("mesh_polygon: the mesh boundary does not follow the polygon");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.outer_edge[t][k] >= 0) mesh.outer_edge[t][k] = edge_from[mesh.triangles[t][k]];
    }
  }
  return spatially_ordered(std::move(mesh));
}

}  // namespace nmmkit::geometry
