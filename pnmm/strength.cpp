#include "pnmm/strength.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace nmmkit::pnmm {

double rate_factor(double rate, double jhb_C, double ref_rate) {
  if (!(ref_rate > 0)) throw std::invalid_argument("rate_factor: the reference strain rate must be > 0");
  // No increase (and no decrease) at or below the reference rate.
  return rate > ref_rate ? 1 + jhb_C * std::log(rate / ref_rate) : 1.0;
}

namespace {

/// stress / limit, where a zero limit means any positive stress fails (ratio ∞) and
/// no stress does not (ratio 0).
double utilisation(double stress, double limit) {
  if (limit > 0) return stress / limit;
  return stress > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

/// Tension first: ratio ≥ 1 is stress ≥ limit for a positive limit and stress > 0 for a
/// zero one.
LinkCheck decide(double ratio_t, double ratio_s, LinkCheck c) {
  c.ratio = std::max(ratio_t, ratio_s);
  if (ratio_t >= 1) {
    c.mode = LinkState::Tension;
  } else if (ratio_s >= 1) {
    c.mode = LinkState::Shear;
  }
  return c;
}

/// Centre and radius of the Mohr circle of a Voigt tensor whose third entry is
/// `shear_scale` times the tensor's off-diagonal component (√ rather than hypot: stresses
/// and rates are far from overflow, and this runs for every link every step).
std::pair<double, double> mohr_circle(const Eigen::Vector3d& v, double shear_scale) {
  const double centre = (v[0] + v[1]) / 2, a = (v[0] - v[1]) / 2, b = v[2] / shear_scale;
  return {centre, std::sqrt(a * a + b * b)};
}

LinkCheck check_principal(const Eigen::Vector3d& sigma, const Eigen::Vector3d& strain_rate, const Strength& s) {
  const auto [centre, radius] = mohr_circle(sigma, 1.0);
  // σ1 acts on the plane with normal n1 at angle θ1 = ½ atan2(2σxy, σxx − σyy), so
  // cos 2θ1 = (σxx − σyy) / (2R) and sin 2θ1 = σxy / R (θ1 = 0 for R = 0), and the
  // normal strain rate there, ε̇xx cos²θ1 + ε̇yy sin²θ1 + γ̇ cosθ1 sinθ1, needs no angle.
  const double c2 = radius > 0 ? (sigma[0] - sigma[1]) / (2 * radius) : 1.0;
  const double s2 = radius > 0 ? sigma[2] / radius : 0.0;
  const double rate_n = strain_rate[0] * (1 + c2) / 2 + strain_rate[1] * (1 - c2) / 2 + strain_rate[2] * s2 / 2;
  const double rate_s = mohr_circle(strain_rate, 2.0).second;  // γ̇/2 is the tensor component

  LinkCheck c;
  c.sigma_n = centre + radius;
  c.tau = radius;
  const double cos_phi = 1 / std::sqrt(1 + s.tan_friction * s.tan_friction), sin_phi = s.tan_friction * cos_phi;
  const double limit_t = s.tensile * rate_factor(rate_n, s.jhb_C, s.ref_rate);
  const double limit_s =
      std::max(0.0, s.cohesion * rate_factor(rate_s, s.jhb_C, s.ref_rate) * cos_phi - centre * sin_phi);
  return decide(utilisation(c.sigma_n, limit_t), utilisation(c.tau, limit_s), c);
}

}  // namespace

LinkCheck check_link(const Eigen::Vector3d& sigma, const Eigen::Vector3d& strain_rate, const Vec2& n,
                     const Strength& s) {
  if (s.criterion == Criterion::Principal) return check_principal(sigma, strain_rate, s);
  const Vec2 t_dir(-n.y(), n.x());
  // Traction t = σ n with σ = [[sxx, sxy], [sxy, syy]] (Pa).
  const Vec2 t(sigma[0] * n.x() + sigma[2] * n.y(), sigma[2] * n.x() + sigma[1] * n.y());
  // Strain-rate tensor ε̇ = [[exx, γ̇/2], [γ̇/2, eyy]] (1/s) applied to n.
  const double half_g = strain_rate[2] / 2;
  const Vec2 r(strain_rate[0] * n.x() + half_g * n.y(), half_g * n.x() + strain_rate[1] * n.y());
  const double rate_n = n.dot(r), rate_s = std::abs(t_dir.dot(r));

  LinkCheck c;
  c.sigma_n = n.dot(t);
  c.tau = std::abs(t_dir.dot(t));
  const double limit_t = s.tensile * rate_factor(rate_n, s.jhb_C, s.ref_rate);
  const double limit_s = std::max(0.0, s.cohesion * rate_factor(rate_s, s.jhb_C, s.ref_rate) - c.sigma_n * s.tan_friction);
  return decide(utilisation(c.sigma_n, limit_t), utilisation(c.tau, limit_s), c);
}

Strength weakest_strength(const std::vector<Strength>& s, Id begin, Id end) {
  Strength w = s[begin];
  for (Id p = begin + 1; p < end; ++p) {
    w.tensile = std::min(w.tensile, s[p].tensile);
    w.cohesion = std::min(w.cohesion, s[p].cohesion);
    w.tan_friction = std::min(w.tan_friction, s[p].tan_friction);
    w.jhb_C = std::min(w.jhb_C, s[p].jhb_C);
    w.ref_rate = std::max(w.ref_rate, s[p].ref_rate);
    w.fracture_energy = std::min(w.fracture_energy, s[p].fracture_energy);
  }
  w.criterion = Criterion::Principal;
  return w;
}

}  // namespace nmmkit::pnmm
