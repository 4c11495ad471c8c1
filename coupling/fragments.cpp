#include "coupling/fragments.hpp"

#include <algorithm>
#include <cmath>

#include "coupling/contact_set.hpp"

namespace nmmkit::coupling {

std::vector<Fragment> fragments(const Model& m) {
  std::vector<Fragment> out;
  const auto& z = m.pnmm;
  if (z.empty() || z.n_blocks < 2) return out;
  const auto& P = z.particles;
  // Blocks tied to the far field: a particle whose element shares a cover with an NMM
  // element (an element without particles).
  std::vector<char> tied(static_cast<size_t>(z.n_blocks), 0);
  for (Id p = 0; p < P.size(); ++p) {
    if (tied[P.block[p]]) continue;
    for (Id c : z.topology.element_covers[P.element[p]])
      for (Id e : z.topology.cover_elements[c])
        if (z.topology.element_particles[e].empty()) tied[P.block[p]] = 1;
  }
  std::vector<Fragment> blocks(static_cast<size_t>(z.n_blocks));
  for (Id p = 0; p < P.size(); ++p) {
    Fragment& f = blocks[P.block[p]];
    const double mass = particle_mass(m, p);
    const Vec2 x = P.centroid[p] + m.space->displacement(P.element[p], P.centroid[p], m.displacement);
    const Vec2 v = m.space->displacement(P.element[p], P.centroid[p], m.velocity);
    f.block = P.block[p];
    ++f.particles;
    f.mass += mass;
    f.centroid += mass * x;
    f.velocity += mass * v;
    f.kinetic_energy += 0.5 * mass * v.squaredNorm();
  }
  const bool any_tied = std::find(tied.begin(), tied.end(), 1) != tied.end();
  Id heaviest = 0;
  for (Id b = 1; b < z.n_blocks; ++b)
    if (blocks[b].mass > blocks[heaviest].mass) heaviest = b;
  for (Id b = 0; b < z.n_blocks; ++b) {
    Fragment& f = blocks[b];
    if (f.particles == 0 || tied[b] || (!any_tied && b == heaviest)) continue;
    f.centroid /= f.mass;
    f.velocity /= f.mass;
    out.push_back(f);
  }
  return out;
}

std::optional<Vec2> surface_centre(const Model& m) {
  if (m.failure_surface.empty()) return std::nullopt;
  Vec2 centre(0, 0);
  double length = 0;
  for (const auto& p : m.failure_surface) {
    const double l = (p.b - p.a).norm();
    centre += l * 0.5 * (p.a + p.b);
    length += l;
  }
  return centre / length;
}

std::vector<double> failure_depth(const Model& m, int sectors) {
  const auto& surface = m.failure_surface;
  if (surface.empty() || sectors < 1) return {};
  std::vector<double> depth(static_cast<size_t>(sectors), 0.0);
  const Vec2 centre = *surface_centre(m);
  const auto& L = m.pnmm.links;
  constexpr double kTwoPi = 6.283185307179586;
  for (Id l = 0; l < L.size(); ++l) {
    if (L.intact(l)) continue;
    const Vec2 x = 0.5 * (L.p[l] + L.q[l]);
    double d = 1e300;
    for (const auto& p : surface) {  // distance to the segment a-b
      const Vec2 ab = p.b - p.a;
      const double s = std::clamp((x - p.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (x - (p.a + s * ab)).norm());
    }
    double angle = std::atan2(x.y() - centre.y(), x.x() - centre.x());
    if (angle < 0) angle += kTwoPi;
    const int k = std::min(sectors - 1, static_cast<int>(angle / kTwoPi * sectors));
    depth[static_cast<size_t>(k)] = std::max(depth[static_cast<size_t>(k)], d);
  }
  return depth;
}

FragmentSummary summarize(const std::vector<Fragment>& fragments, double ejection_speed,
                          const std::optional<Vec2>& opening) {
  FragmentSummary s;
  double momentum = 0;
  for (const auto& f : fragments) {
    ++s.count;
    s.mass += f.mass;
    s.kinetic_energy += f.kinetic_energy;
    if (!(f.speed() > ejection_speed)) continue;
    if (opening && !(f.velocity.dot(*opening - f.centroid) > 0)) continue;  // not into the opening
    ++s.ejected;
    s.ejected_mass += f.mass;
    s.ejected_kinetic_energy += f.kinetic_energy;
    s.max_speed = std::max(s.max_speed, f.speed());
    momentum += f.mass * f.speed();
  }
  if (s.ejected_mass > 0) s.mean_speed = momentum / s.ejected_mass;
  return s;
}

}  // namespace nmmkit::coupling
