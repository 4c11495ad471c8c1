#include "coupling/element_forces.hpp"

#include "nmm/element_integrals.hpp"

namespace nmmkit::coupling {

void ElementForces::setup(const Model& m) {
  const Id ne = m.n_elements();
  dofs_.resize(ne);
  pack_.resize(ne);
  D_.clear();
  for (Id e = 0; e < ne; ++e) {
    dofs_[e] = m.space->dofs(e);
    Pack& p = pack_[e];
    const auto& g = m.space->weight_gradients(e);
    for (int k = 0; k < 3; ++k) p.g[2 * k] = g(k, 0), p.g[2 * k + 1] = g(k, 1);
    p.tA = m.scene->thickness * m.space->area(e);
    p.d = -1;
    // NMM elements share the few distinct material matrices; a PNMM element has its
    // own particle mean D̄ (Weibull makes each different), so no search for those.
    if (m.element_method[e] == 0)
      for (size_t i = 0; i < D_.size() && p.d < 0; ++i)
        if (D_[i] == m.element_D[e]) p.d = static_cast<int>(i);
    if (p.d < 0) {
      p.d = static_cast<int>(D_.size());
      D_.push_back(m.element_D[e]);
    }
  }
}

void ElementForces::apply_increment(Model& m, const Eigen::VectorXd& dd, Eigen::VectorXd& f_int) const {
  m.displacement += dd;
  f_int.setZero();
  const double* x = dd.data();
  double* f = f_int.data();
  for (size_t e = 0; e < pack_.size(); ++e) {
    const Pack& p = pack_[e];
    const Id* dofs = dofs_[e].data();
    double exx = 0, eyy = 0, gxy = 0;
    for (int k = 0; k < 3; ++k) {
      const double u = x[dofs[2 * k]], v = x[dofs[2 * k + 1]];
      exx += p.g[2 * k] * u;
      eyy += p.g[2 * k + 1] * v;
      gxy += p.g[2 * k + 1] * u + p.g[2 * k] * v;
    }
    Eigen::Vector3d& sigma = m.stress[e];
    sigma += D_[p.d] * Eigen::Vector3d(exx, eyy, gxy);
    const double sxx = p.tA * sigma[0], syy = p.tA * sigma[1], sxy = p.tA * sigma[2];
    for (int k = 0; k < 3; ++k) {
      const double gx = p.g[2 * k], gy = p.g[2 * k + 1];
      f[dofs[2 * k]] += gx * sxx + gy * sxy;
      f[dofs[2 * k + 1]] += gy * syy + gx * sxy;
    }
  }
}

void ElementForces::internal_force(const Model& m, Eigen::VectorXd& f_int) const {
  const double thick = m.scene->thickness;
  f_int.setZero();
  for (size_t e = 0; e < pack_.size(); ++e)
    nmm::scatter_add(f_int, dofs_[e], -nmm::initial_stress_force(*m.space, static_cast<Id>(e), m.stress[e], thick));
}

}  // namespace nmmkit::coupling
