#include "coupling/element_forces.hpp"

#include <algorithm>
#include <functional>

#include "common/parallel.hpp"
#include "coupling/damping_onset.hpp"

namespace nmmkit::coupling {

void ElementForces::setup(const Model& m) {
  const Id ne = m.n_elements();
  const auto old_ne = static_cast<Id>(tracking_ ? pack_.size() : 0);
  if (tracking_) old_pack_.swap(pack_), old_dofs_.swap(dofs_), old_D_.swap(D_);
  dofs_.resize(ne);
  pack_.resize(ne);
  damped_mark_.resize(ne);
  D_.clear();
  nmm_d_.clear();
  for (Id e = 0; e < ne; ++e) {
    pack_element(m, e);
    if (tracking_) track(e, e < old_ne ? &old_pack_[e] : nullptr, e < old_ne ? &old_dofs_[e] : nullptr, old_D_);
  }
  index_slots(m);
}

void ElementForces::update(const Model& m, const std::vector<Id>& changed) {
  const Id ne = m.n_elements();
  // Replaced elements leave their D̄ in D_: remade from scratch once they are as many as
  // the elements (a long fracture run's events would otherwise grow it without bound).
  if (pack_.empty() || ne < static_cast<Id>(pack_.size()) || D_.size() + changed.size() > 2 * static_cast<size_t>(ne) + 64)
    return setup(m);
  const auto old_ne = static_cast<Id>(pack_.size());
  // Every new element must be listed (they have no packing yet).
  if (std::count_if(changed.begin(), changed.end(), [&](Id e) { return e >= old_ne; }) != ne - old_ne)
    return setup(m);
  dofs_.resize(ne);
  pack_.resize(ne);
  damped_mark_.resize(ne);
  std::vector<std::array<Id, 6>> dofs_before;
  dofs_before.reserve(changed.size());
  for (Id e : changed) {
    const bool existed = e < old_ne;
    const Pack before = existed ? pack_[e] : Pack{};
    std::array<Id, 6> old_dofs;
    old_dofs.fill(-1);
    if (existed) old_dofs = dofs_[e];
    dofs_before.push_back(old_dofs);
    const Eigen::Matrix3d D_before = existed ? D_[before.d] : Eigen::Matrix3d::Zero();
    pack_element(m, e);
    if (tracking_) {
      old_D_.assign(1, D_before);
      Pack q = before;
      q.d = 0;
      track(e, existed ? &q : nullptr, existed ? &old_dofs : nullptr, old_D_);
    }
  }
  if (!reindex_slots(m, changed, dofs_before)) return index_slots(m);
  index_damped(m);
}

bool ElementForces::reindex_slots(const Model& m, const std::vector<Id>& changed,
                                  const std::vector<std::array<Id, 6>>& dofs_before) {
  const Id n = m.n_dofs(), ne = m.n_elements();
  if (dof_begin_.empty() || static_cast<Id>(dof_begin_.size()) > n) return false;
  if (std::adjacent_find(changed.begin(), changed.end(), std::greater_equal<Id>()) != changed.end())
    return false;  // each element once, ascending
  for (size_t i = 0; i < changed.size(); ++i) {
    stale_elements_.push_back(changed[i]);
    for (Id d : dofs_before[i])
      if (d >= 0) stale_dofs_.push_back(d);
  }
  // Room: the arrays may grow to twice the live slots (and a margin) before index_slots
  // packs them again.
  const size_t limit = 2 * 6 * static_cast<size_t>(ne) + 4096;
  // New dofs: empty lists without room (the first slot moves them to the end).
  const auto top = static_cast<int>(dof_slots_.size());
  dof_begin_.resize(static_cast<size_t>(n), top);
  dof_end_.resize(static_cast<size_t>(n), top);
  dof_room_.resize(static_cast<size_t>(n), top);
  slot_position_.resize(6 * static_cast<size_t>(ne), -1);
  // 1. The changed elements' slots leave their old dofs' lists (the rest keep their order).
  for (size_t i = 0; i < changed.size(); ++i)
    for (int k = 0; k < 6; ++k) {
      const Id d = dofs_before[i][k];
      if (d < 0) continue;
      const int slot = 6 * static_cast<int>(changed[i]) + k;
      const int q = slot_position_[slot];
      for (int r = q; r + 1 < dof_end_[d]; ++r) {
        dof_slots_[r] = dof_slots_[r + 1];
        slot_force_[r] = slot_force_[r + 1];
        slot_position_[dof_slots_[r]] = r;
      }
      --dof_end_[d];
    }
  // 2. ... and join their new dofs' lists at their place in element order.
  for (Id e : changed)
    for (int k = 0; k < 6; ++k) {
      const Id d = dofs_[e][k];
      if (dof_end_[d] == dof_room_[d]) {
        // Full: the list moves to the end of the arrays with room for four more.
        const int len = dof_end_[d] - dof_begin_[d];
        const auto at = static_cast<int>(dof_slots_.size());
        if (static_cast<size_t>(at + len + 4) > limit) return false;
        dof_slots_.resize(static_cast<size_t>(at + len + 4), -1);
        slot_force_.resize(dof_slots_.size(), 0.0);
        for (int r = 0; r < len; ++r) {
          dof_slots_[at + r] = dof_slots_[dof_begin_[d] + r];
          slot_force_[at + r] = slot_force_[dof_begin_[d] + r];
          slot_position_[dof_slots_[at + r]] = at + r;
        }
        dof_begin_[d] = at, dof_end_[d] = at + len, dof_room_[d] = at + len + 4;
      }
      const int slot = 6 * static_cast<int>(e) + k;
      int q = dof_end_[d];
      for (; q > dof_begin_[d] && dof_slots_[q - 1] / 6 > e; --q) {
        dof_slots_[q] = dof_slots_[q - 1];
        slot_force_[q] = slot_force_[q - 1];
        slot_position_[dof_slots_[q]] = q;
      }
      dof_slots_[q] = slot;
      slot_force_[q] = 0.0;
      slot_position_[slot] = q;
      ++dof_end_[d];
    }
  return true;
}

void ElementForces::pack_element(const Model& m, Id e) {
  dofs_[e] = m.space->dofs(e);
  Pack& p = pack_[e];
  const auto& g = m.space->weight_gradients(e);
  for (int k = 0; k < 3; ++k) p.g[2 * k] = g(k, 0), p.g[2 * k + 1] = g(k, 1);
  p.tA = m.scene->thickness * m.space->area(e);
  p.d = -1;
  p.method = m.element_method[e];
  // Damped by the fracture damping: PNMM elements and those waiting in an adaptive zone
  // whose damping is on (coupling/damping_onset.hpp), the same rule for both so that a
  // conversion does not change the damping (coupling/adaptive.hpp: it changes nothing).
  const auto& on = m.pnmm.damped;
  damped_mark_[e] = dampable(m, e) && e < static_cast<Id>(on.size()) && on[e];
  // NMM elements share the few distinct material matrices; a PNMM element has its
  // own particle mean D̄ (Weibull makes each different), so no search for those.
  if (m.element_method[e] == 0)
    for (size_t i = 0; i < nmm_d_.size() && p.d < 0; ++i)
      if (D_[nmm_d_[i]] == m.element_D[e]) p.d = nmm_d_[i];
  if (p.d < 0) {
    p.d = static_cast<int>(D_.size());
    D_.push_back(m.element_D[e]);
    if (m.element_method[e] == 0) nmm_d_.push_back(p.d);
  }
}

void ElementForces::track(Id e, const Pack* before, const std::array<Id, 6>* dofs_before,
                          const std::vector<Eigen::Matrix3d>& D_before) {
  // K_e = t A Bᵀ D B: the same inputs, the same bits. The lumped mass follows the area (a
  // split element's particles), the method and the dofs too.
  const Pack& p = pack_[e];
  bool same = before && dofs_[e] == *dofs_before;
  if (same) {
    for (int k = 0; k < 6 && same; ++k) same = p.g[k] == before->g[k];
    same = same && p.tA == before->tA && p.method == before->method && D_[p.d] == D_before[before->d];
  }
  if (!same) {
    Change c{e, {-1, -1, -1, -1, -1, -1}};
    if (before) c.old_dofs = *dofs_before;
    changes_.push_back(c);
  }
}

void ElementForces::index_slots(const Model& m) {
  const Id ne = m.n_elements();
  // dof → slots, in element order (a counting sort), packed without room.
  const Id n = m.n_dofs();
  dof_begin_.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& dofs : dofs_)
    for (Id d : dofs) ++dof_begin_[static_cast<size_t>(d) + 1];
  for (Id d = 0; d < n; ++d) dof_begin_[d + 1] += dof_begin_[d];
  dof_end_.assign(dof_begin_.begin() + 1, dof_begin_.end());
  dof_room_ = dof_end_;
  dof_slots_.resize(6 * static_cast<size_t>(ne));
  fill_.assign(dof_begin_.begin(), dof_begin_.end() - 1);
  dof_begin_.pop_back();
  slot_position_.resize(6 * static_cast<size_t>(ne));
  for (Id e = 0; e < ne; ++e)
    for (int k = 0; k < 6; ++k) {
      const int q = fill_[dofs_[e][k]]++;
      dof_slots_[q] = 6 * e + k;
      slot_position_[6 * e + k] = q;
    }
  // Every pass writes its slots before it reads them: no zeroing needed.
  slot_force_.resize(6 * static_cast<size_t>(ne));
  all_stale_ = true;
  index_damped(m);
}

void ElementForces::damp(const std::vector<Id>& elements) {
  std::vector<Id> fresh, fresh_dofs;
  for (Id e : elements)
    if (!damped_mark_[e]) damped_mark_[e] = 1, fresh.push_back(e);
  if (fresh.empty()) return;
  for (Id e : fresh)
    for (Id d : dofs_[e])
      if (!damped_dof_mark_[d]) damped_dof_mark_[d] = 1, fresh_dofs.push_back(d);
  auto merge_in = [](std::vector<Id>& into, std::vector<Id>& more) {
    std::sort(more.begin(), more.end());
    const auto mid = static_cast<std::ptrdiff_t>(into.size());
    into.insert(into.end(), more.begin(), more.end());
    std::inplace_merge(into.begin(), into.begin() + mid, into.end());
  };
  merge_in(damped_, fresh);
  merge_in(damped_dofs_, fresh_dofs);
}

double ElementForces::damped_sum(Id d) const {
  const double* slots = slot_force_.data();
  double sum = 0;
  for (int q = dof_begin_[d]; q < dof_end_[d]; ++q)
    if (damped_mark_[static_cast<unsigned>(dof_slots_[q]) / 6u]) sum += slots[q];
  return sum;
}

void ElementForces::index_damped(const Model& m) {
  const Id ne = m.n_elements(), n = m.n_dofs();
  damped_.clear();
  damped_dof_mark_.assign(static_cast<size_t>(n), 0);
  for (Id e = 0; e < ne; ++e)
    if (damped_mark_[e]) {
      damped_.push_back(e);
      for (Id d : dofs_[e]) damped_dof_mark_[d] = 1;
    }
  damped_dofs_.clear();
  for (Id d = 0; d < n; ++d)
    if (damped_dof_mark_[d]) damped_dofs_.push_back(d);
}

inline void ElementForces::refresh_element(const Model& m, Id e) const {
  const Pack& p = pack_[e];
  const Eigen::Vector3d& sigma = m.stress[e];
  const double sxx = p.tA * sigma[0], syy = p.tA * sigma[1], sxy = p.tA * sigma[2];
  const int* at = slot_position_.data() + 6 * static_cast<size_t>(e);
  double* slots = slot_force_.data();
  for (int k = 0; k < 3; ++k) {
    const double gx = p.g[2 * k], gy = p.g[2 * k + 1];
    slots[at[2 * k]] = gx * sxx + gy * sxy;
    slots[at[2 * k + 1]] = gy * syy + gx * sxy;
  }
}

inline void ElementForces::element_pass(Model& m, Id e, const double* x) const {
  const Pack& p = pack_[e];
  const Id* dofs = dofs_[e].data();
  double exx = 0, eyy = 0, gxy = 0;
  for (int k = 0; k < 3; ++k) {
    const double u = x[dofs[2 * k]], v = x[dofs[2 * k + 1]];
    exx += p.g[2 * k] * u;
    eyy += p.g[2 * k + 1] * v;
    gxy += p.g[2 * k + 1] * u + p.g[2 * k] * v;
  }
  m.stress[e] += D_[p.d] * Eigen::Vector3d(exx, eyy, gxy);
  refresh_element(m, e);
}

void ElementForces::apply_increment(Model& m, const Eigen::VectorXd& dd, Eigen::VectorXd& f_int) const {
  m.displacement += dd;
  const double* x = dd.data();
  const auto ne = static_cast<Id>(pack_.size());
  parallel_for(ne, [&](Id e) { element_pass(m, e, x); });
  gather(1, f_int, false);
}

void ElementForces::apply_split_increment(Model& m, const Eigen::VectorXd& dd, const Eigen::VectorXd& dd_rest,
                                          const std::vector<char>& active, Eigen::VectorXd& f_int) const {
  m.displacement += dd;
  const double* x = dd.data();
  const double* x_rest = dd_rest.data();
  const auto ne = static_cast<Id>(pack_.size());
  parallel_for(ne, [&](Id e) { element_pass(m, e, active[e] ? x : x_rest); });
  gather(1, f_int, false);
}

void ElementForces::update_elements(Model& m, const Eigen::VectorXd& dd, const std::vector<Id>& elements) const {
  const double* x = dd.data();
  const auto ne = static_cast<long>(elements.size());
  parallel_for(ne, [&](long i) { element_pass(m, elements[i], x); });
}

void ElementForces::refresh_elements(const Model& m, const std::vector<Id>& elements) const {
  for (Id e : elements) refresh_element(m, e);
}

void ElementForces::gather_active(const std::vector<Id>& dofs, const std::vector<char>& active,
                                  Eigen::VectorXd& out) const {
  const double* slots = slot_force_.data();
  for (Id d : dofs) {
    double sum = 0;
    for (int q = dof_begin_[d]; q < dof_end_[d]; ++q)
      if (active[static_cast<unsigned>(dof_slots_[q]) / 6u]) sum += slots[q];
    out[d] = sum;
  }
}

void ElementForces::gather_dofs(const std::vector<Id>& dofs, Eigen::VectorXd& out) const {
  const double* slots = slot_force_.data();
  for (Id d : dofs) {
    double sum = 0;
    for (int q = dof_begin_[d]; q < dof_end_[d]; ++q) sum += slots[q];
    out[d] = sum;
  }
}

void ElementForces::gather(double scale, Eigen::VectorXd& out_vec, bool add) const {
  const double* slots = slot_force_.data();
  const auto n = static_cast<Id>(out_vec.size());
  double* out = out_vec.data();
  parallel_for(n, [&](Id d) {
    double sum = 0;
    for (int q = dof_begin_[d]; q < dof_end_[d]; ++q) sum += slots[q];
    out[d] = add ? out[d] + scale * sum : scale * sum;
  });
}

inline void ElementForces::viscous_pass(Id e, const double* x, double beta) const {
  const Pack& p = pack_[e];
  const int* at = slot_position_.data() + 6 * static_cast<size_t>(e);
  const Id* dofs = dofs_[e].data();
  double exx = 0, eyy = 0, gxy = 0;  // ε̇
  for (int k = 0; k < 3; ++k) {
    const double u = x[dofs[2 * k]], w = x[dofs[2 * k + 1]];
    exx += p.g[2 * k] * u;
    eyy += p.g[2 * k + 1] * w;
    gxy += p.g[2 * k + 1] * u + p.g[2 * k] * w;
  }
  const Eigen::Vector3d s = (beta * p.tA) * (D_[p.d] * Eigen::Vector3d(exx, eyy, gxy));
  double* slots = slot_force_.data();
  for (int k = 0; k < 3; ++k) {
    const double gx = p.g[2 * k], gy = p.g[2 * k + 1];
    slots[at[2 * k]] = gx * s[0] + gy * s[2];
    slots[at[2 * k + 1]] = gy * s[1] + gx * s[2];
  }
}

void ElementForces::subtract_pnmm_viscous_force(const Eigen::VectorXd& v, double beta, Eigen::VectorXd& R) const {
  const double* x = v.data();
  const auto nd = static_cast<Id>(damped_.size());
  parallel_for(nd, [&](Id i) { viscous_pass(damped_[i], x, beta); });
  // R_d −= Σ of d's damped slots, in element order (as gather: the same bits for any
  // thread count; the undamped elements' slots, left out, would add exact zeros).
  double* out = R.data();
  const auto n = static_cast<Id>(damped_dofs_.size());
  parallel_for(n, [&](Id i) {
    const Id d = damped_dofs_[i];
    out[d] -= damped_sum(d);
  });
}

void ElementForces::subtract_pnmm_viscous_force_on(const Eigen::VectorXd& v, double beta,
                                                   const std::vector<Id>& elements, const std::vector<Id>& dofs,
                                                   Eigen::VectorXd& R) const {
  const double* x = v.data();
  for (Id e : elements) viscous_pass(e, x, beta);
  for (Id d : dofs) R[d] -= damped_sum(d);
}

void ElementForces::internal_force(const Model& m, Eigen::VectorXd& f_int) {
  // The step's own kernel (slots from the stress, then the gather): the same force the
  // element pass gives, in a fraction of the generic integration's time (it took 4 % of
  // the default tunnel's run, once per fracture event).
  const auto ne = static_cast<Id>(pack_.size());
  parallel_for(ne, [&](Id e) { refresh_element(m, e); });
  gather(1, f_int, false);
  all_stale_ = false;
  stale_elements_.clear();
  stale_dofs_.clear();
}

void ElementForces::internal_force_after_update(const Model& m, Eigen::VectorXd& f_int) {
  if (all_stale_ || f_int.size() != m.n_dofs()) return internal_force(m, f_int);
  // The damped dofs are listed already (damped_dofs_); the rest of the updated elements'
  // dofs and the old ones are few, deduplicated with a mark. (Sorting every damped
  // element's dofs at each event was 9 % of tests/adaptive's converting bar.) Each dof's
  // sum is made as in the gather, so the order of the lists does not matter.
  for (Id e : stale_elements_) refresh_element(m, e);
  for (Id e : damped_) refresh_element(m, e);
  gather_dofs(damped_dofs_, f_int);
  dof_mark_.resize(static_cast<size_t>(m.n_dofs()), 0);
  std::vector<Id>& extra = stale_dofs_;  // the old dofs, then the updated elements' own
  for (Id e : stale_elements_) extra.insert(extra.end(), dofs_[e].begin(), dofs_[e].end());
  size_t kept = 0;
  for (Id d : extra) {
    const bool damped = static_cast<size_t>(d) < damped_dof_mark_.size() && damped_dof_mark_[d];
    if (damped || dof_mark_[d]) continue;
    dof_mark_[d] = 1;
    extra[kept++] = d;
  }
  extra.resize(kept);
  gather_dofs(extra, f_int);
  for (Id d : extra) dof_mark_[d] = 0;
  stale_elements_.clear();
  stale_dofs_.clear();
}

}  // namespace nmmkit::coupling
