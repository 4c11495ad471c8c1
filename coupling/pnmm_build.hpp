#pragma once
// Builds the PNMM part of a model (coupling/pnmm_state.hpp) from the scene's
// zone.method entries: which elements carry particles, the particle mesh, per-particle
// material with Weibull heterogeneity, initial stress, links, topology and walls.
#include <vector>

#include "coupling/groups.hpp"
#include "coupling/log.hpp"
#include "coupling/pnmm_state.hpp"

namespace nmmkit::coupling {

struct Model;

/// Marks Model::element_method (the last zone.method whose range holds the element
/// centroid wins; 1 = PNMM) and, if any element is PNMM, fills Model::pnmm and replaces
/// the PNMM elements' D and stress by their particle means. Needs the materials and the
/// initial stresses of the elements set. Throws InputError naming the deck line (a
/// material in a PNMM zone without tensile / cohesion / friction, a bad Weibull shape).
void build_pnmm(Model& m, const GroupResolver& groups, const Logger& log);

/// Recomputes a PNMM element's D̄, σ̄ and gravity (ρ̄ g) from its particles (after a
/// split, or at build). Nothing for an element without particles.
void refresh_pnmm_element(Model& m, Id e);

/// Recomputes every link's strength as the mean of its two particles' (after their
/// strengths were set from outside, e.g. carried over by an excavation).
void refresh_link_strengths(Model& m);

/// Default contact stiffness for particle contacts (walls, other blocks): contact.params
/// kn, else 10 E_max / particle size (Pa/m): a closed contact then overlaps about a tenth
/// of a particle's elastic strain times its size.
double particle_contact_kn(const Model& m);

/// The distinct materials of the particles, those of PNMM elements and those waiting in
/// zone.adaptive ranges, in the order first met.
std::vector<const Material*> particle_materials(const PnmmState& z);

}  // namespace nmmkit::coupling
