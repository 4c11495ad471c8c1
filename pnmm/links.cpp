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

double Links::broken_length() const {
  double sum = 0;
  for (Id l = 0; l < size(); ++l)
    if (!intact(l)) sum += length[l];
  return sum;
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

/// Candidate links among the particles `ids` as (a, b, local edge of a), sorted: every
/// edge two of them share, with the same block(particle) and no joint face of either
/// particle's element on it. Pairs whose larger particle id is below `min_new` are left
/// out (links that exist already).
template <class BlockOf>
std::vector<std::array<Id, 3>> find_pairs(const Particles& particles, const geometry::CutResult& cut,
                                          const std::vector<Id>& ids, Id min_new, const BlockOf& block) {
  // Every particle edge once per particle; sorting by the vertex pair puts the (at most
  // two) uses of a mesh edge next to each other: O(n log n) with no hash map.
  std::vector<HalfEdge> edges;
  edges.reserve(3 * ids.size());
  for (Id i : ids)
    for (int k = 0; k < 3; ++k) {
      const Id u = particles.nodes[i][k], v = particles.nodes[i][(k + 1) % 3];
      edges.push_back({std::min(u, v), std::max(u, v), i, k});
    }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.lo, x.hi, x.particle) < std::tie(y.lo, y.hi, y.particle);
  });
  std::vector<std::array<Id, 3>> found;
  for (std::size_t s = 0; s < edges.size();) {
    std::size_t t = s + 1;
    while (t < edges.size() && edges[t].lo == edges[s].lo && edges[t].hi == edges[s].hi) ++t;
    if (t - s == 2) {
      const HalfEdge &ea = edges[s], &eb = edges[s + 1];  // ea.particle < eb.particle
      const Id ia = ea.particle, ib = eb.particle;
      const Id el_a = particles.element[ia], el_b = particles.element[ib];
      if (ib >= min_new && block(ia) == block(ib)) {
        const Vec2& p = particles.vertices[ea.lo];
        const Vec2& q = particles.vertices[ea.hi];
        // Tolerance relative to the edge so it scales with the model units.
        const double tol = 1e-9 * (q - p).norm();
        if (!on_joint_face(p, q, cut.elements[el_a].joint_faces, tol) &&
            !on_joint_face(p, q, cut.elements[el_b].joint_faces, tol))
          found.push_back({ia, ib, ea.k});
      }
    }
    s = t;
  }
  std::sort(found.begin(), found.end());
  return found;
}

/// Appends the links `found` (from find_pairs) with their facets, intact.
void add_links(Links& links, const Particles& particles, const std::vector<std::array<Id, 3>>& found) {
  for (const auto& [ia, ib, k] : found) {
    links.a.push_back(ia);
    links.b.push_back(ib);
    // Particle a is counter-clockwise, so along its edge nodes[k] -> nodes[k + 1] its
    // interior is on the left and (dy, -dx) points out of a, into b.
    const Vec2& p = particles.vertices[particles.nodes[ia][k]];
    const Vec2& q = particles.vertices[particles.nodes[ia][(k + 1) % 3]];
    const Vec2 d = q - p;
    const double len = d.norm();
    links.p.push_back(p);
    links.q.push_back(q);
    links.length.push_back(len);
    links.normal.push_back(Vec2(d.y(), -d.x()) / len);
    links.state.push_back(LinkState::Intact);
    links.failure_time.push_back(0.0);
  }
}

/// The CSR particle -> links for n particles; links are visited in ascending order, so
/// each list is too.
void index_links(Links& links, Id n) {
  const Id m = links.size();
  links.link_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Id l = 0; l < m; ++l) {
    ++links.link_start[links.a[l] + 1];
    ++links.link_start[links.b[l] + 1];
  }
  std::partial_sum(links.link_start.begin(), links.link_start.end(), links.link_start.begin());
  links.link_ids.resize(2 * static_cast<std::size_t>(m));
  std::vector<Id> next(links.link_start.begin(), links.link_start.end() - 1);
  for (Id l = 0; l < m; ++l) {
    links.link_ids[next[links.a[l]]++] = l;
    links.link_ids[next[links.b[l]]++] = l;
  }
}

}  // namespace

Links make_links(const Particles& particles, const geometry::CutResult& cut) {
  std::vector<Id> all(static_cast<std::size_t>(particles.size()));
  std::iota(all.begin(), all.end(), Id{0});
  Links links;
  add_links(links, particles, find_pairs(particles, cut, all, 0, [&](Id i) { return particles.block[i]; }));
  index_links(links, particles.size());
  return links;
}

Id append_links(Links& links, const Particles& particles, const geometry::CutResult& cut, Id first_new,
                const std::vector<Id>& neighbours) {
  std::vector<Id> ids = neighbours;
  for (Id i = first_new; i < particles.size(); ++i) ids.push_back(i);
  const Id before = links.size();
  // Blocks as they were before fracture: Particles::block is relabelled by connectivity
  // once links break, and make_particles set it from cut.element_block.
  auto block = [&](Id i) { return cut.element_block.empty() ? Id{0} : cut.element_block[particles.element[i]]; };
  add_links(links, particles, find_pairs(particles, cut, ids, first_new, block));
  index_links(links, particles.size());
  return links.size() - before;
}

double damage(const Links& links, Id i) {
  const Id begin = links.link_start[i], end = links.link_start[i + 1];
  if (end == begin) return 0.0;
  Id broken = 0;
  for (Id k = begin; k < end; ++k) broken += links.intact(links.link_ids[k]) ? 0 : 1;
  return static_cast<double>(broken) / (end - begin);
}

}  // namespace nmmkit::pnmm
