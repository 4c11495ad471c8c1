#pragma once
// Burst measures (docs/deck.md "Fragments"): the PNMM blocks that fracture has separated
// from the rock mass, with their mass, centroid, velocity and kinetic energy. The rock
// mass is every block that shares a cover with an NMM element (it is tied to the far
// field) and, in an all-PNMM model, the heaviest block; every other block is a
// fragment. Sums over the block's particles: m = Σ ρ A t, x̄ = Σ m x / m (current
// positions), v̄ = Σ m v / m, E_k = Σ ½ m |v|² (each particle at its centroid's
// velocity, the particle-lumped mass). Elements still waiting in a zone.adaptive range
// count as part of the blocks they share covers with (each at its centroid's velocity,
// ρ A t), and as NMM elements only those outside every adaptive range tie a block.
#include <optional>
#include <vector>

#include "coupling/model.hpp"

namespace nmmkit::coupling {

struct Fragment {
  Id block = -1;          // Particles::block label (the lowest of those it joins)
  long particles = 0;
  double mass = 0;        // kg (per the model's thickness)
  Vec2 centroid{0, 0};    // m, current
  Vec2 velocity{0, 0};    // m/s, mass-weighted mean
  double kinetic_energy = 0;  // J
  double speed() const { return velocity.norm(); }
};

/// The fragments of the model's current state (velocity from Model::velocity), ordered
/// by block label. Empty without PNMM zones or with one block.
std::vector<Fragment> fragments(const Model& m);

/// What summary.json and the run's last lines report of the fragments: all of them, and
/// those faster than `ejection_speed` (m/s): the ejected ones.
struct FragmentSummary {
  long count = 0;
  double mass = 0, kinetic_energy = 0;
  long ejected = 0;
  double ejected_mass = 0, ejected_kinetic_energy = 0, max_speed = 0, mean_speed = 0;  // mean: mass-weighted
};
/// With `opening` (the centre of output.fragments{ surface }, an opening such as the
/// tunnel), a fast fragment is ejected only if it moves into the opening: v̄ · (c − x̄) > 0.
FragmentSummary summarize(const std::vector<Fragment>& fragments, double ejection_speed,
                          const std::optional<Vec2>& opening = std::nullopt);

/// The centre of the failure surface (the length-weighted mean of its pieces' midpoints),
/// or none without one.
std::optional<Vec2> surface_centre(const Model& m);

/// The failure depth (m) per angular sector: the farthest broken link (its facet's
/// midpoint, reference coordinates) from the surface (Model::failure_surface), in each of
/// `sectors` equal sectors of the angle about the surface's centre (the length-weighted
/// mean of its pieces' midpoints), sector 0 starting at +x, counter-clockwise; 0 where
/// no link broke. Empty without a surface.
std::vector<double> failure_depth(const Model& m, int sectors);

}  // namespace nmmkit::coupling
