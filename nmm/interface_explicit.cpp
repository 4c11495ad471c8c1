// The explicit interface law (nmm/interface.hpp, explicit_point): the interface and
// contact points of the explicit scheme take their traction from the current jump.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nmm/cohesive_law.hpp"
#include "nmm/interface.hpp"

namespace nmmkit::nmm {

ExplicitPoint explicit_point(const InterfaceLaw& law, double dashpot, double dn, double ds, double dn_rate, double ds_rate,
                             InterfaceState::Mode& mode, double& shear_slip, bool& failed, std::int8_t& slide_sign,
                             double& slide_tau) {
  ExplicitPoint p;
  // The dashpot acts on closed points; it may not pull a compressed point apart.
  const double sigma = law.kn * dn;
  if (dashpot > 0 && dn <= 0) p.sigma_d = std::min(dashpot * dn_rate, -sigma);  // σn + σd ≤ 0
  const PointUpdate u = update_point(law, shear_slip, failed, dn, ds, p.sigma_d);
  if (u.mode == InterfaceState::Slide) p.slip = u.shear_slip - shear_slip;
  mode = u.mode;
  shear_slip = u.shear_slip;
  failed = u.failed;
  const double r = ds - u.shear_slip;
  slide_sign = u.mode == InterfaceState::Slide ? static_cast<std::int8_t>(r > 0 ? 1 : r < 0 ? -1 : 0) : 0;
  slide_tau = u.mode == InterfaceState::Slide ? u.shear_stress : 0.0;
  if (u.mode == InterfaceState::Open) {
    p.sigma_d = 0;
    return p;
  }
  p.sigma_n = sigma;
  p.tau = u.shear_stress;
  p.dashpot_power = p.sigma_d * dn_rate;
  if (u.mode == InterfaceState::Stick && dashpot > 0 && law.ks > 0) {
    // A sticking point's shear dashpot (ratio to critical as the normal one, on ks),
    // within what the strength leaves: it damps the tangential ringing of stick-slip.
    const double tmax = std::max(std::abs(p.tau), std::abs(-(sigma + p.sigma_d) * std::tan(law.friction_deg * 3.14159265358979323846 / 180)) + law.cohesion);
    const double td = dashpot * std::sqrt(law.ks / law.kn) * ds_rate;
    p.tau_d = std::clamp(td, -tmax - p.tau, tmax - p.tau);
    p.dashpot_power += p.tau_d * ds_rate;
  }
  p.stored = 0.5 * law.kn * dn * dn + (law.ks > 0 ? 0.5 * p.tau * p.tau / law.ks : 0.0);
  return p;
}

Vector12d explicit_interface_force(const CoverSpace& space, const InterfacePiece& piece, const InterfaceLaw& law,
                                   InterfaceState& state, const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                   double thickness, double dashpot, ExplicitTotals& totals) {
  if (!(law.kn > 0) || !(law.ks >= 0))
    throw std::invalid_argument("interface law: kn must be > 0 and ks >= 0, got kn = " + std::to_string(law.kn) +
                                ", ks = " + std::to_string(law.ks));
  const InterfaceFrame fr = interface_frame(piece);
  const auto x = interface_gauss_points(piece);
  const auto dofs = interface_dofs(space, piece);
  Vector12d de, ve;
  for (int i = 0; i < 12; ++i) de[i] = d[dofs[i]], ve[i] = v[dofs[i]];
  const double w = thickness * fr.length / 2;  // t × Gauss weight (m²)
  Vector12d f = Vector12d::Zero();
  for (int g = 0; g < 2; ++g) {
    const Matrix2x12d N = jump_matrix(space, piece, x[g]);
    const Vec2 delta = N * de, rate = N * ve;
    bool failed = state.failed[g];
    const ExplicitPoint p = explicit_point(law, dashpot, fr.n.dot(delta), fr.s.dot(delta), fr.n.dot(rate), fr.s.dot(rate),
                                           state.mode[g], state.shear_slip[g], failed, state.slide_sign[g],
                                           state.slide_tau[g]);
    state.failed[g] = failed;
    if (law.fracture_energy > 0) {
      // The cohesion of the separation: opening (if open) and slip (nmm/cohesive_law.hpp).
      const double open = std::max(fr.n.dot(delta), 0.0), slip = fr.s.dot(delta);
      const double sep = std::hypot(open, slip);
      const CohesivePoint c = cohesive_point(law.cohesive_tensile, law.kn, law.fracture_energy, sep, state.max_separation[g]);
      totals.fracture += w * c.dissipated;
      if (c.traction > 0) {
        const Vec2 t = (c.traction / sep) * (open * fr.n + slip * fr.s);
        f.noalias() += w * (N.transpose() * t);
        totals.stored += w * c.stored;
      }
    }
    if (state.mode[g] == InterfaceState::Open) continue;
    const Vec2 traction = (p.sigma_n + p.sigma_d) * fr.n + (p.tau + p.tau_d) * fr.s;
    f.noalias() += w * N.transpose() * traction;
    totals.stored += w * p.stored;
    totals.dashpot_power += w * p.dashpot_power;
    totals.friction_work += w * p.tau * p.slip;
  }
  return f;
}

}  // namespace nmmkit::nmm
