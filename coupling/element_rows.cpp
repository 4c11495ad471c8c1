#include "coupling/element_rows.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "nmm/element_integrals.hpp"
#include "pnmm/particle_integrals.hpp"

namespace nmmkit::coupling {

void ElementRows::clear() {
  rows_.clear();
  values_.clear();
  sums_.resize(0);
  mass_.resize(0);
  version_.clear();  // counter_ goes on: a cache's stamps never match a column made anew
}

void ElementRows::update(const Model& m, ElementForces& ef) {
  const Id n = m.n_dofs();
  const auto old_n = static_cast<Id>(rows_.size());
  const std::vector<ElementForces::Change> changes = ef.take_changes();
  rows_.resize(static_cast<size_t>(n));
  values_.resize(static_cast<size_t>(n));
  sums_.conservativeResize(n);
  mass_.conservativeResize(n);
  version_.resize(static_cast<size_t>(n), 0);
  acc_.resize(static_cast<size_t>(n), 0.0);
  mark_.resize(static_cast<size_t>(n), 0);
  // Columns to compute: the new dofs, and every dof an element that changed had or has.
  std::vector<char> dirty(static_cast<size_t>(n), 0);
  for (Id j = old_n; j < n; ++j) dirty[j] = 1;
  if (old_n > 0)
    for (const auto& c : changes)
      for (const std::array<Id, 6>& dofs : {c.old_dofs, ef.dofs(c.element)})
        for (Id d : dofs)
          if (d >= 0) dirty[d] = 1;
  for (Id j = 0; j < n; ++j)
    if (dirty[j]) compute_column(m, ef, j);
}

void ElementRows::compute_column(const Model& m, const ElementForces& ef, Id j) {
  const double thick = m.scene->thickness;
  const auto& z = m.pnmm;
  touched_.clear();
  double mass = 0;
  for (const int* q = ef.slots_begin(j); q != ef.slots_end(j); ++q) {
    const Id e = *q / 6;
    const int jl = *q % 6;
    // m_j += m^e(jl), elements in order: ensure_lumped_mass's scatter.
    mass += m.element_method[e] == 1
                ? pnmm::particle_lumped_mass(*m.space, e, z.topology.element_particles[e], z.particles, z.rho, thick)[jl]
                : nmm::lumped_mass(*m.space, e, m.element_material[e]->rho, thick)[jl];
    // K_ij += K^e(i, jl), elements in order: the assembler's sum for each entry.
    const nmm::Matrix6d Ke = nmm::stiffness(*m.space, e, m.element_D[e], thick);
    const auto& dofs = ef.dofs(e);
    for (int i = 0; i < 6; ++i) {
      const Id r = dofs[i];
      if (r < 0) continue;
      if (!mark_[r]) mark_[r] = 1, touched_.push_back(static_cast<int>(r));
      acc_[r] += Ke(i, jl);
    }
  }
  std::sort(touched_.begin(), touched_.end());
  auto& rows = rows_[j];
  auto& values = values_[j];
  rows.assign(touched_.begin(), touched_.end());
  values.resize(rows.size());
  double s = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const int r = rows[k];
    values[k] = acc_[r];
    s += std::abs(acc_[r]);
    acc_[r] = 0;
    mark_[r] = 0;
  }
  sums_[j] = s;
  mass_[j] = mass;
  version_[j] = ++counter_;
}

FrequencyBound ElementRows::gershgorin(const Eigen::VectorXd& m, MassPowers& cache) const {
  const auto n = static_cast<Eigen::Index>(rows_.size());
  cache.ratio.conservativeResize(n, 5);
  cache.stamp.resize(static_cast<size_t>(n), 0);
  // Columns to sum again: changed ones, and those with a row whose mass changed (column
  // r holds row j exactly when column j holds row r).
  std::vector<char> again(static_cast<size_t>(n), 0);
  for (const Eigen::Index i : refresh_mass_powers(cache, m)) {
    again[i] = 1;
    for (int j : rows_[i]) again[j] = 1;
  }
  std::array<double, 5> worst{};
  std::array<Id, 5> worst_dof{};
  for (Eigen::Index j = 0; j < n; ++j) {
    if (again[j] || cache.stamp[j] != version_[j]) {
      std::array<double, 5> s{};
      const auto& rows = rows_[j];
      const auto& values = values_[j];
      for (size_t k = 0; k < rows.size(); ++k) {
        const double a = std::abs(values[k]);
        for (int p = 0; p < 5; ++p) s[p] += a * cache.pow(rows[k], p);
      }
      for (int p = 0; p < 5; ++p) cache.ratio(j, p) = s[p] / (m[j] * cache.pow(j, p));
      cache.stamp[j] = version_[j];
    }
    for (int p = 0; p < 5; ++p)
      if (cache.ratio(j, p) > worst[p]) worst[p] = cache.ratio(j, p), worst_dof[p] = static_cast<Id>(j);
  }
  return least_bound(worst, worst_dof);
}

}  // namespace nmmkit::coupling
