#pragma once
// Link strength in the Johnson-Holmquist-Beissel (JHB) rate form (docs/design.md "PNMM"):
//   σ_c = σ₀ (1 + C ln(ε̇/ε̇₀))   for ε̇ > ε̇₀,   σ₀ below (no increase, no decrease).
// A link carries the mean stress of its two particles, σ = (σ_a + σ_b)/2 (Pa, Voigt
// xx, yy, xy, tension positive). The strength is checked on a plane with unit normal n
// and tangent s = (-n_y, n_x), where the traction t = σ n gives the normal stress
// σn = n·t and the shear stress τ = |s·t|:
//   tension fails when  σn ≥ σt · f(ε̇n)
//   shear fails when    τ  ≥ max(0, c · f(ε̇s) − σn tan φ)     (σn < 0 in compression)
// with f the rate factor above, ε̇n the normal strain rate n·ε̇·n (1/s) and ε̇s the shear
// strain rate |s·ε̇·n| (tensor component, 1/s). Tension is checked first.
//
// Which plane (Criterion):
//  - Principal (default): the most loaded plane of the link's stress. Tension: σn = σ1 on
//    the σ1 plane, rate ε̇n = n1·ε̇·n1. Shear: the Mohr-Coulomb critical plane, which fails
//    when R ≥ max(0, c f(ε̇s) cos φ − s sin φ) with s = (σ1 + σ3)/2, R = (σ1 − σ3)/2
//    (the distance from the Mohr circle's centre to the line τ = c − σn tan φ) and ε̇s the
//    largest shear strain rate (the strain-rate circle's radius). The link's facet is
//    still where the crack opens. Why the default: with order-0 covers the stress is
//    constant in an element, so an element splits only when a whole path of facets across
//    it has broken; facets of a triangle mesh zig-zag (about ±30° on CGAL's meshes), so a
//    facet-plane criterion makes a bar under σ break at σt / cos²30° ≈ 1.3 σt and a
//    Brazilian disc peak about 1.2× too high. The principal plane gives σt on any mesh.
//  - Facet: the link's own facet (the literal lattice rule: the strength then depends on
//    the facet directions the mesh happens to have; tests/pnmm_fracture measures it).
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/types.hpp"
#include "pnmm/links.hpp"

namespace nmmkit::pnmm {

/// Strength of a link (or particle): σt, c in Pa, tan φ, the JHB C (dimensionless) and
/// the reference strain rate ε̇₀ (1/s, > 0).
enum class Criterion : std::uint8_t { Principal, Facet };

struct Strength {
  double tensile = 0, cohesion = 0, tan_friction = 0;
  double jhb_C = 0, ref_rate = 1;
  Criterion criterion = Criterion::Principal;
  /// J/m²: the fracture energy of the crack a broken link leaves (its facet softens from
  /// `tensile` over its separation, nmm/cohesive_law.hpp); 0: brittle.
  double fracture_energy = 0;
};

/// 1 + C ln(rate / ref_rate) for rate > ref_rate, else 1. Throws std::invalid_argument
/// for ref_rate <= 0.
double rate_factor(double rate, double jhb_C, double ref_rate);

struct LinkCheck {
  LinkState mode = LinkState::Intact;  // Tension or Shear when it fails
  // Facet: the facet's normal and shear stress (Pa). Principal: σ1 and the Mohr radius R.
  double sigma_n = 0, tau = 0;
  double ratio = 0;  // max(tension / its limit, shear / its limit): ≥ 1 fails
};

/// Checks one link: stress σ (Pa, Voigt), strain rate ε̇ (1/s, Voigt xx, yy and the
/// engineering γ̇xy), unit facet normal n (used by Criterion::Facet only).
LinkCheck check_link(const Eigen::Vector3d& sigma, const Eigen::Vector3d& strain_rate, const Vec2& n,
                     const Strength& s);

/// The rate-free screen of check_link: false only where check_link's ratio stays below
/// `level` (> 0; 1: the link cannot fail) at any strain rate. The rate factor is ≥ 1
/// (C ≥ 0), so a stress below level × the static limits, by a margin of 1e-9 of them, is
/// below level whatever the rates; that is every link of a rock mass far from failure,
/// and the step loop's checks skip their rates, logarithms and square roots (it compares
/// squares). Where it returns true, check_link decides. Inline: it is called for every
/// link at every step (as a call, half of the link checks' time).
inline bool may_fail(const Eigen::Vector3d& sigma, const Vec2& n, const Strength& s, double level = 1.0) {
  // The margin: 1e-9 of the limits and 1e-12 of the stress, so that the rounding of the
  // squares and of the two ways to form σn, τ never decides.
  const double keep = (1 - 1e-9) * level;
  const double slack = 1e-12 * (std::abs(sigma[0]) + std::abs(sigma[1]) + std::abs(sigma[2]));
  const double t = s.tan_friction;
  if (s.criterion == Criterion::Principal) {
    // σ1 = c + R < level σt and R < level cos φ (c_s − c tan φ), with R² = a² + b²,
    // cos² φ = 1/(1 + t²).
    const double centre = (sigma[0] + sigma[1]) / 2, a = (sigma[0] - sigma[1]) / 2, b = sigma[2];
    const double r2 = a * a + b * b;
    const double wt = keep * s.tensile - centre - slack, ws = keep * (s.cohesion - centre * t) - slack;
    return !(wt > 0 && r2 < wt * wt && ws > 0 && r2 * (1 + t * t) < ws * ws);
  }
  // The facet: σn < level σt and τ < level (c_s − σn tan φ).
  const double sn = sigma[0] * n.x() * n.x() + sigma[1] * n.y() * n.y() + 2 * sigma[2] * n.x() * n.y();
  const double tau = std::abs((sigma[1] - sigma[0]) * n.x() * n.y() + sigma[2] * (n.x() * n.x() - n.y() * n.y()));
  return !(sn < keep * s.tensile - slack && tau < keep * (s.cohesion - sn * t) - slack);
}


/// The weakest of the strengths s[begin, end) (a group of particles, an element's): each
/// field's least value (the largest reference rate, which gives the smallest rate
/// factor), principal criterion. A lower bound of each strength, and the principal plane
/// takes at least any facet's demand, so check_link's ratio of a stress against it bounds
/// the ratio of any link of the group carrying that stress. Needs begin < end.
Strength weakest_strength(const std::vector<Strength>& s, Id begin, Id end);

}  // namespace nmmkit::pnmm
