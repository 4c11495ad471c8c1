#include "pnmm/topology.hpp"

#include <algorithm>
#include <numeric>

#include "geometry/union_find.hpp"

namespace nmmkit::pnmm {

namespace {

using geometry::UnionFind;

/// Index of x in the ascending list v, or -1.
Id index_in(const std::vector<Id>& v, Id x) {
  const auto it = std::lower_bound(v.begin(), v.end(), x);
  return it != v.end() && *it == x ? static_cast<Id>(it - v.begin()) : -1;
}

void sort_unique(std::vector<Id>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

/// Splits element e into the groups of its particles connected by intact links inside e.
void split_element(Topology& topo, Particles& particles, const Links& links, Id e, TopologyChange& change) {
  const std::vector<Id> members = topo.element_particles[e];  // ascending; copied, e is rewritten
  const Id n = static_cast<Id>(members.size());
  UnionFind uf(n);
  for (Id li = 0; li < n; ++li) {
    const Id i = members[li];
    for (Id k = links.link_start[i]; k < links.link_start[i + 1]; ++k) {
      const Id l = links.link_ids[k];
      if (!links.intact(l)) continue;
      const Id j = links.other(l, i);
      if (j < i || particles.element[j] != e) continue;  // each link once, inside e only
      uf.unite(li, index_in(members, j));
    }
  }
  std::vector<Id> group;
  const Id k = uf.label(group);
  if (k < 2) return;
  // Group 0 holds the lowest particle id and keeps e; the others become new elements.
  std::vector<std::vector<Id>> lists(k);
  for (Id li = 0; li < n; ++li) lists[group[li]].push_back(members[li]);  // ascending
  topo.element_particles[e] = std::move(lists[0]);
  change.changed_elements.push_back(e);
  for (Id g = 1; g < k; ++g) {
    const Id ne = topo.n_elements();
    topo.element_covers.push_back(topo.element_covers[e]);
    topo.element_triangle.push_back(topo.element_triangle[e]);
    for (Id i : lists[g]) particles.element[i] = ne;
    topo.element_particles.push_back(std::move(lists[g]));
    // ne is the largest element id, so appending keeps cover_elements ascending.
    for (Id c : topo.element_covers[ne]) topo.cover_elements[c].push_back(ne);
    change.new_elements.push_back({ne, e});
    change.changed_elements.push_back(ne);
  }
}

/// Splits cover c into the groups of its elements connected by intact links.
void split_cover(Topology& topo, const Particles& particles, const Links& links, Id c, TopologyChange& change) {
  const std::vector<Id> elements = topo.cover_elements[c];  // ascending; copied, c is rewritten
  // An element without particles (NMM) pins the cover: the crack stops at the zone edge.
  for (Id e : elements)
    if (topo.element_particles[e].empty()) return;
  const Id n = static_cast<Id>(elements.size());
  UnionFind uf(n);
  for (Id le = 0; le < n; ++le) {
    const Id e = elements[le];
    for (Id i : topo.element_particles[e]) {
      for (Id k = links.link_start[i]; k < links.link_start[i + 1]; ++k) {
        const Id l = links.link_ids[k];
        if (!links.intact(l)) continue;
        const Id f = particles.element[links.other(l, i)];
        if (f <= e) continue;  // inside e, or seen from f's side
        const Id lf = index_in(elements, f);
        if (lf >= 0) uf.unite(le, lf);
      }
    }
  }
  std::vector<Id> group;
  const Id k = uf.label(group);
  if (k < 2) return;
  // Group 0 holds the lowest element id and keeps c.
  std::vector<std::vector<Id>> lists(k);
  for (Id le = 0; le < n; ++le) lists[group[le]].push_back(elements[le]);
  topo.cover_elements[c] = std::move(lists[0]);
  for (Id g = 1; g < k; ++g) {
    const Id nc = topo.n_covers();
    for (Id e : lists[g]) {
      // Each element uses a cover at most once (its three covers belong to three nodes).
      for (Id& ec : topo.element_covers[e])
        if (ec == c) ec = nc;
      change.changed_elements.push_back(e);
    }
    topo.cover_elements.push_back(std::move(lists[g]));
    topo.cover_node.push_back(topo.cover_node[c]);
    change.new_covers.push_back({nc, c});
  }
}

}  // namespace

Topology make_topology(const geometry::CutResult& cut, const Particles& particles) {
  const Id n_elements = static_cast<Id>(cut.elements.size());
  Topology topo;
  topo.element_covers.resize(n_elements);
  topo.element_triangle.resize(n_elements);
  topo.element_particles.resize(n_elements);
  topo.cover_elements.resize(cut.covers.size());
  topo.cover_node.resize(cut.covers.size());
  for (std::size_t c = 0; c < cut.covers.size(); ++c) topo.cover_node[c] = cut.covers[c].node;
  for (Id e = 0; e < n_elements; ++e) {
    topo.element_covers[e] = cut.elements[e].covers;
    topo.element_triangle[e] = cut.elements[e].triangle;
    for (Id c : cut.elements[e].covers) topo.cover_elements[c].push_back(e);  // e ascending
  }
  for (Id i = 0; i < particles.size(); ++i) topo.element_particles[particles.element[i]].push_back(i);
  return topo;
}

TopologyChange update_topology(Topology& topo, Particles& particles, const Links& links,
                               const std::vector<Id>& broken) {
  TopologyChange change;
  std::vector<Id> touched;
  touched.reserve(2 * broken.size());
  for (Id l : broken) {
    touched.push_back(particles.element[links.a[l]]);
    touched.push_back(particles.element[links.b[l]]);
  }
  sort_unique(touched);

  const Id first_new_element = topo.n_elements();
  for (Id e : touched) split_element(topo, particles, links, e, change);

  // Covers of the touched elements and of their children.
  std::vector<Id> covers;
  for (Id e : touched)
    for (Id c : topo.element_covers[e]) covers.push_back(c);
  for (Id e = first_new_element; e < topo.n_elements(); ++e)
    for (Id c : topo.element_covers[e]) covers.push_back(c);
  sort_unique(covers);
  for (Id c : covers) split_cover(topo, particles, links, c, change);

  sort_unique(change.changed_elements);
  return change;
}

Id relabel_blocks(Particles& particles, const Links& links) {
  UnionFind uf(particles.size());
  for (Id l = 0; l < links.size(); ++l)
    if (links.intact(l)) uf.unite(links.a[l], links.b[l]);
  return uf.label(particles.block);
}

}  // namespace nmmkit::pnmm
