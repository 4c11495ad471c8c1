#pragma once
// Link strength in the Johnson-Holmquist-Beissel (JHB) rate form (DESIGN.md "PNMM"):
//   σ_c = σ₀ (1 + C ln(ε̇/ε̇₀))   for ε̇ > ε̇₀,   σ₀ below (no increase, no decrease).
// A link carries the mean stress of its two particles, σ = (σ_a + σ_b)/2 (Pa, Voigt
// xx, yy, xy, tension positive). On its facet with unit normal n and tangent s = (-n_y, n_x)
// the traction t = σ n gives the normal stress σn = n·t and the shear stress τ = |s·t|.
//   tension fails when  σn ≥ σt · f(ε̇n)
//   shear fails when    τ  ≥ max(0, c · f(ε̇s) − σn tan φ)     (σn < 0 in compression)
// with f the rate factor above, ε̇n the facet normal strain rate n·ε̇·n (1/s) and ε̇s the
// facet shear strain rate |s·ε̇·n| (tensor component, 1/s). Tension is checked first.
#include <cstdint>

#include <Eigen/Core>

#include "geometry/types.hpp"
#include "pnmm/links.hpp"

namespace nmmkit::pnmm {

/// Strength of a link (or particle): σt, c in Pa, tan φ, the JHB C (dimensionless) and
/// the reference strain rate ε̇₀ (1/s, > 0).
struct Strength {
  double tensile = 0, cohesion = 0, tan_friction = 0;
  double jhb_C = 0, ref_rate = 1;
};

/// 1 + C ln(rate / ref_rate) for rate > ref_rate, else 1. Throws std::invalid_argument
/// for ref_rate <= 0.
double rate_factor(double rate, double jhb_C, double ref_rate);

struct LinkCheck {
  LinkState mode = LinkState::Intact;  // Tension or Shear when it fails
  double sigma_n = 0, tau = 0;          // facet normal and shear stress (Pa)
  double ratio = 0;                     // max(σn / tensile limit, τ / shear limit): ≥ 1 fails
};

/// Checks one link: stress σ (Pa, Voigt), strain rate ε̇ (1/s, Voigt xx, yy and the
/// engineering γ̇xy), unit facet normal n.
LinkCheck check_link(const Eigen::Vector3d& sigma, const Eigen::Vector3d& strain_rate, const Vec2& n,
                     const Strength& s);

}  // namespace nmmkit::pnmm
