#pragma once
// One output step of the elements as plain arrays: what the VTK writer needs, nothing
// of the model's internals.
#include <array>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::io {

struct ElementFrame {
  // Cells are polygons (one per atom); their vertices are not shared, because the
  // displacement field is discontinuous across joints and cracks.
  std::vector<Vec2> points;
  std::vector<Id> cell_offsets;  // cell c has points[cell_offsets[c] .. cell_offsets[c+1])
  // Per point.
  std::vector<Vec2> displacement;  // m
  std::vector<Vec2> velocity;      // m/s (zeros in a static stage)
  // Per cell: stress in Pa as XX YY ZZ XY (YZ = XZ = 0 in 2D).
  std::vector<std::array<double, 4>> stress;
  std::vector<Id> element_id, block_id, method;  // method: 0 = NMM, 1 = PNMM
  std::vector<std::array<Id, 3>> cover_ids;
  // With a zone.adaptive (else empty, not written): the model time (s) its element became
  // PNMM, -1 for one that did not convert (NMM, or PNMM from the start).
  std::vector<double> converted_at;
};

/// One output step of the PNMM particles: one triangle per particle (its own three
/// points, not shared, since cracks make the field discontinuous between particles).
struct ParticleFrame {
  std::vector<Vec2> points;          // 3 per particle, counter-clockwise
  std::vector<Vec2> displacement;    // per point, m
  std::vector<Vec2> velocity;        // per point, m/s
  // Per particle (cell).
  std::vector<std::array<double, 4>> stress;  // Pa: XX YY ZZ XY
  std::vector<double> damage;                 // fraction of the particle's links broken
  std::vector<double> tensile_strength;       // Pa (after Weibull scaling)
  std::vector<double> modulus;                // E, Pa (after Weibull scaling)
  std::vector<Id> particle_id, element_id, block_id, material_id;
};

/// One output step of the cracks: one line (two points) per broken link facet.
struct CrackFrame {
  std::vector<Vec2> points;        // 2 per crack segment (at the facet's current position)
  std::vector<Vec2> opening;       // per point: the displacement jump across the facet, m
  // Per segment (cell).
  std::vector<Id> mode;            // 1 = tension, 2 = shear
  std::vector<double> time;        // model time of failure, s
  std::vector<Id> link_id;
  // How far the crack's softening has gone (fracture_energy): δmax / δc of the cohesive
  // law, the larger of the facet's two points, 1 once free (nmm/cohesive_law.hpp); 1
  // for a brittle crack, 0 for a facet not yet separated (its element still whole).
  std::vector<double> softening;
};

}  // namespace nmmkit::io
