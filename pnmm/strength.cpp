#include "pnmm/strength.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

}  // namespace

LinkCheck check_link(const Eigen::Vector3d& sigma, const Eigen::Vector3d& strain_rate, const Vec2& n,
                     const Strength& s) {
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
  const double ratio_t = utilisation(c.sigma_n, limit_t), ratio_s = utilisation(c.tau, limit_s);
  c.ratio = std::max(ratio_t, ratio_s);
  // Tension first; ratio ≥ 1 is σ ≥ limit for a positive limit and σ > 0 for a zero one.
  if (ratio_t >= 1) {
    c.mode = LinkState::Tension;
  } else if (ratio_s >= 1) {
    c.mode = LinkState::Shear;
  }
  return c;
}

}  // namespace nmmkit::pnmm
