#pragma once
// Threads for the loops of a step (docs/design.md "Performance principles": deterministic).
// Every parallel loop in nmmkit writes only to its own iteration's entries (an
// element's stress and force slots, a particle's stress, a link's flag) and sums across
// iterations, where it must, in a fixed order afterwards: results do not depend on the
// number of threads, bit for bit.
#include <omp.h>

namespace nmmkit {

namespace detail {
inline long parallel_min = 2048;
}  // namespace detail

/// Loops shorter than this run on one thread (parallel_for below): starting and joining
/// a parallel region costs microseconds, and tens of microseconds to milliseconds while
/// another process holds a core, more than a short loop's work. Measured: a 256-element bar, 52k explicit steps,
/// 0.79 s on one thread and 20.7 s on two next to a busy process, 0.76 s with this
/// threshold. The results do not depend on it.
inline long parallel_min() { return detail::parallel_min; }
/// Tests set 1, so that their small models run every loop on all the threads too.
inline void set_parallel_min(long n) { detail::parallel_min = n < 1 ? 1 : n; }

/// body(i) for i in [0, n): on all threads where n ≥ parallel_min() and more than one
/// thread is set, else in a plain loop. (An OpenMP region whose `if` clause is false
/// still starts a team of one in libgomp, futex calls included: 4 % of
/// examples/brazilian_disc's adaptive run on one thread, whose loops run 18 700 sub-steps
/// of 2 300 elements.) Each body(i) writes only its own entries, so both ways give the
/// same bits.
template <class Index, class Body>
inline void parallel_for(Index n, Body&& body) {
  if (n >= parallel_min() && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) body(i);
    return;
  }
  for (Index i = 0; i < n; ++i) body(i);
}

/// Threads for the parallel loops from now on (n ≥ 1; default: all cores).
inline void set_threads(int n) { omp_set_num_threads(n < 1 ? 1 : n); }
inline int max_threads() { return omp_get_max_threads(); }

}  // namespace nmmkit
