#pragma once
// PNMM links (docs/design.md "PNMM"): one link per particle edge shared by two particles of
// the same block with no joint on it, inside and across the elements of the zone. The
// shared edge is the link's facet: its end points, length and unit normal are kept.
//
// Structure of arrays with integer handles; link l joins particles a[l] < b[l]. The
// normal points from particle a into particle b. A link is intact until it fails; then
// its mode (tension or shear) and the model time of failure are recorded and it never
// heals. The particle -> links adjacency (CSR) lets the fracture update visit only the
// links around a particle.
#include <cstdint>
#include <vector>

#include "geometry/cut.hpp"
#include "pnmm/particles.hpp"

namespace nmmkit::pnmm {

enum class LinkState : std::uint8_t { Intact = 0, Tension = 1, Shear = 2 };

struct Links {
  std::vector<Id> a, b;                // particle ids, a < b
  std::vector<Vec2> p, q;              // facet end points (m): a mesh edge
  std::vector<Vec2> normal;            // unit facet normal, from particle a into b
  std::vector<double> length;          // facet length (m)
  std::vector<LinkState> state;        // Intact until it fails
  std::vector<double> failure_time;    // model time of failure (s); 0 while intact
  /// Links of particle i: link_ids[link_start[i] .. link_start[i + 1]).
  std::vector<Id> link_start, link_ids;

  Id size() const { return static_cast<Id>(a.size()); }
  bool intact(Id l) const { return state[l] == LinkState::Intact; }
  /// The other particle of link l seen from particle i (i must be a or b of l).
  Id other(Id l, Id i) const { return a[l] == i ? b[l] : a[l]; }
  Id count(LinkState s) const;  // links in state s
  /// The summed facet length of the broken links (m; × thickness: the crack area). Unlike
  /// the count, it does not grow as the particles shrink along a crack of fixed length.
  double broken_length() const;
};

/// The links of `particles` (made by make_particles from a particle mesh of `cut`): every
/// triangle edge shared by two particles with the same block whose facet does not lie on
/// a joint face of either particle's element (ManifoldElement::joint_faces; a facet on a
/// joint is a discontinuity, not a bond). Deterministic order (by particle a, then b).
Links make_links(const Particles& particles, const geometry::CutResult& cut);

/// Adds the links of the particles [first_new, particles.size()), which were appended to
/// `particles` after `links` was made (an adaptive zone's conversion): between two of
/// them and between one of them and a particle of `neighbours` (the old particles that
/// may share an edge with them), by the rule of make_links, intact, in the order
/// (a, b) after the existing links; the CSR adjacency is rebuilt. Returns the number
/// added.
Id append_links(Links& links, const Particles& particles, const geometry::CutResult& cut, Id first_new,
                const std::vector<Id>& neighbours);

/// Fraction of the links of particle i that are broken (0 with no link): the `damage`
/// of the particle output.
double damage(const Links& links, Id i);

}  // namespace nmmkit::pnmm
