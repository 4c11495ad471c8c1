#include "coupling/contact_set.hpp"


#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <tuple>
#include <cstdio>

#include "common/parallel.hpp"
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
  Found found;
  const size_t n_old_pairs = n_pairs_;
  // Pairs, at the front of points_: the candidates (a Verlet list, searched again when
  // some cover moved by more than a quarter of the margin) of different blocks.
  std::vector<pnmm::ContactPoint> pairs;
  std::vector<pnmm::ContactState> pair_states;
  bool pairs_remade = false;
  if (z.n_blocks > 1) {
    bool search = !pairs_searched_ || d_at_pairs_.size() != d_total.size();
    for (Eigen::Index i = 0; !search && i < d_total.size(); ++i)
      search = std::abs(d_total[i] - d_at_pairs_[i]) > margin / 4;
    if (search) {
      candidates_ = pnmm::contact_candidates(*m.space, z.particles, z.links, d_total, margin);
      d_at_pairs_ = d_total;
      pairs_searched_ = true;
    }
    // A crack that separates blocks makes contacts of candidates inside the old block;
    // breaking links only refines the blocks, so the count tells whether they changed.
    if (search || z.n_blocks != blocks_at_filter_) {
      pairs_remade = true;
      blocks_at_filter_ = z.n_blocks;
      size_t k = 0;  // old pairs, in the same (a, b) order as the candidates
      auto key = [](const pnmm::ContactPoint& c) { return std::make_pair(c.particle_a, c.particle_b); };
      for (const auto& ab : candidates_) {
        if (z.particles.block[ab.first] == z.particles.block[ab.second]) continue;
        while (k < n_old_pairs && key(points_[k]) < ab) ++k, found.pattern_changed = true;  // gone
        const bool kept = k < n_old_pairs && key(points_[k]) == ab;
        if (kept && !search) {
          pairs.push_back(points_[k]);  // its geometry of the last search
        } else {
          // Its geometry at this d. Discs of particles that were neighbours before a crack
          // separated them overlap (a disc is a rough stand-in for a triangle): a pair's
          // overlap when it is first found is its reference, so contact pushes only
          // against further approach. Blocks that meet from apart are first found at a
          // positive gap (within the margin), so their offset is zero.
          pnmm::ContactPoint c = pnmm::pair_contact(*m.space, z.particles, ab.first, ab.second, d_total, thick);
          auto it = pair_offset_.find(ab);
          if (it == pair_offset_.end()) {
            const Vec2 du =
                m.space->displacement(c.element_b, c.xb, d_total) - m.space->displacement(c.element_a, c.xa, d_total);
            it = pair_offset_.emplace(ab, std::max(0.0, -(c.gap0 + c.n.dot(du)))).first;
          }
          c.gap0 += it->second;
          pairs.push_back(c);
        }
        if (kept) {
          pair_states.push_back(committed_[k++]);
        } else {
          pair_states.push_back(pnmm::new_contact_state(*m.space, pairs.back(), d_total, z.walls, t));
          found.pattern_changed = true;  // new
        }
      }
      if (k < n_old_pairs) found.pattern_changed = true;
    }
  } else if (n_old_pairs > 0) {
    pairs_remade = true;
    found.pattern_changed = true;
  }
  // Walls, behind the pairs: found every step (they move); a point found again (the same
  // particle, wall and vertex) keeps its state.
  // (A sorted list in a kept buffer: a std::map's node per point, made at every step, was
  // a third of the wall search's time.)
  auto wall_key = [](const pnmm::ContactPoint& c) -> WallKey { return {c.particle_a, c.wall, c.xa.x(), c.xa.y()}; };
  auto& old_walls = old_walls_;
  old_walls.clear();
  for (size_t i = n_old_pairs; i < points_.size(); ++i) old_walls.emplace_back(wall_key(points_[i]), committed_[i]);
  auto by_key = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::sort(old_walls.begin(), old_walls.end(), by_key);  // each key once: a particle's vertex on a wall
  std::vector<pnmm::ContactPoint> walls;
  if (!z.walls.empty()) {
    if (!free_valid_) {
      // The edges' partners change only when particles are added (zone.adaptive).
      if (static_cast<Id>(partners_.partner.size()) != z.particles.size()) pnmm::extend_edge_partners(z.particles, partners_);
      free_ = pnmm::free_edges(z.particles, z.links, partners_);
      free_valid_ = true;
    }
    walls = pnmm::wall_contacts(*m.space, z.particles, free_, z.walls, d_total, t, margin, thick);
  }
  if (pairs_remade) {
    points_ = std::move(pairs);
    committed_ = std::move(pair_states);
    n_pairs_ = points_.size();
  } else {
    points_.resize(n_pairs_);
    committed_.resize(n_pairs_);
  }
  bool same = !found.pattern_changed && walls.size() == old_walls.size();
  for (const auto& c : walls) {
    const WallKey key = wall_key(c);
    const auto it = std::lower_bound(old_walls.begin(), old_walls.end(), key,
                                     [](const auto& a, const WallKey& k) { return a.first < k; });
    const bool found_again = it != old_walls.end() && it->first == key;
    same = same && found_again;
    committed_.push_back(found_again ? it->second : pnmm::new_contact_state(*m.space, c, d_total, z.walls, t));
    points_.push_back(c);
  }
  trial_ = committed_;
  found.points_changed = !same;
  if (pairs_remade || !same) cache_valid_ = false, ++version_;
  return found;
}

void ContactSet::follow_split(const Model& m, const std::vector<pnmm::TopologyChange::NewCover>& new_covers) {
  // Contact points follow their particles into the split elements and keep their states.
  // (They used to be dropped and found again as new, open, unloaded contacts: every
  // fracture event then released the friction that held a Brazilian disc between its
  // walls for one step, and a cracking disc gained 8e6 J in 5 µs.)
  const auto& element_of = m.pnmm.particles.element;
  cache_valid_ = false;
  ++version_;
  for (auto& c : points_) {
    c.element_a = element_of[c.particle_a];
    if (c.element_b >= 0) c.element_b = element_of[c.particle_b];
  }
  // A new cover starts with its parent's displacement: it has moved as far since the
  // last pair search as its parent had, so the search criterion needs no new search.
  if (pairs_searched_ && d_at_pairs_.size() == 2 * static_cast<Eigen::Index>(m.space->n_covers() - new_covers.size())) {
    const Eigen::Index old = d_at_pairs_.size();
    d_at_pairs_.conservativeResize(2 * static_cast<Eigen::Index>(m.space->n_covers()));
    d_at_pairs_.tail(d_at_pairs_.size() - old).setZero();
    for (const auto& c : new_covers) d_at_pairs_.segment<2>(2 * c.cover) = d_at_pairs_.segment<2>(2 * c.parent);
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

void ContactSet::make_explicit_cache(const Model& m, double damping, const Eigen::VectorXd& mass) {
  const long np = static_cast<long>(points_.size());
  cache_.resize(static_cast<size_t>(np));
  parallel_for(np, [&](long i) {
    const auto& c = points_[i];
    PointCache& w = cache_[i];
    w.geometry = pnmm::contact_geometry(*m.space, c);
    w.dashpot_unit = 0;  // 2 ζ sqrt(m / area): the dashpot is this × sqrt(kn) (Pa·s/m)
    if (damping > 0) {
      double mp = particle_mass(m, c.particle_a);
      if (c.element_b >= 0) mp = std::min(mp, particle_mass(m, c.particle_b));
      w.dashpot_unit = 2 * damping * std::sqrt(mp / c.area);
    }
  });
  cache_spread_ = 1;
  for (long i = 0; i < np; ++i) {
    const auto& g = cache_[i].geometry;
    double spread = 0;  // Σ|w_a| + Σ|w_b|: a point's jump moves at most this × the largest dof move
    for (int k = 0; k < 3; ++k) spread += std::abs(g.wa[k]) + (points_[i].element_b >= 0 ? std::abs(g.wb[k]) : 0.0);
    cache_spread_ = std::max(cache_spread_, spread);
  }
  raw_rows_.setZero(mass.size());
  cache_damping_ = damping;
  cache_valid_ = true;
  skin_known_ = false;  // the next call evaluates every point
}

double ContactSet::skin_for_call(const Model& m, const Eigen::VectorXd& d, double t) {
  // How far any point's jump may have moved along its normal since the last call: at
  // most ‖n‖₁ ≤ √2 times Σ|w| × the largest dof move, plus a wall's own travel (m).
  double motion = std::numeric_limits<double>::infinity();
  if (skin_known_ && skin_d_.size() == d.size()) {
    double wall_speed = 0;
    for (const auto& w : m.pnmm.walls) wall_speed = std::max(wall_speed, w.velocity.norm());
    motion = std::sqrt(2.0) * cache_spread_ * (d - skin_d_).lpNorm<Eigen::Infinity>() + wall_speed * std::abs(t - skin_t_);
    moved_ += motion;
    test_all_ = false;
  } else {
    moved_ = 0;  // every point is tested in this call, and its wake set from it
    test_all_ = true;
  }
  skin_d_ = d;
  skin_t_ = t;
  skin_known_ = true;
  // An open point skipped now must not close by the next call: its gap exceeds
  // kSkinMotion × the last call's motion (the next one's moves differ from it only by the
  // step's change of velocity, or a halved or doubled sub-step).
  return std::max(kContactSkin * m.pnmm.particle_size, kSkinMotion * motion);
}

long ContactSet::explicit_forces(Model& m, const Eigen::VectorXd& d, const Eigen::VectorXd& v, double t,
                                 double damping, const Eigen::VectorXd& mass, double omega2_cap, Eigen::VectorXd& R,
                                 Eigen::VectorXd* rows, nmm::ExplicitTotals& totals, std::vector<Id>* row_dofs) {
  auto& z = m.pnmm;
  std::fill(z.wall_force.begin(), z.wall_force.end(), Vec2(0, 0));
  const long np = static_cast<long>(points_.size());
  // The points' geometry and dashpots change only with the points, the elements and the
  // masses (find, follow_split, links_changed, masses_changed): kept between steps.
  if (!cache_valid_ || cache_.size() != points_.size() || raw_rows_.size() != mass.size() ||
      damping != cache_damping_)
    make_explicit_cache(m, damping, mass);
  const double skin = skin_for_call(m, d, t);
  const double near_gap = kContactSkin * z.particle_size;
  reach_.resize(static_cast<size_t>(np));
  wake_.resize(static_cast<size_t>(np));
  work_.resize(static_cast<size_t>(np));
  // 1. Which points are near (closed, or open within near_gap: they may close before the
  //    next call), which are only tested (open within the skin) and which are skipped
  //    (farther: the law leaves them open with no force; a skipped point comes near at
  //    least one call before it can close, and its shear spring restarts then). A point
  //    tested at gap g when the jumps had moved by moved_ in all is farther than the skin
  //    until they have moved by g − skin more: its wake, moved_ + g, spares the test.
  parallel_for(np, [&](long i) {
    if (committed_[i].mode != nmm::InterfaceState::Open) {
      reach_[i] = Reach::Near;
      wake_[i] = moved_;  // tested again at the next call if it opens in this one
      return;
    }
    if (!test_all_ && moved_ + skin < wake_[i]) {
      reach_[i] = Reach::Skipped;
      // The wake's promise (checked where asserts are on: the sanitizer builds).
      assert(pnmm::contact_gap(cache_[i].geometry, points_[i], d, z.walls, t) >= skin * (1 - 1e-9));
      return;
    }
    const double gap = pnmm::contact_gap(cache_[i].geometry, points_[i], d, z.walls, t);
    wake_[i] = moved_ + gap;
    reach_[i] = gap < near_gap ? Reach::Near : gap < skin ? Reach::Tested : Reach::Skipped;
  });
  evaluated_.clear();
  for (long i = 0; i < np; ++i)
    if (reach_[i] != Reach::Skipped) evaluated_.push_back(i);
  const long ne = static_cast<long>(evaluated_.size());
  // 2. The near points' rows at the deck's kn, the cap's input (in point order).
  const bool cap = omega2_cap > 0;
  if (cap)
    for (long i : evaluated_)
      if (reach_[i] == Reach::Near) {
        const auto& c = points_[i];
        const auto& g = cache_[i].geometry;
        add_point_rows(raw_rows_, g.dofs, g.wa, g.wb, c.element_b >= 0, c.area, law_.kn, law_.ks, c.n);
      }
  // 3. Each evaluated point's force in parallel (each writes only its own work_ entry and
  //    state). An open near point takes the penalty factor that keeps the near points'
  //    rows on each of its dofs within the cap; a closed one keeps the factor it closed
  //    with, so no spring changes stiffness while it carries a force.
  parallel_for(ne, [&](long e) {
    const long i = evaluated_[e];
    const auto& c = points_[i];
    const PointCache& w = cache_[i];
    pnmm::ContactState& state = committed_[i];
    if (state.mode == nmm::InterfaceState::Open) {
      state.kn_scale = cap && reach_[i] == Reach::Near
                           ? cap_factor(raw_rows_, mass, omega2_cap, w.geometry.dofs, c.element_b >= 0 ? 12 : 6)
                           : 1.0;
    }
    nmm::InterfaceLaw law = law_;
    law.kn *= state.kn_scale;
    law.ks *= state.kn_scale;
    work_[i].point = pnmm::explicit_contact_force(w.geometry, c, law, state, d, v, z.walls, t,
                                                  w.dashpot_unit * std::sqrt(law.kn), work_[i].force);
    if (state.mode != nmm::InterfaceState::Open) reach_[i] = Reach::Near;
  });
  // 4. In point order: the forces, energies and wall forces of the closed points, and the
  //    rows of the near ones for the step (the others cannot close before the next call,
  //    which tests them again).
  const bool synced = trial_.size() == committed_.size();
  long capped = 0;
  for (long i : evaluated_) {
    if (synced) trial_[i] = committed_[i];
    const auto& c = points_[i];
    const bool pair = c.element_b >= 0;
    const auto& g = cache_[i].geometry;
    const double scale = committed_[i].kn_scale;
    if (reach_[i] == Reach::Near) {
      capped += scale < 1;
      if (rows) add_point_rows(*rows, g.dofs, g.wa, g.wb, pair, c.area, scale * law_.kn, scale * law_.ks, c.n);
      if (row_dofs) row_dofs->insert(row_dofs->end(), g.dofs.begin(), g.dofs.begin() + (pair ? 12 : 6));
      if (cap)
        for (int k = 0; k < (pair ? 12 : 6); ++k) raw_rows_[g.dofs[k]] = 0;  // back to zero for the next call
    }
    if (committed_[i].mode == nmm::InterfaceState::Open) continue;
    const nmm::ExplicitPoint& p = work_[i].point;
    const int nk = pair ? 12 : 6;
    for (int k = 0; k < nk; ++k) R[g.dofs[k]] -= work_[i].force[k];
    totals.stored += c.area * p.stored;
    totals.dashpot_power += c.area * p.dashpot_power;
    totals.friction_work += c.area * p.tau * p.slip;
    if (!pair && c.wall >= 0)
      z.wall_force[c.wall] += c.area * ((p.sigma_n + p.sigma_d) * c.n + (p.tau + p.tau_d) * pnmm::contact_tangent(c.n));
  }
  if (!synced) trial_ = committed_;
  return capped;
}

void ContactSet::save(ArchiveWriter& out) const {
  out.section("contacts");
  out.put(points_);
  out.put(committed_);
  out.put(trial_);
  out.put(static_cast<std::uint64_t>(n_pairs_));
  out.put(candidates_);
  out.put(blocks_at_filter_);
  out.put(d_at_pairs_);
  out.put(pairs_searched_);
  out.put(pair_offset_);
}

void ContactSet::load(ArchiveReader& in) {
  in.section("contacts");
  in.get(points_);
  in.get(committed_);
  in.get(trial_);
  n_pairs_ = static_cast<size_t>(in.take<std::uint64_t>());
  in.get(candidates_);
  in.get(blocks_at_filter_);
  in.get(d_at_pairs_);
  in.get(pairs_searched_);
  in.get(pair_offset_);
  if (committed_.size() != points_.size() || trial_.size() != points_.size() || n_pairs_ > points_.size())
    throw std::runtime_error("checkpoint damaged: the contact states do not match the contact points");
  // Made again from what was restored: the same bits as the ones kept (they are functions
  // of the points, the topology and the masses alone).
  free_valid_ = false;
  partners_ = {};
  cache_valid_ = false;
  skin_known_ = false;
  ++version_;
}

}  // namespace nmmkit::coupling
