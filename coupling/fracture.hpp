#pragma once
// PNMM fracture in a running model (docs/design.md "PNMM", the loop's "particle/link stresses
// -> strength check -> fracture topology update"). After each accepted step:
//   1. update_particles: the element strain at the total displacement gives each
//      particle's strain increment Δε_p, stress σ_p += D_p Δε_p and strain rate Δε_p / Δt;
//   2. fail_links: every intact link whose JHB strength (pnmm/strength.hpp) is reached
//      breaks, with its mode and time recorded;
//   3. apply_fracture: elements and covers that the broken links separate split
//      (pnmm/topology.hpp) and every model array follows; the new covers copy their
//      parent's displacement, velocity and acceleration, so the field does not jump.
//      Broken facets between elements with different covers become interface pieces
//      with the crack law (normal contact, then friction): the joints' interface code.
#include <Eigen/Core>
#include <vector>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

/// Step 1. d_total is the displacement since the model was built (m); dt the step (s),
/// 0 for a static stage (rates 0: no rate effect). With `fine` (by element), the
/// particles of the elements it marks were last updated fine_dt ago (a subcycled step's
/// fine region, coupling/fine_links.hpp), so their rate is over fine_dt.
void update_particles(Model& m, const Eigen::VectorXd& d_total, double dt, const std::vector<char>* fine = nullptr,
                      double fine_dt = 0);

/// Step 2. Returns the links that failed now (ids, ascending); their state and time are
/// set. (Where they touch a cover shared with an NMM element, the crack has reached the
/// PNMM zone's edge: coupling/adaptive.hpp crack_front.)
std::vector<Id> fail_links(Model& m, double time);

struct FractureChange {
  std::vector<pnmm::TopologyChange::NewCover> new_covers;  // the caller grows its dof vectors with these
  Id new_elements = 0;
  Id new_interfaces = 0;  // broken facets that became interface pieces
  std::vector<Id> changed_elements;  // whose covers, particles or area changed, and the new ones (ascending)
  bool pattern_changed() const { return !new_covers.empty() || new_elements > 0 || new_interfaces > 0; }
};

/// Step 3 for the links `broken` (from fail_links). Grows Model::displacement, velocity,
/// acceleration and locked_penalty_force for new covers (parent's values).
FractureChange apply_fracture(Model& m, const std::vector<Id>& broken);

/// Relabels the particles' blocks if fracture changed connectivity since (O(particles +
/// links)); contact search and reports call it, the fracture update does not.
void refresh_blocks(Model& m);

/// The particle of PNMM element e nearest to x (-1 for an element without particles).
Id nearest_particle(const Model& m, Id e, const Vec2& x);

}  // namespace nmmkit::coupling
