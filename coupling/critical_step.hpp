#pragma once
// The stable step of the explicit central-difference scheme (DESIGN.md "Time
// integration"): Δt ≤ Δt_crit = 2/ω (√(1+ξ²) − ξ), ξ = β ω / 2 for Rayleigh stiffness
// damping β, with ω bounded by Gershgorin on the assembled lumped system, scaled:
//   ω² ≤ min_p max_i m_i^(p−1) Σ_j |K_ij| m_j^(−p)      (p = 0, ¼, ½, ¾, 1),
// each a similarity D⁻¹ (M⁻¹K) D with D = M^(−p), so every eigenvalue of M⁻¹K (ω²)
// lies in a disc of radius Σ_{j≠i} |K_ij| m_i^(p−1) m_j^(−p) about K_ii/m_i. p = 0 is the
// plain row sum; p = ½ the symmetric scaling, much tighter next to covers cut to a small
// piece (small m_i). Each is a rigorous bound, so their minimum is one too: the step is
// safe as it stands (measured 1.0–1.15 times below the true limit on the tests' models).
#include <Eigen/Core>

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
};

/// The bound on ω and the dof whose row gives it.
struct FrequencyBound {
  double omega = 0;  // rad/s
  Id dof = -1;
};

/// Gershgorin's bound for the stiffness values k (over sys.A's pattern) and the lumped
/// mass m (per dof, kg).
FrequencyBound gershgorin_bound(const SystemMatrices& sys, const Eigen::VectorXd& k, const Eigen::VectorXd& m);

/// Δt_crit for the bound with Rayleigh stiffness damping β (s), the element adding most
/// to the limiting dof's row, and the CST rule h_min / c_p for comparison.
CriticalStep critical_step(const Model& m, const FrequencyBound& bound, double damping_beta);

}  // namespace nmmkit::coupling
