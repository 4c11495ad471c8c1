#include "coupling/fine_links.hpp"

#include "pnmm/strength.hpp"

namespace nmmkit::coupling {

void FineLinks::select(const Model& m, const std::vector<Id>& elements) {
  const PnmmState& z = m.pnmm;
  const auto np = static_cast<size_t>(z.particles.size());
  elements_.clear();
  particles_.clear();
  links_.clear();
  in_.assign(np, 0);
  if (stress_.size() < np) stress_.resize(np), strain_.resize(np), rate_.resize(np);
  const auto& topo = z.topology;
  for (Id e : elements) {
    if (e >= topo.n_elements() || topo.element_particles[e].empty()) continue;
    elements_.push_back(e);
    for (Id p : topo.element_particles[e]) in_[p] = 1, particles_.push_back(p);
  }
  if (particles_.empty()) return;
  const auto& L = z.links;
  for (Id l = 0; l < L.size(); ++l)
    if (L.intact(l) && (in_[L.a[l]] || in_[L.b[l]])) links_.push_back(l);
}

bool FineLinks::any_fails(const Model& m, const Eigen::VectorXd& d_total, double dt) {
  if (links_.empty()) return false;
  const PnmmState& z = m.pnmm;
  for (Id e : elements_) {
    const Eigen::Vector3d eps = m.space->strain(e, d_total);
    for (Id p : z.topology.element_particles[e]) {  // as update_particles
      const Eigen::Vector3d de = eps - z.strain[p];
      stress_[p] = z.stress[p] + z.D[p] * de;
      strain_[p] = eps;
      rate_[p] = de / dt;
    }
  }
  const auto& L = z.links;
  for (Id l : links_) {
    const Id a = L.a[l], b = L.b[l];
    const Eigen::Vector3d sigma = 0.5 * ((in_[a] ? stress_[a] : z.stress[a]) + (in_[b] ? stress_[b] : z.stress[b]));
    if (!pnmm::may_fail(sigma, L.normal[l], z.link_strength[l])) continue;
    const Eigen::Vector3d rate =
        0.5 * ((in_[a] ? rate_[a] : z.strain_rate[a]) + (in_[b] ? rate_[b] : z.strain_rate[b]));
    if (pnmm::check_link(sigma, rate, L.normal[l], z.link_strength[l]).mode != pnmm::LinkState::Intact) return true;
  }
  return false;
}

void FineLinks::commit(Model& m) const {
  PnmmState& z = m.pnmm;
  for (Id p : particles_) {
    z.stress[p] = stress_[p];
    z.strain[p] = strain_[p];
    z.strain_rate[p] = rate_[p];
  }
}

}  // namespace nmmkit::coupling
