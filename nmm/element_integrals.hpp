#pragma once
// Element matrices and vectors of order-0 NMM (docs/design.md "Integration"), integrated
// exactly over the element's atoms through their polygon moments. Every function works on
// the element's 6 local dofs (x0, y0, x1, y1, x2, y2), see CoverSpace::dofs; thickness t
// in m (1 for plane strain per metre of depth). No function allocates.
#include <Eigen/Core>

#include "nmm/cover_space.hpp"

namespace nmmkit::nmm {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// K_e = Bᵀ D B · A · t (N/m); exact, the strain is constant. D in Pa (elasticity_matrix).
Matrix6d stiffness(const CoverSpace& space, Id e, const Eigen::Matrix3d& D, double thickness);

/// f_{k,i} = t b_i ∫ w_k dA (N) for a body force b in N/m³ (e.g. ρg).
Vector6d body_force(const CoverSpace& space, Id e, const Vec2& b, double thickness);

/// f = -t Bᵀ σ0 A (N): the nodal forces that balance an initial stress σ0 = (σxx, σyy,
/// σxy) in Pa, so that a model loaded with σ0 on its boundary stays at rest.
Vector6d initial_stress_force(const CoverSpace& space, Id e, const Eigen::Vector3d& sigma0,
                              double thickness);

/// M_{(j,i),(k,i)} = ρ t ∫ w_j w_k dA (kg), the same for both directions i; ρ in kg/m³.
/// Exact from the moments up to second order.
Matrix6d consistent_mass(const CoverSpace& space, Id e, double rho, double thickness);

/// Diagonal of the row-sum lumped mass: ρ t ∫ w_k dA (kg) for both dofs of cover k
/// (Σ_j w_j = 1, so this is exactly the row sum of consistent_mass).
Vector6d lumped_mass(const CoverSpace& space, Id e, double rho, double thickness);

}  // namespace nmmkit::nmm
