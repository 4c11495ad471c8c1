#include "coupling/divergence_guard.hpp"

#include <cmath>
#include <limits>

namespace nmmkit::coupling {

std::optional<DivergenceGuard::Runaway> DivergenceGuard::check(const Model& m) {
  if (limit_ < 0) {
    double cp = 0;
    for (const Material* mat : m.element_material)
      if (mat) cp = std::max(cp, p_wave_speed(*mat, m.scene->plane));
    limit_ = cp > 0 ? kRunaway * cp : std::numeric_limits<double>::infinity();
  }
  // The velocity of the material: at the particle centroids of PNMM elements, at the
  // ring vertices of NMM ones. Cover values themselves are no velocities: a cover of a
  // small fragment whose node lies far outside it may take a large value that its
  // near-zero weight there cancels (seen in tests/pnmm_contact, split_on_wall). But the
  // weights are non-negative and sum to one in an element, so no material point is
  // faster than the fastest cover (|v| ≤ √2 max |v_i|): the O(n_dofs) test of the
  // covers settles the usual step.
  const Eigen::VectorXd& v = m.velocity;
  if (v.size() == 0 || (v.allFinite() && v.cwiseAbs().maxCoeff() <= limit_ / std::sqrt(2.0))) return std::nullopt;
  Runaway r;
  r.limit = limit_;
  auto take = [&](Id e, const Vec2& x) {
    const double a = m.space->displacement(e, x, v).norm();
    if (!(a <= r.speed)) r.speed = a, r.where = x;  // a NaN is taken and stays the worst
  };
  const auto& z = m.pnmm;
  for (Id e = 0; e < m.n_elements() && !std::isnan(r.speed); ++e) {
    if (m.element_method[e] == 1) {
      for (Id p : z.topology.element_particles[e]) take(e, z.particles.centroid[p]);
    } else if (e < static_cast<Id>(m.cut.elements.size())) {
      for (Id a : m.cut.elements[e].atoms)
        for (const Vec2& x : m.cut.atoms[a].ring) take(e, x);
    }
  }
  if (r.speed <= limit_) return std::nullopt;
  return r;
}

}  // namespace nmmkit::coupling
