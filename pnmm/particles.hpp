#pragma once
// PNMM particles (docs/design.md "PNMM"): the triangles of the particle mesh of a PNMM zone
// (geometry/particle_mesh.hpp). A particle is an integration point of its manifold
// element: centroid x_p, weight A_p (its area). Structure of arrays with integer handles:
// particle p is index p into every array, no per-particle heap object.
#include <array>
#include <functional>
#include <vector>

#include "geometry/cut.hpp"
#include "geometry/particle_mesh.hpp"

namespace nmmkit::pnmm {

struct Particles {
  std::vector<Vec2> centroid;            // m
  std::vector<double> area, radius;      // m², m; radius = sqrt(area / π)
  std::vector<Id> element, material, block;
  std::vector<std::array<Id, 3>> nodes;  // counter-clockwise ids into `vertices`
  std::vector<Vec2> vertices;            // the particle mesh nodes (m)
  /// Particles are sorted by element: those of element e are
  /// [element_start[e], element_start[e + 1]); size n_elements + 1 of the cut, so an
  /// element outside the zone has an empty range.
  std::vector<Id> element_start;

  Id size() const { return static_cast<Id>(centroid.size()); }
  Id begin(Id e) const { return element_start[e]; }
  Id end(Id e) const { return element_start[e + 1]; }
};

/// Material id at a point (material.assign); an empty function gives material 0.
using MaterialAt = std::function<Id(const Vec2&)>;

/// Particles of `mesh` (a mesh_elements result of `cut`), sorted by element (stable, so
/// the mesh order is kept inside an element). Block from cut.element_block, material
/// from material_at(centroid). Throws std::invalid_argument for a degenerate or
/// clockwise triangle or an element id out of range.
Particles make_particles(const geometry::ParticleMesh& mesh, const geometry::CutResult& cut,
                         const MaterialAt& material_at = {});

}  // namespace nmmkit::pnmm
