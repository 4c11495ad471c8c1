#pragma once
// Threads for the loops of a step (DESIGN.md "Performance principles": deterministic).
// Every parallel loop in nmmkit writes only to its own iteration's entries (an
// element's stress and force slots, a particle's stress, a link's flag) and sums across
// iterations, where it must, in a fixed order afterwards: results do not depend on the
// number of threads, bit for bit.
#include <omp.h>

namespace nmmkit {

/// Threads for the parallel loops from now on (n ≥ 1; default: all cores).
inline void set_threads(int n) { omp_set_num_threads(n < 1 ? 1 : n); }
inline int max_threads() { return omp_get_max_threads(); }

}  // namespace nmmkit
