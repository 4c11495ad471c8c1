#include "io/model_frame.hpp"

#include "nmm/elasticity.hpp"

namespace nmmkit::io {

ElementFrame element_frame(const coupling::Model& m) {
  ElementFrame f;
  const auto& cut = m.cut;
  f.cell_offsets.push_back(0);
  for (Id e = 0; e < m.n_elements(); ++e) {
    const auto& el = cut.elements[e];
    const Eigen::Vector3d& s = m.stress[e];
    const double szz = nmm::out_of_plane_stress(s[0], s[1], m.element_material[e]->nu, m.scene->plane);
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
    }
  }
  return f;
}

}  // namespace nmmkit::io
