#pragma once
// Fracture topology (docs/design.md "PNMM"): which manifold elements and physical covers a set
// of broken links separates.
//
// * An element splits when its particles fall into several groups connected by intact
//   links between particles of that element (union-find over those links). Each group
//   becomes an element with the same mesh triangle (so the same weight functions) and,
//   at first, the same covers; the first group (the one holding the element's lowest
//   particle id) keeps the old element id, the others get new ids at the end.
// * A physical cover splits when the elements that use it (its patch's elements) fall
//   into several groups, two elements being connected when an intact link joins a
//   particle of one to a particle of the other. The group holding the cover's lowest
//   element id keeps the cover; each other group gets a new cover id (appended) that
//   its elements use in place of the old one. The caller copies the parent's
//   displacement, velocity and acceleration to the new cover, so the field does not jump.
//   A cover used by any element without particles (an NMM element: the patch straddles
//   the zone boundary) is never split: the crack stops at the PNMM zone's edge.
//
// The update visits only the elements holding a particle of a newly broken link and the
// covers of those elements (and of their children): its cost grows with the number of
// broken links and the size of the patches they touch, not with the model.
#include <array>
#include <vector>

#include "geometry/types.hpp"
#include "pnmm/links.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {

/// The element / cover structure that fracture changes. Element ids index every vector;
/// elements without particles (NMM) have an empty particle list.
struct Topology {
  std::vector<std::array<Id, 3>> element_covers;  // physical cover per triangle node 0..2
  std::vector<Id> element_triangle;              // mesh triangle (weights) of the element
  std::vector<std::vector<Id>> element_particles;  // particle ids, ascending
  std::vector<std::vector<Id>> cover_elements;     // element ids using the cover, ascending
  std::vector<Id> cover_node;                      // mesh node of the cover's patch

  Id n_elements() const { return static_cast<Id>(element_covers.size()); }
  Id n_covers() const { return static_cast<Id>(cover_elements.size()); }
};

/// Topology of a model before any fracture: element covers and triangles from the cut,
/// particle lists from particles.element.
Topology make_topology(const geometry::CutResult& cut, const Particles& particles);

struct TopologyChange {
  struct NewElement { Id element, parent; };
  struct NewCover { Id cover, parent; };
  std::vector<NewElement> new_elements;   // in creation order
  std::vector<NewCover> new_covers;       // in creation order
  std::vector<Id> changed_elements;       // elements whose covers or particles changed (incl. new), ascending
  bool empty() const { return new_elements.empty() && new_covers.empty(); }
};

/// Updates `topo` and particles.element after the links `broken` (ids, newly broken;
/// links.state already set) and reports what changed. Splits elements first, then the
/// covers of the touched elements. particles.element_start is left as it was: a new
/// element holds no contiguous particle range, so topo.element_particles is the list to
/// use once anything has split.
TopologyChange update_topology(Topology& topo, Particles& particles, const Links& links,
                               const std::vector<Id>& broken);

/// Block ids by connectivity over intact links (a union-find over all links), written to
/// particles.block: fragments separated by cracks become separate blocks. Labels are
/// 0..k-1 in the order of each block's lowest particle id. Returns k. Cost
/// O(particles + links).
Id relabel_blocks(Particles& particles, const Links& links);

}  // namespace nmmkit::pnmm
