#include "io/model_frame.hpp"

#include "nmm/cohesive_law.hpp"
#include "nmm/elasticity.hpp"

namespace nmmkit::io {

ElementFrame element_frame(const coupling::Model& m) {
  ElementFrame f;
  const auto& cut = m.cut;
  const auto& converted = m.pnmm.adaptive.converted_at;  // empty without a zone.adaptive
  auto mark = [&](Id e) {
    if (!converted.empty()) f.converted_at.push_back(e < static_cast<Id>(converted.size()) ? converted[e] : -1.0);
  };
  f.cell_offsets.push_back(0);
  for (Id e = 0; e < m.n_elements(); ++e) {
    const auto& el = cut.elements[e];
    const Eigen::Vector3d& s = m.stress[e];
    const double szz = nmm::out_of_plane_stress(s[0], s[1], m.element_material[e]->nu, m.scene->plane);
    if (m.element_method[e] == 1 && !m.pnmm.empty()) {
      // A PNMM element is drawn as its particles (after a split, its atoms would be the
      // parent's whole polygon).
      const auto& P = m.pnmm.particles;
      for (Id p : m.pnmm.topology.element_particles[e]) {
        for (Id v : P.nodes[p]) {
          const Vec2& x = P.vertices[v];
          f.points.push_back(x);
          f.displacement.push_back(m.space->displacement(e, x, m.displacement));
          f.velocity.push_back(m.velocity.size() == m.n_dofs() ? m.space->displacement(e, x, m.velocity)
                                                               : Vec2::Zero());
        }
        f.cell_offsets.push_back(static_cast<Id>(f.points.size()));
        f.stress.push_back({s[0], s[1], szz, s[2]});
        f.element_id.push_back(e);
        f.block_id.push_back(cut.element_block[e]);
        f.method.push_back(1);
        f.cover_ids.push_back(el.covers);
        mark(e);
      }
      continue;
    }
    for (Id a : el.atoms) {
      for (const Vec2& p : cut.atoms[a].ring) {
        f.points.push_back(p);
        f.displacement.push_back(m.space->displacement(e, p, m.displacement));
        f.velocity.push_back(m.velocity.size() == m.n_dofs() ? m.space->displacement(e, p, m.velocity)
                                                             : Vec2::Zero());
      }
      f.cell_offsets.push_back(static_cast<Id>(f.points.size()));
      f.stress.push_back({s[0], s[1], szz, s[2]});
      f.element_id.push_back(e);
      f.block_id.push_back(cut.element_block[e]);
      f.method.push_back(m.element_method[e]);
      f.cover_ids.push_back(el.covers);
      mark(e);
    }
  }
  return f;
}

ParticleFrame particle_frame(const coupling::Model& m) {
  ParticleFrame f;
  if (m.pnmm.empty()) return f;
  const auto& z = m.pnmm;
  const auto& P = z.particles;
  const bool moving = m.velocity.size() == m.n_dofs();
  for (Id p = 0; p < P.size(); ++p) {
    const Id e = P.element[p];
    for (Id v : P.nodes[p]) {
      const Vec2& x = P.vertices[v];
      f.points.push_back(x);
      f.displacement.push_back(m.space->displacement(e, x, m.displacement));
      f.velocity.push_back(moving ? m.space->displacement(e, x, m.velocity) : Vec2::Zero());
    }
    const Eigen::Vector3d& s = z.stress[p];
    const double szz = nmm::out_of_plane_stress(s[0], s[1], z.material[p]->nu, m.scene->plane);
    f.stress.push_back({s[0], s[1], szz, s[2]});
    f.damage.push_back(pnmm::damage(z.links, p));
    f.tensile_strength.push_back(z.strength[p].tensile);
    f.modulus.push_back(z.E[p]);
    f.particle_id.push_back(p);
    f.element_id.push_back(e);
    f.block_id.push_back(P.block[p]);
    f.material_id.push_back(P.material[p]);
  }
  return f;
}

CrackFrame crack_frame(const coupling::Model& m, const std::vector<nmm::InterfaceState>& states) {
  CrackFrame f;
  if (m.pnmm.empty()) return f;
  const auto& z = m.pnmm;
  const auto& L = z.links;
  for (Id l = 0; l < L.size(); ++l) {
    if (L.intact(l)) continue;
    const Id ea = z.particles.element[L.a[l]], eb = z.particles.element[L.b[l]];
    for (const Vec2& x : {L.p[l], L.q[l]}) {
      const Vec2 ua = m.space->displacement(ea, x, m.displacement);
      const Vec2 ub = m.space->displacement(eb, x, m.displacement);
      f.points.push_back(x + ua);
      f.opening.push_back(ub - ua);
    }
    f.mode.push_back(static_cast<Id>(L.state[l]));
    f.time.push_back(L.failure_time[l]);
    f.link_id.push_back(l);
    // Brittle: free once a piece exists. With G_f: δmax / δc (the law's kn as built; a
    // light fragment's capped kn moves δc only where the peak is below T).
    const Id i = l < static_cast<Id>(z.link_interface.size()) ? z.link_interface[l] : -1;
    double softening = 0;
    if (i >= 0 && static_cast<size_t>(i) < states.size()) {
      const auto& s = z.link_strength[l];
      softening = 1;
      if (s.fracture_energy > 0 && s.tensile > 0) {
        const double dc = nmm::cohesive_critical_separation(s.tensile, m.interface_laws[m.crack_curve].kn,
                                                            s.fracture_energy);
        const auto& sep = states[static_cast<size_t>(i)].max_separation;
        softening = std::min(1.0, std::max(sep[0], sep[1]) / dc);
      }
    }
    f.softening.push_back(softening);
  }
  return f;
}

}  // namespace nmmkit::io
