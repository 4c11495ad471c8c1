#include "pnmm/link_measures.hpp"

namespace nmmkit::pnmm {

LinkMeasures measure_links(const Links& links, const Particles& particles) {
  LinkMeasures out;
  std::vector<char> damaged(static_cast<size_t>(particles.size()), 0);
  for (Id l = 0; l < links.size(); ++l) {
    if (links.intact(l)) continue;
    ++out.broken;
    if (links.state[l] == LinkState::Tension) ++out.tension;
    if (links.state[l] == LinkState::Shear) ++out.shear;
    out.crack_length += links.length[l];
    damaged[links.a[l]] = damaged[links.b[l]] = 1;
  }
  // In particle order, as damaged_area sums them.
  for (Id i = 0; i < particles.size(); ++i)
    if (damaged[i]) out.damaged_area += particles.area[i];
  return out;
}

const LinkMeasures& LinkMeasureCache::of(const Links& links, const Particles& particles) {
  if (particles_seen_ != particles.size() || seen_ != links.state) {
    value_ = measure_links(links, particles);
    seen_ = links.state;
    particles_seen_ = particles.size();
  }
  return value_;
}

}  // namespace nmmkit::pnmm
