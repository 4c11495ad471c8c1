#pragma once
// Hand-built CutResults for the nmm tests (no cutting: each atom and element is written
// out), so the tests need only geometry::moments from the geometry layer.
#include "geometry/cut.hpp"

namespace nmmkit::nmm::test {

/// Adds mesh triangle t as one atom and one element whose covers are its node ids.
inline void add_whole_triangle(geometry::CutResult& cut, Id t) {
  const auto& tri = cut.mesh.triangles[t];
  cut.atoms.push_back({t, {cut.mesh.nodes[tri[0]], cut.mesh.nodes[tri[1]], cut.mesh.nodes[tri[2]]}});
  geometry::ManifoldElement e;
  e.triangle = t;
  e.covers = {tri[0], tri[1], tri[2]};
  e.atoms = {static_cast<Id>(cut.atoms.size() - 1)};
  cut.elements.push_back(e);
}

/// Structured mesh of [x0, x0 + lx] × [y0, y0 + ly], nx × ny cells, two triangles each;
/// one physical cover per node, one element per triangle.
inline geometry::CutResult grid(int nx, int ny, double lx = 1, double ly = 1, double x0 = 0,
                                double y0 = 0) {
  geometry::CutResult cut;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) cut.mesh.nodes.push_back({x0 + lx * i / nx, y0 + ly * j / ny});
  auto node = [&](int i, int j) { return static_cast<Id>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      cut.mesh.triangles.push_back({node(i, j), node(i + 1, j), node(i + 1, j + 1)});
      cut.mesh.triangles.push_back({node(i, j), node(i + 1, j + 1), node(i, j + 1)});
    }
  cut.mesh.outer_edge.assign(cut.mesh.triangles.size(), {-1, -1, -1});
  for (std::size_t n = 0; n < cut.mesh.nodes.size(); ++n) cut.covers.push_back({static_cast<Id>(n)});
  for (std::size_t t = 0; t < cut.mesh.triangles.size(); ++t) add_whole_triangle(cut, static_cast<Id>(t));
  cut.element_block.assign(cut.elements.size(), 0);
  cut.n_blocks = 1;
  return cut;
}

/// The unit square as two triangles (0,0)-(1,0)-(1,1) and (0,0)-(1,1)-(0,1).
inline geometry::CutResult two_triangle_square() { return grid(1, 1); }

/// One triangle (0,0)-(2,0)-(0.5,1.5) whose one element has two atoms, split by the
/// segment from node 2 to the midpoint of edge 0-1 (as if by a partial crack ending at
/// the triangle's edge: the covers are not split). Atom 1's ring starts at node 1,
/// not node 0, to check that where a ring starts does not matter.
inline geometry::CutResult split_triangle() {
  geometry::CutResult cut;
  cut.mesh.nodes = {{0, 0}, {2, 0}, {0.5, 1.5}};
  cut.mesh.triangles = {{0, 1, 2}};
  cut.mesh.outer_edge = {{0, 1, 2}};
  cut.covers = {{0}, {1}, {2}};
  const Vec2 m(1, 0);
  cut.atoms.push_back({0, {{0, 0}, m, {0.5, 1.5}}});
  cut.atoms.push_back({0, {{2, 0}, {0.5, 1.5}, m}});
  geometry::ManifoldElement e;
  e.triangle = 0;
  e.covers = {0, 1, 2};
  e.atoms = {0, 1};
  cut.elements.push_back(e);
  cut.element_block = {0};
  cut.n_blocks = 1;
  return cut;
}

}  // namespace nmmkit::nmm::test
