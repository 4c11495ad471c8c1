#include "coupling/fracture.hpp"

#include <algorithm>
#include <map>

#include "common/parallel.hpp"
#include "coupling/adaptive.hpp"
#include "coupling/pnmm_build.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::coupling {
namespace {

/// Exact moments of the particle triangles of `ids` about `origin` (m², m³, m⁴).
geometry::Moments particle_moments(const pnmm::Particles& P, const std::vector<Id>& ids, const Vec2& origin) {
  geometry::Moments sum;
  Polygon tri(3);
  for (Id p : ids) {
    for (int k = 0; k < 3; ++k) tri[k] = P.vertices[P.nodes[p][k]] - origin;
    sum += geometry::moments(tri);
  }
  return sum;
}

void grow(Eigen::VectorXd& v, Id n_dofs, const std::vector<pnmm::TopologyChange::NewCover>& covers) {
  if (v.size() == 0) return;
  const Eigen::Index old = v.size();
  v.conservativeResize(n_dofs);
  v.tail(n_dofs - old).setZero();
  for (const auto& c : covers) v.segment<2>(2 * c.cover) = v.segment<2>(2 * c.parent);
}

/// The crack interface piece of broken link l: oriented so that its normal is the link's
/// (from particle a's element into b's).
nmm::InterfacePiece crack_piece(const Model& m, Id l) {
  const auto& L = m.pnmm.links;
  nmm::InterfacePiece piece;
  piece.element_a = m.pnmm.particles.element[L.a[l]];
  piece.element_b = m.pnmm.particles.element[L.b[l]];
  piece.curve = m.crack_curve;
  // n = (s_y, -s_x) must equal the link normal: s = (-n_y, n_x).
  const Vec2 s(-L.normal[l].y(), L.normal[l].x());
  const bool forward = (L.q[l] - L.p[l]).dot(s) > 0;
  piece.p = forward ? L.p[l] : L.q[l];
  piece.q = forward ? L.q[l] : L.p[l];
  return piece;
}

}  // namespace

void update_particles(Model& m, const Eigen::VectorXd& d_total, double dt_all, const std::vector<char>* fine,
                      double fine_dt) {
  PnmmState& z = m.pnmm;
  const auto& topo = z.topology;
  // Each element updates its own particles: no two iterations share an entry.
  parallel_for(topo.n_elements(), [&](Id e) {
    const auto& ids = topo.element_particles[e];
    if (ids.empty()) return;
    const Eigen::Vector3d eps = m.space->strain(e, d_total);
    const double dt = fine && (*fine)[e] ? fine_dt : dt_all;
    for (Id p : ids) {
      const Eigen::Vector3d de = eps - z.strain[p];
      z.stress[p] += z.D[p] * de;
      z.strain_rate[p] = dt > 0 ? Eigen::Vector3d(de / dt) : Eigen::Vector3d::Zero();
      z.strain[p] = eps;
    }
  });
}

std::vector<Id> fail_links(Model& m, double time) {
  PnmmState& z = m.pnmm;
  auto& L = z.links;
  // Checked in parallel into one flag per link, collected in link order after.
  auto& mode = z.link_check_scratch;
  mode.assign(static_cast<size_t>(L.size()), static_cast<std::uint8_t>(pnmm::LinkState::Intact));
  parallel_for(L.size(), [&](Id l) {
    if (!L.intact(l)) return;
    const Id a = L.a[l], b = L.b[l];
    const Eigen::Vector3d sigma = 0.5 * (z.stress[a] + z.stress[b]);
    if (!pnmm::may_fail(sigma, L.normal[l], z.link_strength[l])) return;  // most links: no rates needed
    const Eigen::Vector3d rate = 0.5 * (z.strain_rate[a] + z.strain_rate[b]);
    const pnmm::LinkCheck c = pnmm::check_link(sigma, rate, L.normal[l], z.link_strength[l]);
    mode[static_cast<size_t>(l)] = static_cast<std::uint8_t>(c.mode);
  });
  std::vector<Id> broken;
  for (Id l = 0; l < L.size(); ++l) {
    const auto state = static_cast<pnmm::LinkState>(mode[static_cast<size_t>(l)]);
    if (state == pnmm::LinkState::Intact) continue;
    L.state[l] = state;
    L.failure_time[l] = time;
    broken.push_back(l);
  }
  return broken;
}

void refresh_blocks(Model& m) {
  if (!m.pnmm.blocks_dirty) return;
  if (m.pnmm.adaptive.any_waiting()) {
    // Particles that waiting elements join are one block (adaptive.hpp body_labels): two
    // converted islands that touch only at a corner must not contact each other.
    std::vector<Id> label, node_of_element;
    m.pnmm.n_blocks = body_labels(m, label, node_of_element);
    std::copy(label.begin(), label.begin() + m.pnmm.particles.size(), m.pnmm.particles.block.begin());
  } else {
    m.pnmm.n_blocks = pnmm::relabel_blocks(m.pnmm.particles, m.pnmm.links);
  }
  m.pnmm.blocks_dirty = false;
}

Id nearest_particle(const Model& m, Id e, const Vec2& x) {
  const auto& ids = m.pnmm.topology.element_particles;
  if (m.pnmm.empty() || e < 0 || e >= static_cast<Id>(ids.size())) return -1;
  Id best = -1;
  double best_d2 = 0;
  for (Id p : ids[e]) {
    const double d2 = (m.pnmm.particles.centroid[p] - x).squaredNorm();
    if (best < 0 || d2 < best_d2) best = p, best_d2 = d2;
  }
  return best;
}

FractureChange apply_fracture(Model& m, const std::vector<Id>& broken) {
  FractureChange out;
  PnmmState& z = m.pnmm;
  if (broken.empty()) return out;
  const pnmm::TopologyChange change = pnmm::update_topology(z.topology, z.particles, z.links, broken);
  out.new_covers = change.new_covers;
  out.new_elements = static_cast<Id>(change.new_elements.size());
  out.changed_elements = change.changed_elements;
  auto& space = *m.space;

  // Covers first (the new elements' cover triples may use them), then elements.
  for (const auto& c : change.new_covers) {
    const Id id = space.add_cover();
    if (id != c.cover) throw std::logic_error("apply_fracture: cover ids out of step with the topology");
    m.cut.covers.push_back(m.cut.covers[c.parent]);
  }
  std::map<Id, std::vector<Id>> children;  // parent -> new elements
  for (const auto& ne : change.new_elements) {
    const auto& ids = z.topology.element_particles[ne.element];
    const Id id = space.add_element(ne.parent, z.topology.element_covers[ne.element],
                                    particle_moments(z.particles, ids, space.origin(ne.parent)));
    if (id != ne.element) throw std::logic_error("apply_fracture: element ids out of step with the topology");
    geometry::ManifoldElement me = m.cut.elements[ne.parent];
    me.covers = z.topology.element_covers[ne.element];
    me.boundary.clear();  // boundary pieces live in the conditions (reassigned below)
    me.joint_faces.clear();
    me.area = 0;
    for (Id p : ids) me.area += z.particles.area[p];
    m.cut.elements.push_back(std::move(me));
    m.cut.element_block.push_back(m.cut.element_block[ne.parent]);
    m.element_material.push_back(m.element_material[ne.parent]);
    m.element_D.push_back(m.element_D[ne.parent]);
    m.element_method.push_back(1);
    z.damped.push_back(1);
    m.element_body_force.push_back(m.element_body_force[ne.parent]);
    m.stress.push_back(m.stress[ne.parent]);
    auto& converted_at = z.adaptive.converted_at;  // a child converted when its parent did
    if (static_cast<Id>(converted_at.size()) == ne.element) converted_at.push_back(converted_at[ne.parent]);
    children[ne.parent].push_back(ne.element);
  }
  for (Id e : change.changed_elements) {
    z.damped[e] = 1;  // a crack runs through it: its fracture damping is on from now
    space.set_covers(e, z.topology.element_covers[e]);
    m.cut.elements[e].covers = z.topology.element_covers[e];
    if (children.count(e)) {
      const auto& ids = z.topology.element_particles[e];
      space.set_local_moments(e, particle_moments(z.particles, ids, space.origin(e)));
      double area = 0;
      for (Id p : ids) area += z.particles.area[p];
      m.cut.elements[e].area = area;
    }
    refresh_pnmm_element(m, e);
  }
  const Id n = space.n_dofs();
  for (auto* v : {&m.displacement, &m.velocity, &m.acceleration, &m.locked_penalty_force}) grow(*v, n, out.new_covers);
  if (m.excavation_hold) {  // the hold stays on the parent covers: new ones take none of it
    auto& f = m.excavation_hold->force;
    const Eigen::Index old = f.size();
    f.conservativeResize(n);
    f.tail(n - old).setZero();
  }

  if (!children.empty()) {
    // Conditions and probes on a split element move to the part holding the particle
    // nearest to them.
    auto owner = [&](Id parent, const Vec2& x) {
      const Id p = nearest_particle(m, parent, x);
      Id best = parent;
      double best_d2 = p >= 0 ? (z.particles.centroid[p] - x).squaredNorm() : 1e300;
      for (Id c : children.at(parent)) {
        const Id q = nearest_particle(m, c, x);
        if (q < 0) continue;
        const double d2 = (z.particles.centroid[q] - x).squaredNorm();
        if (d2 < best_d2) best = c, best_d2 = d2;
      }
      return best;
    };
    auto move = [&](std::vector<BoundaryPiece>& pieces) {
      for (auto& piece : pieces)
        if (children.count(piece.element)) piece.element = owner(piece.element, 0.5 * (piece.a + piece.b));
    };
    for (auto& c : m.penalties) move(c.pieces);
    for (auto& c : m.loads) move(c.pieces);
    for (auto& c : m.viscous) move(c.pieces);
    for (auto& list : m.body_force_elements) {
      const size_t n0 = list.size();
      for (size_t i = 0; i < n0; ++i)
        if (children.count(list[i]))
          for (Id c : children.at(list[i])) list.push_back(c);
    }
    for (auto& probe : m.probes) {
      if (probe.element >= 0 && children.count(probe.element)) probe.element = owner(probe.element, probe.point);
      // A disc's elements: the split ones' children too (PNMM: read by their particles).
      const size_t n0 = probe.disc_elements.size();
      for (size_t i = 0; i < n0; ++i)
        if (children.count(probe.disc_elements[i]))
          for (Id c : children.at(probe.disc_elements[i])) {
            probe.disc_elements.push_back(c);
            probe.disc_centroid.push_back(probe.disc_centroid[i]);
            probe.disc_area.push_back(0);
          }
    }
    // Joint pieces on a split element: the child nearest to the piece's midpoint.
    for (Id i = 0; i < m.n_joint_interfaces; ++i) {
      auto& piece = m.interfaces[i];
      const Vec2 mid = 0.5 * (piece.p + piece.q);
      if (children.count(piece.element_a)) piece.element_a = owner(piece.element_a, mid);
      if (children.count(piece.element_b)) piece.element_b = owner(piece.element_b, mid);
    }
  }

  // Crack interfaces: broken links whose particles now lie in elements with different
  // covers (else the jump is identically zero). Only the links around this change.
  std::vector<Id> candidates = broken;
  for (Id e : change.changed_elements)
    for (Id p : z.topology.element_particles[e])
      for (Id k = z.links.link_start[p]; k < z.links.link_start[p + 1]; ++k) {
        const Id l = z.links.link_ids[k];
        if (!z.links.intact(l)) candidates.push_back(l);
      }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  if (z.link_interface.empty()) z.link_interface.assign(z.links.size(), -1);
  for (Id l : candidates) {
    const nmm::InterfacePiece piece = crack_piece(m, l);
    if (z.link_interface[l] >= 0) {
      m.interfaces[z.link_interface[l]] = piece;  // its elements may have split
      continue;
    }
    if (space.covers(piece.element_a) == space.covers(piece.element_b)) continue;
    z.link_interface[l] = static_cast<Id>(m.interfaces.size());
    m.interfaces.push_back(piece);
    m.interface_link.push_back(l);
    ++out.new_interfaces;
  }
  z.splits_elements += out.new_elements;
  z.splits_covers += static_cast<long>(out.new_covers.size());
  // Blocks are relabelled lazily (refresh_blocks): a global union-find at every event
  // would make the update cost grow with the model, not with the broken links.
  if (!change.empty()) z.blocks_dirty = true;
  return out;
}

}  // namespace nmmkit::coupling
