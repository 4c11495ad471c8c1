#pragma once
// The particle mesh of a PNMM zone (docs/design.md "PNMM"): one constrained Delaunay mesh of
// the selected manifold elements whose constraints are all their atom boundaries
// (mesh-edge pieces, joint pieces, domain boundary) plus their joint faces (so a joint
// that ends inside an element is followed by particle edges up to its tip), refined to
// the particle size.
//
// All elements are meshed together, not one by one: Delaunay refinement splits
// encroached constrained edges, so separate meshes would not conform along the element
// boundaries. Since every atom boundary is a constraint, each triangle lies in exactly
// one atom and so in exactly one element, and neighbouring elements share particle
// nodes along their common boundary.
#include <array>
#include <vector>

#include "geometry/cut.hpp"
#include "geometry/mesh.hpp"

namespace nmmkit::geometry {

struct ParticleMesh {
  std::vector<Vec2> nodes;                     // shared by all triangles
  std::vector<std::array<Id, 3>> triangles;   // counter-clockwise node ids
  std::vector<Id> element;                     // manifold element of each triangle
};

/// Meshes the manifold elements `elements` of `cut` (ids into cut.elements, each at most
/// once) with triangles whose longest edge is at most about `particle_size` (m) and no
/// angle below about 20 degrees (except where the input has smaller angles). Throws
/// InputError for a non-positive or non-finite particle size or an element id out of
/// range. An empty selection gives an empty mesh.
ParticleMesh mesh_elements(const CutResult& cut, const std::vector<Id>& elements,
                           double particle_size);

/// The same with a size field: triangles whose longest edge is at most about
/// particle_size(centroid) (m), one mesh for all elements, so it conforms where the size
/// changes (zones of different particle sizes, grading). Throws InputError where the
/// field is not positive and finite.
ParticleMesh mesh_elements(const CutResult& cut, const std::vector<Id>& elements, const SizeField& particle_size);

}  // namespace nmmkit::geometry
