#pragma once
// The fracture energy of a crack (docs/design.md "Fracture energy"): a linear softening
// law for the separation of a broken PNMM facet, so that separating a crack to a
// traction-free one takes the material's fracture energy G_f (J/m²) per unit crack area
// whatever the particle size. Without it a link breaks at its strength and its facet is
// free at once: the energy a break releases then scales with the particle size (the
// strain energy of the particles beside it), which gives no length scale.
//
// Mixed mode (Camacho & Ortiz 1996, with β = 1): a Gauss point of a crack piece with
// opening δn and slip δs (m, nmm/interface.hpp) has the effective separation
//     δ = sqrt(<δn>² + δs²)          (<δn> = max(δn, 0): closing is the crack's contact)
// and the traction of the potential φ(δ) below, t = φ'(δ) (<δn> n + δs s) / δ: an
// effective traction σ = φ'(δ) along the jump. So G_f is the energy to separate a facet
// in any mix of opening and slip (with the opening alone, a pulled bar's crack separated
// by sliding along its inclined facets, open a few µm, dissipating a tenth of G_f × its
// area), and the shear strength of a crack is its tensile one. The caller forms t; this file is the 1D law.
//
// The law, in the separation δ ≥ 0 of one Gauss point (m; effective traction σ in Pa),
// with T the strength, kn the crack's penalty (Pa/m) and G_f:
//     T* = min(T, sqrt(2 G_f kn))            the peak (below T only if kn is too soft)
//     δ0 = T* / kn                           end of the stiff rise
//     δc = max(2 G_f / T*, δ0)               traction-free from here on
//     envelope  s(δ) = kn δ                           for δ ≤ δ0
//               s(δ) = T* (δc − δ) / (δc − δ0)         for δ0 < δ < δc,   0 beyond
// The area under the envelope is ½ T* δc = G_f (with the peak T* = T: δc = 2 G_f / T).
// The point remembers its largest separation δmax and unloads towards the origin:
//     σ = s(δmax) δ / δmax  for 0 < δ < δmax,   σ = s(δ) (and δmax := δ) for δ ≥ δmax.
// So the stored (recoverable) energy is ½ σ δ and the dissipated energy is
//     W(δmax) = ∫₀^δmax s dδ − ½ s(δmax) δmax    (0 on the rise, G_f once δmax ≥ δc),
// a function of the state alone: the stepper's energy budget counts W as the fracture
// work. A closed point (δn ≤ 0) keeps the crack's contact for its normal traction
// (nmm/interface.hpp) and the cohesion of its slip.
//
// Why a stiff rise rather than the traction T at δ = 0⁺ (an extrinsic law): the explicit
// scheme then sees a force that jumps by T × area when the jump changes sign by rounding,
// a chatter with no energy bound. The rise has the contact's own stiffness kn in both
// directions, which the step bound holds (PieceStates::add_rows).

namespace nmmkit::nmm {

struct CohesivePoint {
  double traction = 0;     // σ (Pa), ≥ 0: the effective traction
  double stored = 0;       // ½ σ δ (J/m²)
  double dissipated = 0;   // W(δmax) (J/m²), after the update
};

/// The law above at separation delta (m, ≥ 0) for strength T (Pa, > 0), penalty kn
/// (Pa/m, > 0) and fracture energy gf (J/m², > 0); max_separation (δmax, m) is updated in
/// place. At delta = 0 the traction and stored energy are 0.
CohesivePoint cohesive_point(double tensile, double kn, double gf, double delta, double& max_separation);

/// The critical separation δc (m) of the law (traction-free beyond).
double cohesive_critical_separation(double tensile, double kn, double gf);

}  // namespace nmmkit::nmm
