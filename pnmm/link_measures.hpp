#pragma once
// The whole-model crack measures of history.add and summary.json, in one pass over the
// links, and a cache that recomputes them only when a link's state changed: recorded
// every step, the separate passes (counts, facet length, damaged area) took 2.5 % of the
// default tunnel's dynamic stage, while links break at a few hundred of its steps.
#include <vector>

#include "pnmm/links.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {

struct LinkMeasures {
  Id broken = 0, tension = 0, shear = 0;  // links broken, all / by mode
  double crack_length = 0;                // m: Links::broken_length
  // m²: the summed area of the particles with a broken link (× thickness: the damaged
  // volume). Where a strength criterion breaks every link of an overstressed zone, the
  // broken facet length per unit area grows like 1 / particle size, but this area is
  // the zone's.
  double damaged_area = 0;
};

/// The measures of `links` on `particles`; the counts and the length the same bits as
/// Links::count and Links::broken_length.
LinkMeasures measure_links(const Links& links, const Particles& particles);

/// measure_links, kept until the links' states change. The states are compared with a
/// copy of the last ones measured (a byte per link), so no writer of Links has to say
/// that it changed them; the facets, their adjacency and the particle areas change only
/// with the links (appended links add states).
class LinkMeasureCache {
 public:
  const LinkMeasures& of(const Links& links, const Particles& particles);

 private:
  std::vector<LinkState> seen_;
  Id particles_seen_ = -1;
  LinkMeasures value_;
};

}  // namespace nmmkit::pnmm
