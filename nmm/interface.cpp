// Interface kinematics and the Mohr-Coulomb law with tension cut-off (nmm/interface.hpp).
#include "nmm/interface.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace nmmkit::nmm {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// 2-point Gauss-Legendre on ξ ∈ [0, 1]: ξ = 1/2 ∓ √3/6, weights 1/2 each; exact to
/// degree 3 (the stiffness integrand NᵀDN is quadratic along the piece).
constexpr double kHalfGap = 0.28867513459481288225;  // √3 / 6
constexpr double kGaussXi[2] = {0.5 - kHalfGap, 0.5 + kHalfGap};

void check_law(const InterfaceLaw& law) {
  if (!(law.kn > 0))
    throw std::invalid_argument("interface law: kn must be > 0, got " + std::to_string(law.kn));
  if (!(law.ks >= 0))
    throw std::invalid_argument("interface law: ks must be >= 0, got " + std::to_string(law.ks));
}

double tan_friction(const InterfaceLaw& law) { return std::tan(law.friction_deg * kPi / 180); }

/// Shear strength τmax = max(0, c - σn tanφ) (Pa), σn tension positive; c = 0 once the
/// point has failed if the law is bonded only until failure.
double shear_strength(const InterfaceLaw& law, bool failed, double sigma_n) {
  const double c = (law.bonded_until_failure && failed) ? 0.0 : law.cohesion;
  return std::max(0.0, c - sigma_n * tan_friction(law));
}

double tensile_strength(const InterfaceLaw& law, bool failed) {
  return (law.bonded_until_failure && failed) ? 0.0 : law.tensile;
}

}  // namespace

InterfaceLaw crack_law(double kn, double ks, double friction_deg) {
  InterfaceLaw law;
  law.kn = kn;
  law.ks = ks;
  law.friction_deg = friction_deg;
  return law;
}

InterfaceFrame interface_frame(const InterfacePiece& piece) {
  InterfaceFrame f;
  const Vec2 d = piece.q - piece.p;
  f.length = d.norm();
  f.s = f.length > 0 ? Vec2(d / f.length) : Vec2(1, 0);
  f.n = Vec2(f.s.y(), -f.s.x());
  return f;
}

std::array<Id, 12> interface_dofs(const CoverSpace& space, const InterfacePiece& piece) {
  const auto a = space.dofs(piece.element_a), b = space.dofs(piece.element_b);
  std::array<Id, 12> d;
  for (int i = 0; i < 6; ++i) {
    d[i] = a[i];
    d[6 + i] = b[i];
  }
  return d;
}

Id add_interface_dof_sets(const CoverSpace& space, const std::vector<InterfacePiece>& pieces,
                          DofSets& sets) {
  const Id first = sets.count();
  for (const auto& piece : pieces) sets.add(interface_dofs(space, piece));
  return first;
}

std::array<Vec2, 2> interface_gauss_points(const InterfacePiece& piece) {
  const Vec2 d = piece.q - piece.p;
  return {piece.p + kGaussXi[0] * d, piece.p + kGaussXi[1] * d};
}

Matrix2x12d jump_matrix(const CoverSpace& space, const InterfacePiece& piece, const Vec2& x) {
  // δ = u_B - u_A: -w^A_k I on A's cover k, +w^B_k I on B's.
  const auto wa = space.weights(piece.element_a, x);
  const auto wb = space.weights(piece.element_b, x);
  // Every entry written once, column by column (a Zero() first became a `rep stos`, slow
  // to start, on the explicit scheme's per-point path).
  Matrix2x12d N;
  for (int k = 0; k < 3; ++k) {
    N(0, 2 * k) = -wa[k], N(1, 2 * k) = 0;
    N(0, 2 * k + 1) = 0, N(1, 2 * k + 1) = -wa[k];
    N(0, 6 + 2 * k) = wb[k], N(1, 6 + 2 * k) = 0;
    N(0, 7 + 2 * k) = 0, N(1, 7 + 2 * k) = wb[k];
  }
  return N;
}

Vector12d gather(const CoverSpace& space, const InterfacePiece& piece, const Eigen::VectorXd& d) {
  const auto dofs = interface_dofs(space, piece);
  Vector12d de;
  for (int i = 0; i < 12; ++i) de[i] = d[dofs[i]];
  return de;
}

InterfaceJump interface_jump(const CoverSpace& space, const InterfacePiece& piece,
                             const Vec2& x, const Eigen::VectorXd& d) {
  const InterfaceFrame f = interface_frame(piece);
  const Vec2 delta = space.displacement(piece.element_b, x, d) - space.displacement(piece.element_a, x, d);
  return {f.n.dot(delta), f.s.dot(delta)};
}

InterfaceTangent interface_terms(const CoverSpace& space, const InterfacePiece& piece,
                                 const InterfaceLaw& law, const InterfaceState& state,
                                 const Eigen::VectorXd& d, double thickness) {
  check_law(law);
  const InterfaceFrame fr = interface_frame(piece);
  const auto x = interface_gauss_points(piece);
  const Vector12d de = gather(space, piece, d);
  const double w = thickness * fr.length / 2;  // t × Gauss weight (m²)

  InterfaceTangent out;
  out.stiffness.setZero();
  out.force.setZero();
  out.load.setZero();
  for (int g = 0; g < 2; ++g) {
    const Matrix2x12d N = jump_matrix(space, piece, x[g]);
    // Rows that give the local jumps: δn = Rn d_e, δs = Rs d_e.
    const Eigen::Matrix<double, 1, 12> Rn = fr.n.transpose() * N;
    const Eigen::Matrix<double, 1, 12> Rs = fr.s.transpose() * N;
    const double dn = Rn.dot(de), ds = Rs.dot(de);
    out.jump[g] = {dn, ds};
    double sigma = 0, tau = 0;
    switch (state.mode[g]) {
      case InterfaceState::Open:
        // No traction, no stiffness.
        break;
      case InterfaceState::Stick:
        // σn = kn δn, τ = ks (δs - s_p):  K += w (kn Rnᵀ Rn + ks Rsᵀ Rs),
        // g += w Rsᵀ (-ks s_p).
        sigma = law.kn * dn;
        tau = law.ks * (ds - state.shear_slip[g]);
        out.stiffness.noalias() += (w * law.kn) * Rn.transpose() * Rn;
        out.stiffness.noalias() += (w * law.ks) * Rs.transpose() * Rs;
        out.load.noalias() += (-w * law.ks * state.shear_slip[g]) * Rs.transpose();
        break;
      case InterfaceState::Slide: {
        // σn = kn δn, τ = sign(δs - s_p) τmax(σn):  K += w kn Rnᵀ Rn, g += w Rsᵀ τ.
        sigma = law.kn * dn;
        if (state.slide_sign[g] != 0) {
          tau = state.slide_tau[g];  // found at the trial displacement (header, 5.)
        } else {
          const double tmax = shear_strength(law, state.failed[g], sigma);
          const double trial = ds - state.shear_slip[g];
          tau = trial > 0 ? tmax : trial < 0 ? -tmax : 0.0;
        }
        out.stiffness.noalias() += (w * law.kn) * Rn.transpose() * Rn;
        out.load.noalias() += (w * tau) * Rs.transpose();
        break;
      }
    }
    out.normal_stress[g] = sigma;
    out.shear_stress[g] = tau;
    // f += w Nᵀ (σn n + τ s) = w (Rnᵀ σn + Rsᵀ τ).
    out.force.noalias() += (w * sigma) * Rn.transpose() + (w * tau) * Rs.transpose();
  }
  // Exactly symmetric (each term is, up to rounding in the products).
  const Matrix12d K = out.stiffness;
  out.stiffness = 0.5 * (K + K.transpose());
  return out;
}

PointUpdate update_point(const InterfaceLaw& law, double committed_slip, bool committed_failed,
                         double dn, double ds, double sigma_dashpot) {
  // Tension cut-off: open when σn = kn δn > T (T = 0: whenever δn > 0).
  const double sigma = law.kn * dn;
  if (sigma > tensile_strength(law, committed_failed))
    return {InterfaceState::Open, ds, true, 0.0};  // the spring restarts here on contact
  // Closed (contact, or bonded tension below T): elastic trial τ = ks (δs - s_p). The
  // strength takes the whole normal traction, a dashpot's part included.
  const double trial = law.ks * (ds - committed_slip);
  if (std::abs(trial) <= shear_strength(law, committed_failed, sigma + sigma_dashpot))
    return {InterfaceState::Stick, committed_slip, committed_failed, trial};
  // Coulomb: τ = sign(trial) τmax with the strength left after failure; the slip that
  // makes the spring carry exactly τ: ks (δs - s_p) = τ.
  const double tmax = shear_strength(law, true, sigma + sigma_dashpot);
  const double tau = trial > 0 ? tmax : -tmax;
  return {InterfaceState::Slide, ds - tau / law.ks, true, tau};  // ks > 0: |trial| > 0
}

int update_state(const CoverSpace& space, const InterfacePiece& piece, const InterfaceLaw& law,
                 const InterfaceState& committed, const Eigen::VectorXd& d,
                 InterfaceState& trial, int* tractions) {
  check_law(law);
  const auto x = interface_gauss_points(piece);
  int changed = 0;
  for (int g = 0; g < 2; ++g) {
    const InterfaceJump j = interface_jump(space, piece, x[g], d);
    const PointUpdate u = update_point(law, committed.shear_slip[g], committed.failed[g], j.normal, j.shear);
    const double r = j.shear - u.shear_slip;  // Slide: ks r = τ, so its sign is τ's
    const std::int8_t sign = u.mode == InterfaceState::Slide ? (r > 0 ? 1 : r < 0 ? -1 : 0) : 0;
    const double tau = u.mode == InterfaceState::Slide ? u.shear_stress : 0.0;
    if (u.mode != trial.mode[g] || sign != trial.slide_sign[g])
      ++changed;
    else if (tractions && u.mode == InterfaceState::Slide && traction_changed(tau, trial.slide_tau[g]))
      ++*tractions;
    trial.mode[g] = u.mode;
    trial.shear_slip[g] = u.shear_slip;
    trial.failed[g] = u.failed;
    trial.slide_sign[g] = sign;
    trial.slide_tau[g] = tau;
  }
  return changed;
}

int update_states(const CoverSpace& space, const std::vector<InterfacePiece>& pieces,
                  const std::vector<InterfaceLaw>& law_of_curve,
                  const std::vector<InterfaceState>& committed, const Eigen::VectorXd& d,
                  std::vector<InterfaceState>& trial, int* tractions) {
  if (committed.size() != pieces.size() || trial.size() != pieces.size())
    throw std::invalid_argument("update_states: " + std::to_string(pieces.size()) + " pieces but " +
                                std::to_string(committed.size()) + " committed and " +
                                std::to_string(trial.size()) + " trial states");
  int changed = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Id c = pieces[i].curve;
    if (c < 0 || c >= static_cast<Id>(law_of_curve.size()))
      throw std::invalid_argument("update_states: piece " + std::to_string(i) + " is on curve " +
                                  std::to_string(c) + ", which has no law");
    changed += update_state(space, pieces[i], law_of_curve[c], committed[i], d, trial[i], tractions);
  }
  return changed;
}

}  // namespace nmmkit::nmm
