#include "coupling/disc_probe.hpp"

#include <algorithm>
#include <limits>

namespace nmmkit::coupling {

void add_disc_element(const Model& m, HistoryProbe& probe, Id e) {
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (Id a : m.cut.elements[e].atoms)
    for (const Vec2& v : m.cut.atoms[a].ring) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec2& x = probe.point;
  const double r = probe.radius;
  if (lo.x() > x.x() + r || hi.x() < x.x() - r || lo.y() > x.y() + r || hi.y() < x.y() - r) return;
  probe.disc_elements.push_back(e);
  probe.disc_centroid.push_back(m.element_centroid(e));
  probe.disc_area.push_back(m.space->area(e));
}

std::optional<Eigen::Vector3d> disc_mean_stress(const Model& m, const HistoryProbe& probe) {
  const double r2 = probe.radius * probe.radius;
  const auto& z = m.pnmm;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0;
  for (size_t i = 0; i < probe.disc_elements.size(); ++i) {
    const Id e = probe.disc_elements[i];
    const bool particles = m.element_method[e] == 1 && e < static_cast<Id>(z.topology.element_particles.size()) &&
                           !z.topology.element_particles[e].empty();
    if (particles) {
      for (Id p : z.topology.element_particles[e])
        if ((z.particles.centroid[p] - probe.point).squaredNorm() <= r2)
          sum += z.particles.area[p] * z.stress[p], area += z.particles.area[p];
    } else if ((probe.disc_centroid[i] - probe.point).squaredNorm() <= r2) {
      sum += probe.disc_area[i] * m.stress[e], area += probe.disc_area[i];
    }
  }
  if (!(area > 0)) return std::nullopt;
  return Eigen::Vector3d(sum / area);
}

}  // namespace nmmkit::coupling
