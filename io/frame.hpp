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
};

}  // namespace nmmkit::io
