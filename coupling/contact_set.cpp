#include "coupling/contact_set.hpp"


#include <cmath>
#include <tuple>

#include "coupling/critical_step.hpp"
#include "coupling/fracture.hpp"
#include "coupling/pnmm_build.hpp"
#include "nmm/element_integrals.hpp"

namespace nmmkit::coupling {

double particle_mass(const Model& m, Id p) {
  return m.pnmm.rho[p] * m.pnmm.particles.area[p] * m.scene->thickness;
}

double element_mass(const Model& m, Id e) {
  return m.element_material[e]->rho * m.space->area(e) * m.scene->thickness;
}

ContactSet::ContactSet(const Model& m) {
  const double kn = particle_contact_kn(m);
  law_ = nmm::crack_law(kn, m.scene->contact.ks.value_or(kn), m.scene->contact.friction);
}

ContactSet::Found ContactSet::find(Model& m, const Eigen::VectorXd& d_total, double t) {
  refresh_blocks(m);
  const auto& z = m.pnmm;
  const double thick = m.scene->thickness;
  const double margin = 0.5 * z.particle_size;
  // Old states by key: wall contacts by (particle, wall, point), pairs by particles.
  using Key = std::tuple<Id, Id, double, double>;
  auto key_of = [](const pnmm::ContactPoint& c) -> Key {
    if (c.element_b < 0) return {c.particle_a, -1 - c.wall, c.xa.x(), c.xa.y()};
    return {c.particle_a, c.particle_b, 0.0, 0.0};
  };
  std::map<Key, pnmm::ContactState> old;
  for (size_t i = 0; i < points_.size(); ++i) old[key_of(points_[i])] = committed_[i];
  std::vector<pnmm::ContactPoint> next;
  if (!z.walls.empty()) {
    if (!free_valid_) free_ = pnmm::free_edges(z.particles, z.links), free_valid_ = true;
    next = pnmm::wall_contacts(*m.space, z.particles, free_, z.walls, d_total, t, margin, thick);
  }
  Found found;
  std::vector<pnmm::ContactPoint> pairs;
  if (z.n_blocks > 1) {
    const bool search = !pairs_searched_ || d_at_pairs_.size() != d_total.size() ||
                        (d_total - d_at_pairs_).cwiseAbs().maxCoeff() > margin / 4;
    if (search) {
      pairs = pnmm::particle_contacts(*m.space, z.particles, z.links, d_total, margin, thick);
      // Discs of particles that were neighbours before a crack separated them overlap
      // (a disc is a rough stand-in for a triangle): a pair's overlap when it is first
      // found is its reference, so contact pushes only against further approach. Blocks
      // that meet from apart are first found at a positive gap (within the margin), so
      // their offset is zero.
      for (auto& c : pairs) {
        const auto key = std::make_pair(c.particle_a, c.particle_b);
        auto it = pair_offset_.find(key);
        if (it == pair_offset_.end()) {
          const Vec2 du =
              m.space->displacement(c.element_b, c.xb, d_total) - m.space->displacement(c.element_a, c.xa, d_total);
          it = pair_offset_.emplace(key, std::max(0.0, -(c.gap0 + c.n.dot(du)))).first;
        }
        c.gap0 += it->second;
      }
      d_at_pairs_ = d_total;
      pairs_searched_ = true;
      std::vector<Id> ka, kb;
      for (const auto& c : pairs) ka.push_back(c.particle_a), kb.push_back(c.particle_b);
      found.pattern_changed = ka != pair_keys_a_ || kb != pair_keys_b_;
      pair_keys_a_ = std::move(ka);
      pair_keys_b_ = std::move(kb);
    } else {
      // The same pairs (follow_split moved their points into split elements).
      for (const auto& c : points_)
        if (c.element_b >= 0) pairs.push_back(c);
    }
  } else if (!pair_keys_a_.empty()) {
    pair_keys_a_.clear();
    pair_keys_b_.clear();
    found.pattern_changed = true;
  }
  next.insert(next.end(), pairs.begin(), pairs.end());
  points_ = std::move(next);
  committed_.assign(points_.size(), pnmm::ContactState{});
  bool same = points_.size() == old.size();  // the same points carry over their states
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& c = points_[i];
    const auto it = old.find(key_of(c));
    same = same && it != old.end();
    committed_[i] = it != old.end() ? it->second : pnmm::new_contact_state(*m.space, c, d_total, z.walls, t);
  }
  trial_ = committed_;
  found.points_changed = !same;
  return found;
}

void ContactSet::follow_split(const Model& m) {
  // Contact points follow their particles into the split elements and keep their states.
  // (They used to be dropped and found again as new, open, unloaded contacts: every
  // fracture event then released the friction that held a Brazilian disc between its
  // walls for one step, and a cracking disc gained 8e6 J in 5 µs.)
  const auto& element_of = m.pnmm.particles.element;
  for (auto& c : points_) {
    c.element_a = element_of[c.particle_a];
    if (c.element_b >= 0) c.element_b = element_of[c.particle_b];
  }
}

void ContactSet::add_stiffness(const Model& m, const Eigen::VectorXd& d_total, double t, Id pair_slot,
                               nmm::SparseAssembler& K) const {
  Id pair = 0;
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& c = points_[i];
    const pnmm::ContactTerms terms = pnmm::contact_terms(*m.space, c, law_, trial_[i], d_total, m.pnmm.walls, t);
    if (c.element_b < 0)
      K.add(c.element_a, nmm::Matrix6d(terms.stiffness.topLeftCorner<6, 6>()));
    else
      K.add(pair_slot + pair++, terms.stiffness);
  }
}

void ContactSet::add_forces(const Model& m, const Eigen::VectorXd& d_total, double t, Eigen::VectorXd& R) const {
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& c = points_[i];
    const pnmm::ContactTerms terms = pnmm::contact_terms(*m.space, c, law_, trial_[i], d_total, m.pnmm.walls, t);
    const auto dofs = pnmm::contact_dofs(*m.space, c);
    const int nk = c.element_b < 0 ? 6 : 12;
    for (int k = 0; k < nk; ++k) R[dofs[k]] -= terms.force[k];
  }
}

void ContactSet::add_wall_dashpot_loads(const Model& m, const Eigen::VectorXd& d_total, double t, double beta_c,
                                        Eigen::VectorXd& R) const {
  // The contact dashpot β_c K_contact acts on K v: for a wall contact that is the
  // particle's velocity alone. Its force must use the velocity relative to the wall,
  // β_c (K v + ∂g/∂t) with g the part of the contact force the wall's motion carries
  // (linear in t: ∂g/∂t = f(d, t + 1) − f(d, t)), so the wall's velocity enters as a load.
  // Without it a moving platen was damped like a support (a Brazilian disc's top wall
  // reported v Δt K more force than the bottom one carried).
  const auto& walls = m.pnmm.walls;
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& c = points_[i];
    if (c.element_b >= 0 || c.wall < 0 || walls[c.wall].velocity.squaredNorm() == 0 ||
        trial_[i].mode == nmm::InterfaceState::Open)  // an open contact carries nothing
      continue;
    const pnmm::ContactTerms now = pnmm::contact_terms(*m.space, c, law_, trial_[i], d_total, walls, t);
    const pnmm::ContactTerms later = pnmm::contact_terms(*m.space, c, law_, trial_[i], d_total, walls, t + 1);
    const auto dofs = pnmm::contact_dofs(*m.space, c);
    for (int k = 0; k < 6; ++k) R[dofs[k]] -= beta_c * (later.force[k] - now.force[k]);
  }
}

void ContactSet::record_wall_forces(Model& m, const Eigen::VectorXd& d_total, double t) const {
  auto& z = m.pnmm;
  std::fill(z.wall_force.begin(), z.wall_force.end(), Vec2(0, 0));
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& c = points_[i];
    if (c.element_b >= 0 || c.wall < 0) continue;
    const pnmm::ContactTerms terms = pnmm::contact_terms(*m.space, c, law_, committed_[i], d_total, z.walls, t);
    z.wall_force[c.wall] += pnmm::force_on_model(terms, c);
  }
}

int ContactSet::update(const Model& m, size_t i, const Eigen::VectorXd& d_total, double t, int* tractions) {
  return pnmm::update_contact(*m.space, points_[i], law_, committed_[i], d_total, m.pnmm.walls, t, trial_[i],
                              tractions);
}

double ContactSet::omega(const Model& m, size_t i) const {
  const auto& c = points_[i];
  double mass = particle_mass(m, c.particle_a);
  if (c.particle_b >= 0) mass = std::min(mass, particle_mass(m, c.particle_b));
  const double k = std::max(law_.kn, law_.ks) * c.area;  // N/m
  return std::sqrt(k / mass);
}

long ContactSet::explicit_forces(Model& m, const Eigen::VectorXd& d, const Eigen::VectorXd& v, double t,
                                 double damping, const Eigen::VectorXd& mass, double omega2_cap, Eigen::VectorXd& R,
                                 Eigen::VectorXd& rows, nmm::ExplicitTotals& totals) {
  auto& z = m.pnmm;
  std::fill(z.wall_force.begin(), z.wall_force.end(), Vec2(0, 0));
  nmm::Vector12d f;
  long capped = 0;
  if (omega2_cap > 0) {  // the rows at the deck's kn, to find the dofs over the cap
    raw_rows_.setZero(rows.size());
    for (const auto& c : points_) {
      const bool pair = c.element_b >= 0;
      const auto wa = m.space->weights(c.element_a, c.xa);
      const auto wb = pair ? m.space->weights(c.element_b, c.xb) : wa;
      add_point_rows(raw_rows_, pnmm::contact_dofs(*m.space, c), wa, wb, pair, c.area, law_.kn, law_.ks, c.n);
    }
  }
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& c = points_[i];
    const bool pair = c.element_b >= 0;
    const auto dofs = pnmm::contact_dofs(*m.space, c);
    const auto wa = m.space->weights(c.element_a, c.xa);
    const auto wb = pair ? m.space->weights(c.element_b, c.xb) : wa;
    nmm::InterfaceLaw law = law_;
    if (omega2_cap > 0) {
      double scale = 1;
      for (int k = 0; k < (pair ? 12 : 6); ++k) {
        const Id dof = dofs[k];
        if (raw_rows_[dof] > omega2_cap * mass[dof]) scale = std::min(scale, omega2_cap * mass[dof] / raw_rows_[dof]);
      }
      if (scale < 1) {
        law.kn *= scale;
        law.ks *= scale;
        ++capped;
      }
    }
    double dashpot = 0;  // Pa·s/m: 2 ζ sqrt(k m) / area with k = kn · area
    if (damping > 0) {
      double mp = particle_mass(m, c.particle_a);
      if (pair) mp = std::min(mp, particle_mass(m, c.particle_b));
      dashpot = 2 * damping * std::sqrt(law.kn * mp / c.area);
    }
    const nmm::ExplicitPoint p =
        pnmm::explicit_contact_force(*m.space, c, law, committed_[i], d, v, z.walls, t, dashpot, f);
    if (committed_[i].mode != nmm::InterfaceState::Open) {
      const int nk = pair ? 12 : 6;
      for (int k = 0; k < nk; ++k) R[dofs[k]] -= f[k];
      totals.stored += c.area * p.stored;
      totals.dashpot_power += c.area * p.dashpot_power;
      totals.friction_work += c.area * p.tau * p.slip;
      if (!pair && c.wall >= 0)
        z.wall_force[c.wall] += c.area * ((p.sigma_n + p.sigma_d) * c.n + (p.tau + p.tau_d) * pnmm::contact_tangent(c.n));
    }
    // Every contact found counts for the step, open ones too: they may close in it.
    add_point_rows(rows, dofs, wa, wb, pair, c.area, law.kn, law.ks, c.n);
  }
  trial_ = committed_;
  return capped;
}

}  // namespace nmmkit::coupling
