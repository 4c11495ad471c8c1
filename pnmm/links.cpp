#include "pnmm/links.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>

#include "geometry/polygon.hpp"

namespace nmmkit::pnmm {

Id Links::count(LinkState s) const {
  return static_cast<Id>(std::count(state.begin(), state.end(), s));
}

namespace {

/// True when the particle edge p-q lies on one of `faces`: both end points within
/// `tol` (m) of the same face segment. A face is straight, so this is containment.
bool on_joint_face(const Vec2& p, const Vec2& q, const std::vector<geometry::Segment>& faces, double tol) {
  const double tol2 = tol * tol;
  for (const auto& f : faces) {
    if (geometry::distance2_to_segment(p, f.a, f.b) <= tol2 && geometry::distance2_to_segment(q, f.a, f.b) <= tol2)
      return true;
  }
  return false;
}

struct HalfEdge {
  Id lo, hi;      // vertex ids, lo < hi
  Id particle;
  int k;          // local edge: nodes[k] -> nodes[k + 1]
};

}  // namespace

Links make_links(const Particles& particles, const geometry::CutResult& cut) {
  const Id n = particles.size();
  // Every particle edge once per particle; sorting by the vertex pair puts the (at most
  // two) uses of a mesh edge next to each other: O(n log n) with no hash map.
  std::vector<HalfEdge> edges;
  edges.reserve(3 * static_cast<std::size_t>(n));
  for (Id i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const Id u = particles.nodes[i][k], v = particles.nodes[i][(k + 1) % 3];
      edges.push_back({std::min(u, v), std::max(u, v), i, k});
    }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.lo, x.hi, x.particle) < std::tie(y.lo, y.hi, y.particle);
  });

  // Candidate links as (a, b, local edge of a), then sorted by (a, b) for the stated order.
  std::vector<std::array<Id, 3>> found;
  for (std::size_t s = 0; s < edges.size();) {
    std::size_t t = s + 1;
    while (t < edges.size() && edges[t].lo == edges[s].lo && edges[t].hi == edges[s].hi) ++t;
    if (t - s == 2) {
      const HalfEdge &ea = edges[s], &eb = edges[s + 1];  // ea.particle < eb.particle
      const Id ia = ea.particle, ib = eb.particle;
      if (particles.block[ia] == particles.block[ib]) {
        const Vec2& p = particles.vertices[ea.lo];
        const Vec2& q = particles.vertices[ea.hi];
        // Tolerance relative to the edge so it scales with the model units.
        const double tol = 1e-9 * (q - p).norm();
        const auto& faces_a = cut.elements[particles.element[ia]].joint_faces;
        const auto& faces_b = cut.elements[particles.element[ib]].joint_faces;
        if (!on_joint_face(p, q, faces_a, tol) && !on_joint_face(p, q, faces_b, tol))
          found.push_back({ia, ib, ea.k});
      }
    }
    s = t;
  }
  std::sort(found.begin(), found.end());

  Links links;
  const std::size_t m = found.size();
  links.a.resize(m);
  links.b.resize(m);
  links.p.resize(m);
  links.q.resize(m);
  links.normal.resize(m);
  links.length.resize(m);
  links.state.assign(m, LinkState::Intact);
  links.failure_time.assign(m, 0.0);
  for (std::size_t l = 0; l < m; ++l) {
    const auto [ia, ib, k] = found[l];
    links.a[l] = ia;
    links.b[l] = ib;
    // Particle a is counter-clockwise, so along its edge nodes[k] -> nodes[k + 1] its
    // interior is on the left and (dy, -dx) points out of a, into b.
    const Vec2& p = particles.vertices[particles.nodes[ia][k]];
    const Vec2& q = particles.vertices[particles.nodes[ia][(k + 1) % 3]];
    const Vec2 d = q - p;
    const double len = d.norm();
    links.p[l] = p;
    links.q[l] = q;
    links.length[l] = len;
    links.normal[l] = Vec2(d.y(), -d.x()) / len;
  }

  // CSR particle -> links; links are visited in ascending order, so each list is too.
  links.link_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t l = 0; l < m; ++l) {
    ++links.link_start[links.a[l] + 1];
    ++links.link_start[links.b[l] + 1];
  }
  std::partial_sum(links.link_start.begin(), links.link_start.end(), links.link_start.begin());
  links.link_ids.resize(2 * m);
  std::vector<Id> next(links.link_start.begin(), links.link_start.end() - 1);
  for (Id l = 0; l < static_cast<Id>(m); ++l) {
    links.link_ids[next[links.a[l]]++] = l;
    links.link_ids[next[links.b[l]]++] = l;
  }
  return links;
}

double damage(const Links& links, Id i) {
  const Id begin = links.link_start[i], end = links.link_start[i + 1];
  if (end == begin) return 0.0;
  Id broken = 0;
  for (Id k = begin; k < end; ++k) broken += links.intact(links.link_ids[k]) ? 0 : 1;
  return static_cast<double>(broken) / (end - begin);
}

}  // namespace nmmkit::pnmm
