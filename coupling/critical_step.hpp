#pragma once
// The stable step of the explicit central-difference scheme (docs/design.md "Time
// integration"): Δt ≤ Δt_crit = 2/ω (√(1+ξ²) − ξ), ξ = β ω / 2 for Rayleigh stiffness
// damping β, with ω bounded by Gershgorin on the assembled lumped system, scaled:
//   ω² ≤ min_p max_i m_i^(p−1) Σ_j |K_ij| m_j^(−p)      (p = 0, ¼, ½, ¾, 1),
// each a similarity D⁻¹ (M⁻¹K) D with D = M^(−p), so every eigenvalue of M⁻¹K (ω²)
// lies in a disc of radius Σ_{j≠i} |K_ij| m_i^(p−1) m_j^(−p) about K_ii/m_i. p = 0 is the
// plain row sum; p = ½ the symmetric scaling, much tighter next to covers cut to a small
// piece (small m_i). Each is a rigorous bound, so their minimum is one too: the step is
// safe as it stands (measured 1.0–1.15 times below the true limit on the tests' models).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "coupling/model.hpp"
#include "coupling/system_matrices.hpp"

namespace nmmkit::coupling {

/// The stable step of the explicit scheme and where it comes from.
struct CriticalStep {
  double dt = 0;          // s
  double omega_max = 0;   // the bound on the highest angular frequency, rad/s
  Id element = -1;        // the element that limits it
  Vec2 centroid{0, 0};
  double h_over_cp = 0;   // min over elements of (smallest triangle altitude / c_p), s: for comparison
  double h_over_cp_1 = 0;  // the same, 1st percentile: the mesh's step without its worst 1 % triangles, s
};

/// The bound on ω and the dof whose row gives it.
struct FrequencyBound {
  double omega = 0;  // rad/s
  Id dof = -1;
};

/// The powers m_i^(−p) of the lumped masses for Gershgorin's scalings, kept from one call
/// to the next: a fracture event changes the masses of a few covers only, so only theirs
/// are recomputed (pow for every dof and scaling took 2.6 % of a fracturing tunnel run).
struct MassPowers {
  Eigen::VectorXd mass;                                          // kg: the masses they are of
  Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> pow;  // m_i^(−p), p = 0, ¼, ½, ¾, 1
  // ElementRows::gershgorin only: each column's scaled row sums m_j^(p−1) Σ_i |K_ij| m_i^(−p),
  // and the version of the column they were summed from.
  Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> ratio;
  std::vector<std::uint64_t> stamp;
  /// Forget the sums: their masses' powers changed behind them (gershgorin_bound through
  /// the same cache, in a stage with a pattern), so each column is summed again.
  void drop_ratios() { stamp.clear(); }
};

/// m_i^(−p) in `cache` for the masses m where they changed (dofs added at the end are
/// new); returns those dofs, ascending.
std::vector<Eigen::Index> refresh_mass_powers(MassPowers& cache, const Eigen::VectorXd& m);
/// The bound from each scaling's largest row ratio (ω² bound) and its dof: the least of
/// the five, the first on ties.
FrequencyBound least_bound(const std::array<double, 5>& worst, const std::array<Id, 5>& worst_dof);

/// Gershgorin's bound for the stiffness values k (over sys.A's pattern) and the lumped
/// mass m (per dof, kg); with `cache`, the mass powers are reused where m is unchanged
/// (the same bits as without).
FrequencyBound gershgorin_bound(const SystemMatrices& sys, const Eigen::VectorXd& k, const Eigen::VectorXd& m,
                                MassPowers* cache = nullptr);

/// Σ_j |k_ij| per dof (the p = 0 Gershgorin row sums, N/m) of stiffness values over the pattern.
Eigen::VectorXd row_sums(const SystemMatrices& sys, const Eigen::VectorXd& k);

/// Adds the Gershgorin row bound of one point spring (interface Gauss point or contact)
/// to rows: K = area Nᵀ D N with D = kn n nᵀ + ks s sᵀ and N = [−w^A I, w^B I], so row
/// (k, a) of A's cover k sums to at most area w^A_k (Σ_b |D_ab|) (Σ_l w^A_l + Σ_l w^B_l);
/// the weights are non-negative inside an element and sum to one, so the last factor is
/// 2 (1 for a wall, which has no B). dofs: A's 6 then B's 6 (wb unused when !pair).
void add_point_rows(Eigen::VectorXd& rows, const std::array<Id, 12>& dofs, const std::array<double, 3>& wa,
                    const std::array<double, 3>& wb, bool pair, double area, double kn, double ks, const Vec2& n);

/// The penalty factor of a point spring on `dofs` that keeps every one within the cap:
/// the least omega2_cap m_i / rows_i over the dofs with rows_i / m_i > omega2_cap (1 if
/// none). Contacts and cracks on light fragments (ContactSet, PieceStates).
template <class Dofs>
double cap_factor(const Eigen::VectorXd& rows, const Eigen::VectorXd& mass, double omega2_cap, const Dofs& dofs,
                  int n_dofs) {
  double scale = 1;
  for (int k = 0; k < n_dofs; ++k) {
    const Id dof = dofs[k];
    if (rows[dof] > omega2_cap * mass[dof]) scale = std::min(scale, omega2_cap * mass[dof] / rows[dof]);
  }
  return scale;
}

/// Mass scaling of small covers (docs/design.md "Fracture dynamics (explicit)"): a cover cut
/// to a sliver keeps its element's stiffness on a tiny mass, and alone sets the explicit
/// step. Each dof whose row bound rows_i / m_i exceeds ω_t² = (2 / dt_target)² gets the
/// mass rows_i / ω_t², as long as the added mass stays within max_added (a fraction of
/// the model's mass; the target step is lowered until it does).
/// The step mass scaling aims at, as a fraction of the CST rule h / c_p of the uncut mesh
/// (1st percentile of its triangles, so that a few slivers of the mesher do not set it):
/// what the elements would allow if no cover were cut small.
inline constexpr double kMassScalingTarget = 0.6;

struct MassScaling {
  Eigen::VectorXd mass;    // kg per dof
  double added = 0;        // added mass / model mass
  double target_dt = 0;    // s, the step the scaled rows allow (0: no scaling)
  Id scaled_dofs = 0;
};
MassScaling scale_small_covers(const Eigen::VectorXd& mass, const Eigen::VectorXd& rows, double dt_target,
                               double max_added);

/// The CST rule's step h / c_p of the mesh's triangles under the model's elements (s):
/// the smallest, and the 1st percentile (CriticalStep::h_over_cp, h_over_cp_1).
std::pair<double, double> mesh_step(const Model& m);

/// mesh_step's 1st percentile kept up to date as fracture adds elements (each on its
/// parent's triangle, with its material; none is ever removed or changed): each call
/// sorts in the new elements' steps only. The same value as mesh_step(m).second.
class MeshStepCache {
 public:
  double percentile(const Model& m);

 private:
  std::vector<double> sorted_;  // the steps of elements [0, counted_) that have one, ascending
  Id counted_ = 0;
};

/// Δt_crit for the bound with Rayleigh stiffness damping β (s), the element adding most
/// to the limiting dof's row, and the CST rule h_min / c_p for comparison.
CriticalStep critical_step(const Model& m, const FrequencyBound& bound, double damping_beta);

}  // namespace nmmkit::coupling
