#pragma once
// Zero-thickness interfaces between the two faces of a discontinuity (docs/design.md "Joints
// (NMM)" and "PNMM"): one code for joints with material, traction-free cracks (normal
// contact only) and the crack pieces of broken PNMM links (coupling/fracture.cpp).
//
// 1. Pairing. geometry::cut gives every manifold element its joint faces, each oriented
//    with the element's material on its left. pair_joint_faces matches, per joint curve,
//    a face of element A with a collinear face of element B ≠ A running the other way;
//    their overlap [p, q] is one InterfacePiece, oriented as A's face, so
//        s = (q - p) / L,   n = (s_y, -s_x)   (L = |q - p|)
//    and n points out of A, into B.
//
// 2. Kinematics. On a piece, with u_E(x) = Σ_k w^E_k(x) d_{c^E_k} the displacement of
//    element E (CoverSpace), the jump is
//        δ(x) = u_B(x) - u_A(x) = N(x) d_e,
//        N(x) = [ -w^A_0 I  -w^A_1 I  -w^A_2 I   w^B_0 I  w^B_1 I  w^B_2 I ]   (2 × 12),
//    d_e the 12 dofs (CoverSpace::dofs(A), then CoverSpace::dofs(B); a cover that A and
//    B share appears twice, which DofSets / SparseAssembler::add sum correctly). Its
//    local components are the opening and the shear slip
//        δn = n · δ   (> 0: the faces separate),      δs = s · δ.
//    d is the TOTAL displacement since the interfaces were made (not an increment), so
//    δn is the true gap and contact is found from it. A stepper that resets its
//    displacement between stages must keep passing the total one here.
//
// 3. Law, at the two Gauss points of the piece (ξ = 1/2 ∓ √3/6 along p → q, weight L/2
//    each: exact for the stiffness, whose integrand NᵀDN is quadratic along the piece).
//    Tension positive:  σn = kn δn,  τ = ks (δs - s_p)  with s_p the plastic slip.
//    Strengths: T = tensile, c = cohesion, unless law.bonded_until_failure and the point
//    has failed (opened or slid once): then T = c = 0 (residual friction only).
//        Open   when σn > T  (for T = 0: whenever δn > 0)   → no traction
//        Stick  when σn ≤ T and |ks (δs - s_p)| ≤ τmax,  τmax = max(0, c - σn tanφ)
//               → σn = kn δn, τ = ks (δs - s_p);   D = kn n nᵀ + ks s sᵀ
//        Slide  otherwise → σn = kn δn, τ = sign(δs - s_p) τmax;   D = kn n nᵀ
//               (the tangent keeps only the normal term; the Coulomb force is a load,
//               the τ update_state found at the trial displacement: see 5.)
//    A traction-free crack is the same law with tensile = cohesion = 0 and ks = 0 (normal
//    contact only) or ks > 0 with a friction angle (Coulomb friction once closed).
//
// 4. Forces. The interface's internal force, with the traction t_g = σn n + τ s, is
//        f = t ∫ Nᵀ t_g ds = K d_e + g,   K = t ∫ Nᵀ D N ds,
//    g the part K does not carry (for Stick: -t ∫ Nᵀ s ks s_p ds; for Slide: the Coulomb
//    force t ∫ Nᵀ s τ ds). The global system K_s d + f = F becomes
//        (K_s + K) d = F - g.
//
// 5. Open-close iteration (the stepper): committed states C from the last converged
//    step; trial states S := C; repeat { assemble K, g with S; solve; changed =
//    update_states(..., C, d, S) } until changed == 0 (bounded); then C := S.
//    update_states computes S from C and d only (never from the previous S), so repeated
//    trials do not accumulate slip. A sliding point's τ = τmax(σn) depends on σn, which
//    the symmetric tangent cannot carry (∂τ/∂δn = −tanφ kn is a non-symmetric term), so
//    τ is a load taken from the latest trial: the iteration also repeats while a sliding
//    point's τ still changes (by more than kTractionTolerance of itself), which makes the
//    friction implicit in time. Evaluated at the step's start instead, τ lags one step
//    behind σn (an explicit term of stiffness tanφ kn): the block sliding down a wall
//    (tests/pnmm_contact) slid +0.18 % / +0.70 % beyond the closed form at φ = 10° / 20°
//    that way, +0.09 % / +0.36 % with the iteration.
//        Open  → s_p := δs (the shear spring restarts where the faces touch again)
//        Stick → s_p := s_p(C)
//        Slide → s_p := δs - τ/ks, so that ks (δs - s_p) = τ: a sliding point keeps its
//                slip, and when it sticks again the spring holds τ at that offset.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/cut.hpp"
#include "nmm/cover_space.hpp"
#include "nmm/sparse_assembler.hpp"

namespace nmmkit::nmm {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix2x12d = Eigen::Matrix<double, 2, 12>;

/// The overlap of a face of element_a and the opposite face of element_b on one joint
/// curve: p → q runs along A's face (A's material on the left), n = (dy, -dx)/L points
/// from A into B. element_a < element_b.
struct InterfacePiece {
  Id element_a = -1, element_b = -1;
  Vec2 p, q;
  Id curve = -1;  // index into CutResult::curves
};

/// Pairs the joint faces of `cut` (ManifoldElement::joint_faces) into interface pieces.
///
/// Faces are grouped by curve, then by supporting line (direction within 1e-8 rad,
/// offset within tol = 1e-9 × the diagonal of the mesh's bounding box), sorted by
/// position along the line and swept, so the cost is O(n log n) in the number of faces.
/// A face pairs with every collinear, opposite face of another element that it overlaps
/// by more than tol; piece ends within tol of an end of A's face are that end exactly.
///
/// Left out: faces with no partner (a joint along the domain boundary or into a hole),
/// faces of the same element on both sides (the antenna of a joint that ends inside a
/// triangle whose covers it does not split), and pieces whose jump is identically zero,
/// i.e. every global cover has the same weight in A and B at both ends of the piece
/// (weights are affine along it, so then everywhere; tolerance 1e-12). The last case is
/// a joint along a mesh edge that ends inside the patches of both edge nodes: the
/// covers are the same on both sides, u_A = u_B there for every d, and a spring would
/// only add zeros. Where a joint ends inside a patch but some cover differs, the piece
/// is kept: its jump is w_k (d_c' - d_c) for the differing covers, which tapers to zero
/// towards the tip (e.g. at the mesh edge beyond which the covers are shared).
///
/// Output order: by curve, then along the curve's lines; deterministic.
std::vector<InterfacePiece> pair_joint_faces(const geometry::CutResult& cut);

/// The piece's frame: unit tangent s = (q - p)/L, unit normal n = (s_y, -s_x) (from A
/// into B), length L (m).
struct InterfaceFrame {
  Vec2 s, n;
  double length = 0;
};
InterfaceFrame interface_frame(const InterfacePiece& piece);

/// The 12 global dofs: CoverSpace::dofs(element_a), then CoverSpace::dofs(element_b).
std::array<Id, 12> interface_dofs(const CoverSpace& space, const InterfacePiece& piece);

/// Adds one 12-dof set per piece to `sets` (for SparseAssembler) and returns the slot of
/// the first: piece i is slot first + i.
Id add_interface_dof_sets(const CoverSpace& space, const std::vector<InterfacePiece>& pieces,
                          DofSets& sets);

/// The two Gauss points p + ξ (q - p), ξ = 1/2 ∓ √3/6; each weighs L/2.
std::array<Vec2, 2> interface_gauss_points(const InterfacePiece& piece);

/// N(x) with δ = u_B(x) - u_A(x) = N(x) d_e in global (x, y) components.
Matrix2x12d jump_matrix(const CoverSpace& space, const InterfacePiece& piece, const Vec2& x);

/// The 12 dofs of the piece gathered from the global vector d (size n_dofs).
Vector12d gather(const CoverSpace& space, const InterfacePiece& piece, const Eigen::VectorXd& d);

/// δ = u_B - u_A at x: normal (opening > 0) and shear components (m).
struct InterfaceJump {
  double normal = 0, shear = 0;
};
InterfaceJump interface_jump(const CoverSpace& space, const InterfacePiece& piece,
                             const Vec2& x, const Eigen::VectorXd& d);

/// Constitutive data of an interface. kn > 0 and ks ≥ 0 in Pa/m (for a crack kn is a
/// contact penalty chosen by the caller), friction angle in degrees, cohesion and tensile
/// strength in Pa (≥ 0).
struct InterfaceLaw {
  double kn = 0, ks = 0;
  double friction_deg = 0, cohesion = 0, tensile = 0;
  /// true: a point loses its cohesion and tensile strength once it opens or slides
  /// (then only friction remains); false: the strengths stay for good.
  bool bonded_until_failure = true;
  /// The crack pieces of broken PNMM links with a fracture energy (nmm/cohesive_law.hpp):
  /// G_f (J/m², 0: none, the facet is traction-free once open) and the strength T (Pa)
  /// its opening softens from. The explicit scheme only (explicit_interface_force).
  double fracture_energy = 0, cohesive_tensile = 0;
};

/// A traction-free crack: normal contact with penalty kn; with ks > 0 and a friction
/// angle, Coulomb friction once closed (ks = 0: no shear at all). No cohesion or tension.
InterfaceLaw crack_law(double kn, double ks = 0, double friction_deg = 0);

/// State of the two Gauss points of a piece. The default is a closed, intact interface
/// with no slip (at d = 0 every law gives Stick).
struct InterfaceState {
  enum Mode : std::uint8_t { Open = 0, Stick = 1, Slide = 2 };
  std::array<Mode, 2> mode{Stick, Stick};
  std::array<double, 2> shear_slip{0.0, 0.0};  // plastic slip s_p (m)
  std::array<bool, 2> failed{false, false};    // has opened or slid at least once
  /// Slide: the direction of τ found by update_state at the trial displacement (+1/−1; 0
  /// = not set, then the sign of δs − s_p at the displacement interface_terms is given).
  /// The stepper evaluates forces at the start-of-step displacement with the trial
  /// states, where δs − s_p of a point that slides farther than τ/ks in the step has the
  /// opposite sign: friction would push the way it slides (found on particle contacts).
  std::array<std::int8_t, 2> slide_sign{0, 0};
  /// Slide: τ (Pa) found by update_state at the trial displacement, sign included; used
  /// by interface_terms when slide_sign is set.
  std::array<double, 2> slide_tau{0.0, 0.0};
  /// The largest effective separation δmax (m) each point reached: the cohesive law's
  /// damage (nmm/cohesive_law.hpp).
  std::array<double, 2> max_separation{0.0, 0.0};
};

/// A sliding point whose trial τ changes by more than this fraction of itself between
/// two updates counts as a traction change (update_state's `tractions`).
inline constexpr double kTractionTolerance = 1e-3;

/// |τ_new − τ_old| > kTractionTolerance · max(|τ_new|, |τ_old|).
inline bool traction_changed(double tau_new, double tau_old) {
  return std::abs(tau_new - tau_old) > kTractionTolerance * std::max(std::abs(tau_new), std::abs(tau_old));
}

/// Element terms of one piece for the modes of `state` at the total displacement d.
struct InterfaceTangent {
  Matrix12d stiffness;  // K = t ∫ Nᵀ D N ds (N/m), symmetric positive semi-definite
  Vector12d force;      // f = t ∫ Nᵀ (σn n + τ s) ds (N): internal force at d
  Vector12d load;       // g = f - K d_e (N): move to the right-hand side as -g
  std::array<InterfaceJump, 2> jump;   // δn, δs at the Gauss points (m)
  std::array<double, 2> normal_stress; // σn (Pa), tension positive; 0 when open
  std::array<double, 2> shear_stress;  // τ (Pa) along s; 0 when open
};

/// K, f and g of one piece (thickness t in m), the modes taken from `state` as they are
/// (call update_state first to make them consistent with d). Throws std::invalid_argument
/// for kn ≤ 0 or ks < 0. Allocates nothing.
InterfaceTangent interface_terms(const CoverSpace& space, const InterfacePiece& piece,
                                 const InterfaceLaw& law, const InterfaceState& state,
                                 const Eigen::VectorXd& d, double thickness);

/// Re-evaluates the two points of a piece from the committed state and the total
/// displacement d (see the header comment); writes modes, slip, failure and the sliding
/// τ into `trial` and returns how many of the two modes differ from those `trial` had
/// (0, 1 or 2). If `tractions` is given, it is incremented for each point that slides
/// before and after with a τ that changed (traction_changed).
int update_state(const CoverSpace& space, const InterfacePiece& piece, const InterfaceLaw& law,
                 const InterfaceState& committed, const Eigen::VectorXd& d,
                 InterfaceState& trial, int* tractions = nullptr);

/// update_state for every piece; law of piece i is law_of_curve[pieces[i].curve].
/// Returns the number of points whose mode changed (traction changes added to
/// *tractions if given). Throws std::invalid_argument on a size mismatch or a curve
/// without a law.
int update_states(const CoverSpace& space, const std::vector<InterfacePiece>& pieces,
                  const std::vector<InterfaceLaw>& law_of_curve,
                  const std::vector<InterfaceState>& committed, const Eigen::VectorXd& d,
                  std::vector<InterfaceState>& trial, int* tractions = nullptr);

/// The law of update_state at one point: the mode for an opening δn and a shear jump δs
/// (m) given the point's committed slip and failure, and the slip and failure it would
/// commit.
struct PointUpdate {
  InterfaceState::Mode mode;
  double shear_slip;
  bool failed;
  double shear_stress = 0;  // τ (Pa): ks (δs − s_p) for Stick and Slide, 0 for Open
};
/// sigma_dashpot (Pa, ≤ 0 in compression): a normal dashpot's traction, which the shear
/// strength counts with σn (the explicit scheme's contacts; 0 elsewhere).
PointUpdate update_point(const InterfaceLaw& law, double committed_slip, bool committed_failed,
                         double dn, double ds, double sigma_dashpot = 0);

/// One point of an interface or contact in the explicit scheme (docs/design.md "Fracture
/// dynamics (explicit)"): the traction from the current jump, with the law of
/// update_point applied to the state of the last step and committed at once (a return
/// mapping onto the Coulomb limit: no open-close iteration), and a normal dashpot.
///   σn = kn δn (closed),  τ = ks (δs − s_p) or its projection ±τmax,
///   σd = c δ̇n on points in compression (δn ≤ 0), kept to σn + σd ≤ 0 (a dashpot may
///   not pull contacts together), c in Pa·s/m; the Coulomb strength takes σn + σd (the
///   whole normal traction: with σn alone a damped sliding block slid 7 % too far).
struct ExplicitPoint {
  double sigma_n = 0, tau = 0;  // Pa, the traction of the spring (tension positive)
  double sigma_d = 0;           // Pa, the dashpot's normal traction
  double stored = 0;            // J/m², ½ kn δn² + ½ ks (δs − s_p)² on closed points
  double slip = 0;              // m, the plastic slip added by this update (s_p new − old, Slide)
  double tau_d = 0;             // Pa, a sticking point's shear dashpot traction
  double dashpot_power = 0;     // W/m², σd δ̇n + τd δ̇s: what the dashpots take out
};
/// Updates (mode, slip, failed, slide sign and τ) in place for the jump dn, ds (m) and
/// the normal jump rate dn_rate (m/s).
ExplicitPoint explicit_point(const InterfaceLaw& law, double dashpot, double dn, double ds, double dn_rate, double ds_rate,
                             InterfaceState::Mode& mode, double& shear_slip, bool& failed, std::int8_t& slide_sign,
                             double& slide_tau);

/// The explicit internal force f = t ∫ Nᵀ ((σn + σd) n + τ s) ds of one piece (N) at total
/// displacement d and velocity v, its two points updated in `state` (explicit_point).
/// stored += the spring energy (J), dissipated_power += the dashpot's power (W), and
/// friction_work += τ · slip · weight (J) of sliding points. With law.fracture_energy >
/// 0, every point also carries the cohesive traction of nmm/cohesive_law.hpp on its
/// opening (when open) and slip (its ½ σ δ into stored), and fracture += the work its
/// softening has dissipated so far (J, a function of the state: the total over the
/// points, not an increment).
struct ExplicitTotals {
  double stored = 0, dashpot_power = 0, friction_work = 0;
  double fracture = 0;
};
Vector12d explicit_interface_force(const CoverSpace& space, const InterfacePiece& piece, const InterfaceLaw& law,
                                   InterfaceState& state, const Eigen::VectorXd& d, const Eigen::VectorXd& v,
                                   double thickness, double dashpot, ExplicitTotals& totals);

}  // namespace nmmkit::nmm
