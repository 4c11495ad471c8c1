#pragma once
// The size of the model a scene asks for, estimated before it is built: the cover mesh's
// triangles and the PNMM particles, from the size fields alone. The model build refuses
// a scene whose model cannot fit in this machine's memory before meshing it (a deck with
// cover.mesh{ size = 5e-4 } on the Kirsch example meshed for 105 s and ended in
// std::bad_alloc), and the fuzz harness skips large ones.
#include <limits>

#include "coupling/scene.hpp"

namespace nmmkit::coupling {

struct ModelSizeEstimate {
  double triangles = 0;  // cover-mesh triangles (about the elements)
  double particles = 0;  // PNMM particles
};

/// On a quadtree over the domain: a cell is split while h at its centre is below its
/// diagonal (h grows by at most 0.3 m per m, so a leaf's h is within 15 % of its
/// centre's), and a leaf inside the domain counts its area over that of an equilateral
/// triangle of edge h, times the pieces per such triangle: about 3 for the mesher's
/// triangles (longest edge at most h) and 6 for the particles, which also follow the
/// element edges. Measured (tests/extremes, ModelSizeEstimate...): 1.1–1.9 times the
/// elements built and 0.9–1.5 times the particles on the Kirsch, cavern, PNMM bar and
/// tunnel decks. Counting stops once past `limit`; a size field that is not positive
/// gives +inf.
ModelSizeEstimate estimate_model_size(const Scene& scene,
                                      double limit = std::numeric_limits<double>::infinity());

/// Throws InputError at the cover.mesh line (or the PNMM zone's, when the particles are
/// most of it) when even a low estimate of the model's memory, 1 KB per triangle and per
/// particle, exceeds this machine's physical memory. The runs measured here take 2–5 KB
/// per element (the tunnel example: 667 MB for 130k elements and 24k particles), and the
/// estimate is at most about 2 times the real count, so a model it refuses cannot fit.
void check_model_fits_memory(const Scene& scene);

}  // namespace nmmkit::coupling
