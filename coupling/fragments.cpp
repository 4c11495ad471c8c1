#include "coupling/fragments.hpp"

#include <algorithm>
#include <cmath>

#include "coupling/adaptive.hpp"
#include "coupling/contact_set.hpp"

namespace nmmkit::coupling {

std::vector<Fragment> fragments(const Model& m) {
  std::vector<Fragment> out;
  const auto& z = m.pnmm;
  if (z.empty() || z.n_blocks < 1) return out;
  const auto& P = z.particles;
  const auto& topo = z.topology;
  // Bodies: the particle blocks, with the elements waiting in a zone.adaptive range
  // joined to the blocks they share covers with (adaptive.hpp body_labels): a fragment
  // may carry waiting elements that never converted. Without waiting elements they are
  // the blocks.
  std::vector<Id> label, node_of;
  body_labels(m, label, node_of);
  Id n_bodies = 0;
  for (Id l : label) n_bodies = std::max(n_bodies, l + 1);
  // Bodies tied to the far field: a particle, or a waiting element, whose element shares
  // a cover with an NMM element that waits for nothing.
  auto touches_far_field = [&](Id e) {
    for (Id c : topo.element_covers[e])
      for (Id n : topo.cover_elements[c])
        if (topo.element_particles[n].empty() && node_of[n] < 0) return true;
    return false;
  };
  std::vector<char> tied(static_cast<size_t>(n_bodies), 0);
  std::vector<Fragment> bodies(static_cast<size_t>(n_bodies));
  auto add = [&](Id body, long particles, double mass, const Vec2& x, const Vec2& v) {
    Fragment& f = bodies[body];
    f.particles += particles;
    f.mass += mass;
    f.centroid += mass * x;
    f.velocity += mass * v;
    f.kinetic_energy += 0.5 * mass * v.squaredNorm();
  };
  for (Id p = 0; p < P.size(); ++p) {
    const Id e = P.element[p];
    if (!tied[label[p]] && touches_far_field(e)) tied[label[p]] = 1;
    add(label[p], 1, particle_mass(m, p), P.centroid[p] + m.space->displacement(e, P.centroid[p], m.displacement),
        m.space->displacement(e, P.centroid[p], m.velocity));
  }
  for (Id e = 0; e < m.n_elements(); ++e) {
    const Id node = node_of[e];
    if (node < 0) continue;
    if (!tied[label[node]] && touches_far_field(e)) tied[label[node]] = 1;
    const Vec2 c = m.element_centroid(e);
    add(label[node], 0, element_mass(m, e), c + m.space->displacement(e, c, m.displacement),
        m.space->displacement(e, c, m.velocity));
  }
  const bool any_tied = std::find(tied.begin(), tied.end(), 1) != tied.end();
  Id heaviest = 0;  // waiting-only bodies too: the rock mass may be one
  for (Id b = 1; b < n_bodies; ++b)
    if (bodies[b].mass > bodies[heaviest].mass) heaviest = b;
  for (Id b = 0; b < n_bodies; ++b) {
    Fragment& f = bodies[b];
    if (f.particles == 0 || tied[b] || (!any_tied && b == heaviest)) continue;
    f.block = b;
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
