#pragma once
// Hand-built models for the contact tests: square blocks that share no cover, meshed
// into particles, and links made by hand (every particle edge shared by two particles
// of one block), so the tests do not depend on make_links.
#include <algorithm>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "geometry/cut.hpp"
#include "geometry/particle_mesh.hpp"
#include "pnmm/links.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm::test {

/// One square block of side `size` per corner (lower left), each two triangles
/// (0,1,2), (0,2,3) with their own nodes and covers; block b = elements 2b, 2b + 1.
inline geometry::CutResult square_blocks(const std::vector<Vec2>& corners, double size) {
  geometry::CutResult cut;
  for (std::size_t b = 0; b < corners.size(); ++b) {
    const Id n0 = static_cast<Id>(cut.mesh.nodes.size());
    const Vec2& c = corners[b];
    for (const Vec2& o : {Vec2(0, 0), Vec2(size, 0), Vec2(size, size), Vec2(0, size)}) {
      cut.mesh.nodes.push_back(c + o);
      cut.covers.push_back({static_cast<Id>(cut.mesh.nodes.size() - 1)});
    }
    for (const std::array<Id, 3>& tri : {std::array<Id, 3>{n0, n0 + 1, n0 + 2}, std::array<Id, 3>{n0, n0 + 2, n0 + 3}}) {
      const Id t = static_cast<Id>(cut.mesh.triangles.size());
      cut.mesh.triangles.push_back(tri);
      cut.mesh.outer_edge.push_back({-1, -1, -1});
      cut.atoms.push_back({t, {cut.mesh.nodes[tri[0]], cut.mesh.nodes[tri[1]], cut.mesh.nodes[tri[2]]}});
      geometry::ManifoldElement e;
      e.triangle = t;
      e.covers = tri;
      e.atoms = {static_cast<Id>(cut.atoms.size() - 1)};
      e.area = size * size / 2;
      cut.elements.push_back(e);
      cut.element_block.push_back(static_cast<Id>(b));
    }
  }
  cut.n_blocks = static_cast<Id>(corners.size());
  return cut;
}

inline Particles particles_of(const geometry::CutResult& cut, double particle_size) {
  std::vector<Id> all(cut.elements.size());
  for (Id e = 0; e < static_cast<Id>(all.size()); ++e) all[e] = e;
  return make_particles(geometry::mesh_elements(cut, all, particle_size), cut);
}

/// An intact link for every particle edge shared by two particles of one block.
inline Links hand_links(const Particles& p) {
  std::map<std::pair<Id, Id>, std::vector<Id>> users;
  for (Id i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Id a = p.nodes[i][k], b = p.nodes[i][(k + 1) % 3];
      users[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
  Links l;
  for (const auto& [edge, u] : users) {
    if (u.size() != 2 || p.block[u[0]] != p.block[u[1]]) continue;
    l.a.push_back(std::min(u[0], u[1]));
    l.b.push_back(std::max(u[0], u[1]));
    const Vec2 &x = p.vertices[edge.first], &y = p.vertices[edge.second];
    l.p.push_back(x);
    l.q.push_back(y);
    l.length.push_back((y - x).norm());
    Vec2 n((y - x).y(), -(y - x).x());
    n.normalize();
    if (n.dot(p.centroid[l.b.back()] - p.centroid[l.a.back()]) < 0) n = -n;
    l.normal.push_back(n);
    l.state.push_back(LinkState::Intact);
    l.failure_time.push_back(0);
  }
  l.link_start.assign(static_cast<std::size_t>(p.size()) + 1, 0);
  for (Id k = 0; k < l.size(); ++k) {
    ++l.link_start[l.a[k] + 1];
    ++l.link_start[l.b[k] + 1];
  }
  for (std::size_t i = 1; i < l.link_start.size(); ++i) l.link_start[i] += l.link_start[i - 1];
  l.link_ids.resize(l.link_start.back());
  std::vector<Id> next(l.link_start.begin(), l.link_start.end() - 1);
  for (Id k = 0; k < l.size(); ++k) {
    l.link_ids[next[l.a[k]]++] = k;
    l.link_ids[next[l.b[k]]++] = k;
  }
  return l;
}

}  // namespace nmmkit::pnmm::test
