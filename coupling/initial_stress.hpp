#pragma once
// The initial (in-situ) stress of stress.initial at a point (docs/deck.md): components
// given as numbers or functions of position, plus a lithostatic part
//   σyy = ρ g_y (y_s − y),  σxx = k0 σyy,  σxy = 0      (y ≤ y_s; zero above it)
// for gravity g = (0, g_y), g_y < 0, and the density ρ of the material at the point. It
// satisfies ∇·σ + ρ g = 0 inside one material. Sampled at the centroids of elements
// (and particles) it is exactly in equilibrium with the gravity loads: a linear σ has
// ∫ Bᵀσ dA = Bᵀ σ(centroid) A on an element with constant B.
#include <Eigen/Core>

#include "coupling/scene.hpp"

namespace nmmkit::coupling {

/// σ = (σxx, σyy, σxy) (Pa) of `s` at x for density rho (kg/m³) under gravity g (m/s²).
Eigen::Vector3d initial_stress_at(const InitialStress& s, const Vec2& x, double rho, const Vec2& gravity);

/// Throws InputError (the stress.initial line) when a lithostatic part cannot hold:
/// gravity must point down −y.
void check_initial_stress(const InitialStress& s, const Vec2& gravity);

}  // namespace nmmkit::coupling
