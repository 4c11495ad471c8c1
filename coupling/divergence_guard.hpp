#pragma once
// Stops a dynamic stage whose solution diverges instead of stepping into overflow and
// NaN. No material point of a solid moves faster than its P-wave speed c_p: a spall
// fragment flies at about 2 σ / (ρ c_p), tens of m/s for rock, and even a particle
// struck by a rigid wall takes the wall's speed. A velocity above kRunaway c_p (the
// factor covers Weibull moduli above the mean) is a numerical blow-up, which from there
// grows by orders of magnitude per step.
#include <optional>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

class DivergenceGuard {
 public:
  static constexpr double kRunaway = 2;

  struct Runaway {
    double speed = 0;      // m/s (NaN when the velocities are not finite)
    Vec2 where{0, 0};      // the material point, m
    double limit = 0;      // kRunaway × the largest P-wave speed, m/s
  };
  /// The fastest material point when it moves faster than the limit, else nothing.
  /// O(n_dofs) in the usual step (no cover is fast enough to matter).
  std::optional<Runaway> check(const Model& m);

 private:
  double limit_ = -1;  // m/s; < 0: not yet computed
};

}  // namespace nmmkit::coupling
