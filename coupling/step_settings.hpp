#pragma once
// The settings a dynamic system matrix is made for (a Newmark K_eff, or the explicit
// scheme's A*): a held factor is reused while they are the same.
#include <algorithm>
#include <cmath>

#include "coupling/scene.hpp"

namespace nmmkit::coupling {

struct StepSettings {
  bool expl = false, lumped = false;
  double dt = 0, beta = 0, gamma = 0, alpha = 0, beta_r = 0;

  static StepSettings of(const Stage& s, double dt) {
    StepSettings e;
    e.expl = s.scheme == "explicit";
    e.lumped = e.expl || s.mass == "lumped";
    e.dt = dt;
    e.beta = e.expl ? 0 : s.beta;
    e.gamma = e.expl ? 0.5 : s.gamma;
    e.alpha = s.damping_alpha;
    e.beta_r = s.damping_beta;
    return e;
  }
  bool operator==(const StepSettings& o) const {
    return expl == o.expl && lumped == o.lumped && dt == o.dt && beta == o.beta && gamma == o.gamma &&
           alpha == o.alpha && beta_r == o.beta_r;
  }
  bool operator!=(const StepSettings& o) const { return !(*this == o); }
};

/// Steps of a stage: time / dt rounded up (a dt that does not divide the stage is made
/// slightly smaller so the stage ends exactly at its time).
inline long step_count(double time, double dt) {
  return std::max(1L, static_cast<long>(std::ceil(time / dt * (1 - 1e-12))));
}
inline long step_count(const Stage& s) { return step_count(s.time, s.dt); }

}  // namespace nmmkit::coupling
